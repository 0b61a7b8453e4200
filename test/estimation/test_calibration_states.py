"""The calibration states: each one's effect in the measurement model, their rules, their convergence."""

import re
from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.errors import EstimatorSettingsError
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import Channel, MeasurementModel
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import CALIBRATION_STATES, SideState, road_change, state_layout
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.vehicle.wheels import Wheel

from .driving import CAR, SETTINGS, TIRE, cruise, manoeuvre, measure
from .plain_settings import plain

ALL = {"calibrate_radius": True, "calibrate_stiffness": True, "calibrate_accel_bias": True,
       "calibrate_steer_offset": True, "velocity_correlation": 0.0}  # fmt: skip
LAYOUT = state_layout(EstimatorSettings(**ALL))
MU = (0.8, 0.55)


def nominal(**values: float) -> np.ndarray:
    """The layout's prior (scales 1, offsets 0) at the friction MU, with ``values`` by state name."""
    x = LAYOUT.prior.copy()
    x[:2] = MU
    for name, value in values.items():
        x[LAYOUT.index(name)] = value
    return x


def test_every_calibration_state_is_there_after_the_friction_states():
    assert LAYOUT.names == ("mu_x", "mu_y", *CALIBRATION_STATES)
    assert LAYOUT.calibration.tolist() == [False, False] + [True] * len(CALIBRATION_STATES)
    # the defaults since issue 18: the radius scales and the steering offset, after the velocity errors
    assert state_layout(SETTINGS).names == ("mu_x", "mu_y", "vx_error", "vy_error", "radius_scale_front",
                                            "radius_scale_rear", "steer_offset")  # fmt: skip
    assert state_layout(plain(SETTINGS)).names == ("mu_x", "mu_y", "vx_error", "vy_error")  # issue 18's off: none


def test_a_radius_scale_is_the_slip_offset_it_stands_for():
    # a front radius 1 % larger than the file's: kappa' = 1.01 (1 + kappa) - 1, the same predicted
    # accelerations as the wheels measured with that slip ratio
    vx, vy, r, steer, kappa = manoeuvre(0.6)
    mm = MeasurementModel(CAR, TIRE, LAYOUT)
    m = measure(vx, vy, r, steer, kappa, *MU)
    scaled = mm.predict(nominal(radius_scale_front=1.01), mm.prepare(m))
    offset = kappa.copy()
    offset[[Wheel.FL, Wheel.FR]] = 1.01 * (1.0 + kappa[[Wheel.FL, Wheel.FR]]) - 1.0
    slipping = replace(m, wheel_speeds=measure(vx, vy, r, steer, offset, *MU).wheel_speeds)  # same accelerations
    expected = mm.predict(nominal(), mm.prepare(slipping))
    np.testing.assert_allclose(scaled, expected, rtol=0, atol=1e-9)
    assert abs(scaled[Channel.AX] - mm.predict(nominal(), mm.prepare(m))[Channel.AX]) > 0.2  # 1 % of slip: 0.3 m/s^2


def test_stiffness_scales_multiply_the_tyres_stiffness():
    m = measure(*manoeuvre(0.6), *MU)
    mm = MeasurementModel(CAR, TIRE, LAYOUT)
    stiff = replace(TIRE, kx=1.2 * TIRE.kx, ky=0.8 * TIRE.ky)
    reference = MeasurementModel(CAR, stiff, LAYOUT)
    x = nominal(kx_scale_front=1.2, kx_scale_rear=1.2, ky_scale_front=0.8, ky_scale_rear=0.8)
    np.testing.assert_allclose(mm.predict(x, mm.prepare(m)), reference.predict(nominal(), reference.prepare(m)),
                               rtol=1e-9)  # fmt: skip


def test_accelerometer_biases_add_to_the_prediction():
    m = measure(*manoeuvre(0.6), *MU)
    mm = MeasurementModel(CAR, TIRE, LAYOUT)
    context = mm.prepare(m)
    shift = mm.predict(nominal(accel_bias_x=0.3, accel_bias_y=-0.2), context) - mm.predict(nominal(), context)
    np.testing.assert_allclose(shift, [0.3, -0.2], atol=1e-12)


def test_a_steering_offset_is_the_front_wheels_steered_by_it_to_first_order():
    vx, vy, r, steer, kappa = manoeuvre(0.6)
    m = measure(vx, vy, r, steer, kappa, *MU)
    mm = MeasurementModel(CAR, TIRE, LAYOUT)
    offset = 0.01
    predicted = mm.predict(nominal(steer_offset=offset), mm.prepare(m))
    steered = VehicleMeasurement(m.vx, m.vy, m.yaw_rate, (steer[0] + offset, steer[1] + offset), m.wheel_speeds,
                                 m.ax, m.ay)  # fmt: skip
    expected = mm.predict(nominal(), mm.prepare(steered))
    unchanged = mm.predict(nominal(), mm.prepare(m))
    assert np.abs(expected - unchanged).max() > 0.2  # 0.57 deg moves the accelerations by 0.2 m/s^2 or more
    np.testing.assert_allclose(predicted, expected, rtol=0, atol=0.03 * np.abs(expected - unchanged).max())


