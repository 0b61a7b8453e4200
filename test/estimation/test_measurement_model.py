import numpy as np
import pytest

from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import Channel, MeasurementModel
from tire_eucb.estimation.state import state_layout
from tire_eucb.models.brush import daucb_model
from tire_eucb.models.dugoff import dugoff_model
from tire_eucb.vehicle.wheels import steer_angles, wheel_centre_velocities

from .driving import CAR, TIRE, manoeuvre, measure
from .plain_settings import plain

LAYOUT = state_layout(plain(velocity_correlation=0.0))
"""Friction alone (no calibration states): the states the tests give are (mu_x, mu_y)."""


def model(**kwargs):
    return MeasurementModel(CAR, TIRE, LAYOUT, **kwargs)


def test_prediction_at_the_true_friction_reproduces_the_measurement():
    m = measure(*manoeuvre(0.6), 0.8, 0.55)
    mm = model()
    z = mm.predict([0.8, 0.55], mm.prepare(m))
    np.testing.assert_allclose(z, [m.ax, m.ay], atol=1e-6)


def test_asymmetric_longitudinal_friction_is_the_tyre_models():
    # braking hard and driving: each wheel's friction is that of its force's direction, as in eucb()
    from dataclasses import replace

    tire = replace(TIRE, mu_x_asymmetry=0.08)
    vx, vy, r, steer, _ = manoeuvre(0.6)
    for kappa in (np.full(4, -0.08), np.array([0.08, 0.08, -0.02, -0.02])):
        m = measure(vx, vy, r, steer, kappa, 0.8, 0.55, tire=tire)
        asymmetric = MeasurementModel(CAR, tire, LAYOUT)
        np.testing.assert_allclose(asymmetric.predict([0.8, 0.55], asymmetric.prepare(m)), [m.ax, m.ay], atol=1e-6)
        symmetric = model()
        assert abs(symmetric.predict([0.8, 0.55], symmetric.prepare(m))[Channel.AX] - m.ax) > 0.1


def test_prediction_broadcasts_over_sigma_points():
    mm = model()
    context = mm.prepare(measure(*manoeuvre(0.6), 0.8, 0.55))
    states = np.array([[0.8, 0.55], [0.5, 0.3], [1.2, 1.0]])
    batch = mm.predict(states, context)
    assert batch.shape == (3, 2)
    for row, state in zip(batch, states, strict=True):
        np.testing.assert_allclose(row, mm.predict(state, context))
    # less friction, less force: a_y of a cornering car falls with mu_y
    assert batch[1, Channel.AY] < batch[0, Channel.AY] < batch[2, Channel.AY]


def test_yaw_acceleration_channel():
    m = measure(*manoeuvre(0.6), 0.8, 0.55)
    with_yaw = VehicleMeasurement(m.vx, m.vy, m.yaw_rate, m.steer, m.wheel_speeds, m.ax, m.ay, 0.0)
    mm = model()
    z = mm.predict([0.8, 0.55], mm.prepare(with_yaw))
    assert z.shape == (3,)
    assert np.isfinite(z[Channel.YAW_ACCELERATION])


def test_reverse_braking_predicts_forward_acceleration():
    vx = -4.0
    vcx, _ = wheel_centre_velocities(CAR, vx, 0.0, 0.0, steer_angles(0.0, 0.0))
    omega = 0.9 * vcx / CAR.wheel_radii()  # wheels turning slower backwards than the car moves: braking
    m = VehicleMeasurement(vx, 0.0, 0.0, (0.0, 0.0), omega, 0.0, 0.0)
    mm = model()
    assert mm.predict([1.0, 0.7], mm.prepare(m))[Channel.AX] > 1.0


@pytest.mark.parametrize("force_model", [daucb_model, dugoff_model])
def test_other_force_models_plug_in_and_agree_in_the_linear_range(force_model):
    # gentle cornering: all brush-type models give k S there
    gentle = measure(20.0, -0.05, 0.02, (0.004, 0.004), np.array([0.004, 0.004, 0.0, 0.0]), 1.0, 0.7)
    reference, other = model(), model(force_model=force_model)
    z_ref = reference.predict([1.0, 0.7], reference.prepare(gentle))
    z_other = other.predict([1.0, 0.7], other.prepare(gentle))
    np.testing.assert_allclose(z_other, z_ref, rtol=0.05, atol=0.05)
