"""The diagnostics of the estimator's error: the true tyre as its force model, and the model's floor."""

import numpy as np
import pytest
from estimation.plain_settings import PLAIN_PARAMETERS, plain

from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import MeasurementModel
from tire_eucb.estimation.state import state_layout
from tire_eucb.models.brush_tire import load_brush_tire
from tire_eucb.package_files import shipped_file
from tire_eucb.simulation.estimator_files import SHIPPED_TIRE
from tire_eucb.simulation.evaluation import TRUTH_TYRE, run_pipeline
from tire_eucb.simulation.friction_floor import explaining_friction, floor_summary, friction_floor
from tire_eucb.simulation.run import default_tire, default_vehicle, simulate
from tire_eucb.simulation.scenarios import SCENARIOS
from tire_eucb.simulation.truth_force_model import truth_force_model
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.vehicle.wheels import steer_angles, wheel_kinematics

# front wheels braking, rear wheels driving (both signs of the file's mu_x_asymmetry), cornering
FRICTION_ONLY = state_layout(plain(velocity_correlation=0.0))  # (mu_x, mu_y) alone: no calibration states
MIXED = VehicleMeasurement(20.0, -0.6, 0.25, (0.04, 0.04), (60.0, 60.5, 68.5, 69.0), -1.0, 4.0)


@pytest.fixture(scope="module")
def low_mu_stop():
    """The first 4 s of ``brake_low_mu``: 2 s straight, then ABS braking at 0.25 g on mu 0.3."""
    return simulate(SCENARIOS["brake_low_mu"], duration=4.0)


def test_truth_force_model_is_the_truth_tyre_at_the_road_scale_of_the_state():
    """State = scale x the file's friction gives the Magic Formula at that scale, at the unshifted slips.

    Undone or not, the file's alpha_offset, fy_offset, load sensitivity and driving/braking asymmetry
    would each show here (the shipped file has all four).
    """
    vehicle, tire, mf = default_vehicle(), load_brush_tire(shipped_file(SHIPPED_TIRE)), TruthTire(default_tire())
    assert tire.alpha_offset != 0.0 and tire.fy_offset != 0.0 and tire.mu_x_asymmetry != 0.0
    model = MeasurementModel(vehicle, tire, FRICTION_ONLY, truth_force_model(mf, tire))
    context = model.prepare(MIXED)
    m = MIXED
    slips = wheel_kinematics(vehicle, m.vx, m.vy, m.yaw_rate, steer_angles(*m.steer), np.asarray(m.wheel_speeds))
    assert (np.sign(slips.kappa) == [-1, -1, 1, 1]).all()
    for scale in (1.0, 0.45):
        fx, fy = model.wheel_forces([scale * tire.mu_x, scale * tire.mu_y], context)
        expected = mf.forces(slips.kappa, slips.alpha, context.fz, np.abs(slips.vcx), scale, scale)
        np.testing.assert_allclose(fx, expected[0], rtol=1e-12)
        np.testing.assert_allclose(fy, expected[1], rtol=1e-12, atol=1e-9)


def test_explaining_friction_is_the_friction_that_made_the_measurement():
    tire = load_brush_tire(shipped_file(SHIPPED_TIRE))
    model = MeasurementModel(default_vehicle(), tire, FRICTION_ONLY)
    context = model.prepare(MIXED)
    state = np.array([0.55, 0.6])
    context = context._replace(z=model.predict(state, context))
    assert explaining_friction(model, context, state, 0) == pytest.approx(0.55, abs=1e-3)
    assert explaining_friction(model, context, state, 1) == pytest.approx(0.6, abs=1e-3)
    beyond = context._replace(z=context.z * 5.0)  # more than any friction on the grid gives
    assert np.isnan(explaining_friction(model, beyond, state, 1))


def test_the_truth_tyre_reads_a_low_mu_stop_and_so_does_eucb(low_mu_stop):
    """In ABS braking at utilisation >= 0.5 the friction explaining each truth sample is the road's.

    With the true tyre only the vehicle model's approximations are left (quasi-static loads, relaxation);
    a lambda that missed the file's braking factor (1 - 0.083) would read 0.33.
    """
    truth = low_mu_stop.truth
    braking = truth.utilisation_x >= 0.5
    assert braking.sum() > 100
    exact = friction_floor(low_mu_stop, truth_force_model(TruthTire(low_mu_stop.tire), low_mu_stop.reference))
    assert np.median(exact[braking, 0]) == pytest.approx(0.3, abs=0.01)
    eucb = friction_floor(low_mu_stop)
    assert np.median(eucb[braking, 0]) == pytest.approx(0.3, abs=0.02)
    summary = floor_summary(low_mu_stop, eucb)
    assert summary.rms_x < 0.03 and np.isnan(summary.rms_y)  # a straight stop: y never excited
    assert summary.unexplained_x == 0 and summary.unexplained_y == 0


def test_the_filter_with_the_truth_tyre_converges(low_mu_stop):
    """Without the model's error the filter reads the road: the filter before issue 18's rules.

    With the defaults (excitation judged at the prior 0.7, the rolling-radius state's spread counted
    as noise) this stop's excitation is 0.69, below the threshold 1: the estimate stays at 0.7.
    """
    estimate = run_pipeline(low_mu_stop, TRUTH_TYRE, PLAIN_PARAMETERS)
    late = estimate.mu_x[estimate.t >= 3.0]
    assert late.size > 50
    assert abs(late.mean() - 0.3) < 0.03