def test_per_side_friction_takes_each_sides_wheels():
    layout = state_layout(EstimatorSettings(per_side=True))
    assert layout.friction_names == ("mu_x_left", "mu_y_left", "mu_x_right", "mu_y_right")
    assert layout.wheel_mu_x.tolist() == [SideState.MU_X_LEFT, SideState.MU_X_RIGHT] * 2
    assert layout.road.tolist() == [0, 0, 1, 1]
    rho = layout.friction_correlation
    assert layout.correlation[:4, :4].tolist() == [[1, rho, 0, 0], [rho, 1, 0, 0], [0, 0, 1, rho], [0, 0, rho, 1]]
    # the other side says nothing of this one: an unobserved side keeps its value
    np.testing.assert_array_equal(road_change(layout, np.full(4, 0.7), [0.35, 0.7, 0.7, 0.7],
                                              [True, False, False, False]), [np.log(0.5)] * 2 + [0.0] * 2)  # fmt: skip
    with pytest.raises(EstimatorSettingsError, match="'per_axle' and 'per_side' exclude each other"):
        EstimatorSettings(per_axle=True, per_side=True)


def test_split_friction_braking_is_told_apart_by_side():
    # braking with the left wheels on 0.3 and the right on 0.9 (truth by wheel, the yaw balance measured):
    # the per-side filter reads the low side low and the high side higher. Issue 18's rules off: the
    # radius scales (on by default) hold friction until free rolling has settled them, which this braking
    # from the first step never gives (measured: 0.7 on both sides after 2 s; without them 0.31 / 1.04)
    rng = np.random.default_rng(3)
    est = FrictionEstimator(CAR, TIRE, plain(SETTINGS, per_side=True))
    for k in range(200):
        t = k * 0.01
        kappa = np.array([-0.08, -0.03, -0.08, -0.03])  # the low side slips more at the same brake torque
        m = _split_measurement(25.0 - 3 * t, kappa, rng, TIRE)
        report = est.step(t, m)
    mu = dict(zip(report.state_names, report.mu, strict=True))
    assert mu["mu_x_left"] < 0.5 < mu["mu_x_right"]


def _split_measurement(vx, kappa, rng, tire):
    """The braking car with friction 0.3 on the left wheels and 0.9 on the right (yaw acceleration measured)."""
    from tire_eucb.vehicle.forces import aerodynamic_drag, body_forces
    from tire_eucb.vehicle.loads import wheel_loads
    from tire_eucb.vehicle.wheels import steer_angles, wheel_centre_velocities, wheel_kinematics

    steer = steer_angles(0.0, 0.0)
    vcx, _ = wheel_centre_velocities(CAR, vx, 0.0, 0.0, steer)
    omega = (vcx + kappa * np.abs(vcx)) / CAR.wheel_radii()
    slips = wheel_kinematics(CAR, vx, 0.0, 0.0, steer, omega)
    mu = np.array([0.3, 0.9, 0.3, 0.9])
    ax = ay = 0.0
    for _ in range(8):
        fz = wheel_loads(CAR, ax, ay)
        fx, fy = _forces(tire, slips, fz, mu)
        total = body_forces(CAR, fx, fy, steer)
        ax = (total.fx + aerodynamic_drag(CAR, vx)) / CAR.mass
        ay = total.fy / CAR.mass
    yaw = total.mz / CAR.yaw_inertia
    noise = 0.05 * rng.standard_normal(3)
    return VehicleMeasurement(vx, 0.0, 0.0, (0.0, 0.0), omega, float(ax + noise[0]), float(ay + noise[1]),
                              float(yaw + noise[2]))  # fmt: skip


def _forces(tire, slips, fz, mu):
    from tire_eucb.models.eucb import eucb

    fx, fy = np.zeros(4), np.zeros(4)
    for w in range(4):
        one = replace(tire, mu_x=float(mu[w]), mu_y=float(mu[w]))
        fx[w], fy[w] = eucb(one, slips.kappa[w], slips.alpha[w], fz[w], slips.vcx[w])
    return fx, fy


