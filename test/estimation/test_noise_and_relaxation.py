"""What the filter adds to the plain UKF: input noise in R, tyre relaxation, the road's coupling of mu_x and mu_y."""

from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import MeasurementModel
from tire_eucb.estimation.relaxation import RelaxedSlips
from tire_eucb.estimation.settings import PRIOR_MU, EstimatorSettings
from tire_eucb.estimation.state import road_change, state_layout
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.vehicle.loads import wheel_loads

from .driving import CAR, SETTINGS, TIRE, manoeuvre, measure
from .plain_settings import plain

V = 20.0
FRICTION_ONLY = state_layout(plain(velocity_correlation=0.0))


def straight(with_yaw=False):
    """Free rolling straight ahead at V: every wheel's V_cx is V, no steer."""
    omega = V / CAR.wheel_radii()
    return VehicleMeasurement(V, 0.0, 0.0, (0.0, 0.0), omega, 0.0, 0.0, 0.0 if with_yaw else None)


def test_input_noise_in_r_matches_the_hand_derivation():
    # Straight, no steer, free rolling: dS_x = -dv_x / V at all four wheels at once, dS_y = -dv_y / V
    # likewise, dS_x = R sigma_omega / V at one wheel; the linear tyre turns them into k dS.
    sv_x, sv_y, s_omega = 0.02, 0.03, 0.05
    mm = MeasurementModel(CAR, TIRE, FRICTION_ONLY, input_stds=(sv_x, sv_y, 0.0, s_omega))
    noise = mm.prepare(straight(with_yaw=True)).noise
    c = TIRE.coefficients(wheel_loads(CAR, 0.0, 0.0))
    m, iz = CAR.mass, CAR.yaw_inertia
    x, y = CAR.wheel_positions()[:, 0], CAR.wheel_positions()[:, 1]
    spin = c.kx * np.asarray(CAR.wheel_radii()) * s_omega / V  # each wheel's F_x error from its spin speed
    var_ax = (c.kx.sum() * sv_x / V / m) ** 2 + np.sum((spin / m) ** 2)
    d_ay = c.ky.sum() * sv_y / V / m
    d_yaw = np.sum(x * c.ky) * sv_y / V / iz
    var_yaw = d_yaw**2 + np.sum((y * spin / iz) ** 2)  # a wheel's F_x acts at its lateral offset
    cov_ax_yaw = -np.sum(y * spin**2) / (m * iz)  # left and right cancel on a symmetric car
    expected = np.array([[var_ax, 0.0, cov_ax_yaw], [0.0, d_ay**2, d_ay * d_yaw], [cov_ax_yaw, d_ay * d_yaw, var_yaw]])
    np.testing.assert_allclose(noise, expected, rtol=1e-9, atol=1e-12)
    assert np.sqrt(var_ax) > 0.1  # 0.02 m/s of v_x at 20 m/s: a third of the accelerometer allowance


def test_force_model_error_grows_with_the_measured_force():
    mm = MeasurementModel(CAR, TIRE, FRICTION_ONLY, force_model_error=0.05)
    m = replace(straight(), ax=-3.0, ay=2.0)
    np.testing.assert_allclose(mm.prepare(m).noise, np.diag([0.15**2, 0.10**2]), atol=1e-15)


def test_relaxed_slip_follows_a_step_by_a_first_order_lag():
    mm = MeasurementModel(CAR, TIRE, FRICTION_ONLY)
    kinematic = mm.prepare(straight()).slips
    braking = kinematic._replace(kappa=np.full(4, -0.05), alpha=np.full(4, 0.02))
    lag = RelaxedSlips(sigma_longitudinal=0.2, sigma_lateral=0.4)
    first = lag.step(kinematic, 0.0)
    np.testing.assert_array_equal(first.kappa, kinematic.kappa)  # starts in steady state
    after = lag.step(braking, 0.4 / V)  # rolled one lateral relaxation length
    np.testing.assert_allclose(after.kappa, -0.05 * (1.0 - np.exp(-2.0)))
    np.testing.assert_allclose(np.tan(after.alpha), np.tan(0.02) * (1.0 - np.exp(-1.0)))
    np.testing.assert_allclose(after.sx, after.kappa / (1.0 + after.kappa))  # theoretical slips follow
    off = RelaxedSlips(0.0, 0.0)
    off.step(kinematic, 0.0)
    np.testing.assert_allclose(off.step(braking, 0.01).kappa, braking.kappa)