@pytest.mark.parametrize("radius_error", [1.01, 0.35 / 0.31])
def test_the_radius_scales_converge_in_free_rolling(radius_error):
    # the filter's radius 1 % and 13 % above the wheels' (the shipped car on 0.35 m tyres): after 5 s of
    # cruise each axle's scale is within 0.2 % of the truth, and friction never took the offset for ice
    filter_car = replace(CAR, wheel_radius_front=CAR.wheel_radius_front * radius_error,
                         wheel_radius_rear=CAR.wheel_radius_rear * radius_error)  # fmt: skip
    settings = replace(SETTINGS, calibrate_radius=True)  # the default since issue 18, with its other rules
    est = FrictionEstimator(filter_car, TIRE, settings)
    rng = np.random.default_rng(1)
    lowest = np.inf
    for k in range(500):
        report = est.step(k * 0.01, measure(*cruise(), 1.0, 0.7, rng, 0.1))
        lowest = min(lowest, report.mu_x, report.mu_y)
    scales = est.x[est.layout.radius_scales]
    np.testing.assert_allclose(scales, 1.0 / radius_error, rtol=0.002)
    assert lowest >= 0.69  # held at the prior: a cruise does not excite friction
    untreated = FrictionEstimator(filter_car, TIRE, plain(SETTINGS))  # the filter before issue 18
    honest = FrictionEstimator(filter_car, TIRE, replace(SETTINGS, calibrate_radius=False))
    for k in range(100):
        m = measure(*cruise(), 1.0, 0.7, rng, 0.1)
        report, honest_report = untreated.step(k * 0.01, m), honest.step(k * 0.01, m)
    assert report.mu_x < 0.3  # without the state the offset reads as ice
    assert honest_report.mu_x >= 0.69  # unless the honest rules refuse it: no demonstrated use of friction


def test_a_wrong_radius_while_cruising_is_named():
    filter_car = replace(CAR, wheel_radius_front=0.35, wheel_radius_rear=0.35)  # the wheels roll at 0.31
    est = FrictionEstimator(filter_car, TIRE, SETTINGS)
    rng = np.random.default_rng(1)
    for k in range(100):
        est.step(k * 0.01, measure(*cruise(), 1.0, 0.7, rng, 0.1))
    assert est.cruise_slip.warning() is None  # 1 s: not yet
    for k in range(100, 300):
        est.step(k * 0.01, measure(*cruise(), 1.0, 0.7, rng, 0.1))
    warning = est.cruise_slip.warning()
    assert warning is not None
    assert re.fullmatch(
        r"wheel speeds imply 1[23]\.\d % slip while cruising \(front .*\): rolling radius wrong\?", warning
    )
    right = FrictionEstimator(CAR, TIRE, SETTINGS)
    for k in range(300):
        right.step(k * 0.01, measure(*cruise(), 1.0, 0.7, rng, 0.1))
    assert right.cruise_slip.warning() is None


def test_calibration_is_held_while_friction_is_observed():
    # braking and weaving excite friction: a stiffness or bias state does not move while friction does
    est = FrictionEstimator(CAR, TIRE, replace(SETTINGS, calibrate_stiffness=True, calibrate_accel_bias=True))
    rng = np.random.default_rng(4)
    calibration = est.layout.calibration
    for k in range(100):
        before = est.x.copy()
        report = est.step(0.6 + k * 0.01, measure(*manoeuvre(0.6 + k * 0.01), *MU, rng, 0.1))
        if report.updated and report.observed.any():
            np.testing.assert_array_equal(est.x[calibration], before[calibration])
    free = FrictionEstimator(CAR, TIRE, replace(SETTINGS, calibrate_stiffness=True, calibrate_accel_bias=True,
                                                calibration_hold=False))  # fmt: skip
    for k in range(100):
        free.step(0.6 + k * 0.01, measure(*manoeuvre(0.6 + k * 0.01), *MU, rng, 0.1))
    assert np.abs(free.x[calibration] - free.layout.prior[calibration]).max() > 0.01


def test_a_restart_on_the_same_car_keeps_the_learned_calibration():
    # a reconfiguration (a runtime parameter change) restarts the filter; on the same vehicle and tyre its
    # calibration states start from what they had learned, on another vehicle from their prior
    from tire_eucb.pipeline.config import pipeline_config
    from tire_eucb.pipeline.pipeline import Pipeline

    pipeline = Pipeline(pipeline_config({"estimator.calibrate_radius": True}))
    estimator = pipeline.estimator
    estimator.x[estimator.layout.radius_scales] = (0.97, 0.98)
    pipeline.reconfigure(pipeline_config({"estimator.calibrate_radius": True, "estimator.ax_std": 0.4}))
    np.testing.assert_allclose(pipeline.estimator.x[pipeline.estimator.layout.radius_scales], (0.97, 0.98))
    pipeline.reconfigure(pipeline_config({"estimator.calibrate_radius": True, "vehicle.mass": 1600.0}))
    np.testing.assert_allclose(pipeline.estimator.x[pipeline.estimator.layout.radius_scales], (1.0, 1.0))