def braking(_t):
    """Straight braking at 6 % slip: only mu_x is excited."""
    return V, 0.0, 0.0, (0.0, 0.0), np.full(4, -0.06)


@pytest.mark.parametrize("rho", [0.0, 0.8])
@pytest.mark.parametrize("velocity_correlation", [0.0, 1.0])
def test_the_unexcited_direction_follows_its_road(rho, velocity_correlation):
    """Straight braking reads mu_x; mu_y, never observed, scales with it (one road, rule 5), whatever P says."""
    # issue 18's rules off: the radius scales hold friction until free rolling has settled them (never, in
    # braking from the start), the demonstrated-friction bound would lift mu_y off its road's scaling
    settings = plain(SETTINGS, mu_correlation=rho, velocity_correlation=velocity_correlation)
    est = FrictionEstimator(CAR, TIRE, settings)
    rng = np.random.default_rng(1)
    reports = [est.step(k * 0.01, measure(*braking(k * 0.01), 0.45, 0.3, rng, 0.3)) for k in range(150)]
    final = reports[-1]
    assert not any(r.observed[1] for r in reports)  # mu_y never observed itself
    assert any(r.updated for r in reports)
    assert abs(final.mu[0] - 0.45) < 0.08
    assert final.mu[1] / PRIOR_MU == pytest.approx(final.mu[0] / PRIOR_MU, rel=1e-9)
    assert final.std[1] < SETTINGS.initial_std


def test_per_axle_states_follow_their_own_axle():
    """Per axle, a state follows the observed states of its own axle; with none, the car's."""
    layout = state_layout(EstimatorSettings(per_axle=True))
    before = np.full(4, 0.7)
    after = np.array([0.35, 0.7, 0.56, 0.7])  # mu_x front halved, mu_x rear * 0.8
    change = road_change(layout, before, after, [True, False, True, False])
    np.testing.assert_allclose(np.exp(change), [0.5, 0.5, 0.8, 0.8])
    only_front = road_change(layout, before, after, [True, False, False, False])
    np.testing.assert_allclose(np.exp(only_front), 0.5)  # nothing observed on the rear axle
    np.testing.assert_array_equal(road_change(layout, before, after, [False] * 4), 0.0)
    vehicle = state_layout(EstimatorSettings())
    np.testing.assert_allclose(np.exp(road_change(vehicle, [0.7, 0.7], [0.35, 0.7], [True, False])), 0.5)


def test_converges_from_a_too_high_start_while_braking():
    # The diagnosis of issue 4: started at the dry tyre file's friction on a wet road, a filter that
    # judges excitation at its estimate alone never moves. Here: within 0.08 after 1 s of braking.
    # Issue 18's rules off: the radius scales hold friction until free rolling has settled them.
    est = FrictionEstimator(CAR, TIRE, plain(SETTINGS, initial_mu=1.2))
    rng = np.random.default_rng(2)
    reports = [est.step(k * 0.01, measure(*braking(k * 0.01), 0.4, 0.3, rng, 0.3)) for k in range(100)]
    assert abs(reports[-1].mu[0] - 0.4) < 0.08


def test_velocity_error_states_take_the_odometry_bias_off_friction():
    # The weave with the odometry's v_y off by 0.03 m/s (an INS error correlated over seconds): as a
    # state the error is estimated from the linear range, and mu_y stays nearer the truth over the
    # last 1.5 s than when the filter takes the error for white noise (two noise seeds, RMSE).
    truth = (0.8, 0.55)
    errors = {}
    for tau in (0.0, 1.0):
        squares = []
        for seed in (4, 5):
            # issue 18's rules off: a steering offset state shares the slip angles' error with v_y's (it
            # flips the sign below), the honest rules change which steps update
            est = FrictionEstimator(CAR, TIRE, plain(SETTINGS, velocity_correlation=tau))
            rng = np.random.default_rng(seed)
            for k in range(300):
                m = measure(*manoeuvre(k * 0.01), *truth, rng, 0.3)
                report = est.step(k * 0.01, replace(m, vy=m.vy + 0.03))
                if k >= 150:
                    squares.append((report.mu[1] - truth[1]) ** 2)
            if tau > 0.0:
                assert est.velocity_error[1] > 0.0  # the right sign; the weave cancels much of its effect
            else:
                np.testing.assert_array_equal(est.velocity_error, 0.0)
        errors[tau] = np.sqrt(np.mean(squares))
    assert errors[1.0] < 0.85 * errors[0.0]
