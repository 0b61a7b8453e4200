"""The honest-friction rules (doc/honest_friction.md), each where it can fail.

The data are driving.py's: a prescribed motion on EUCB tyres of the paper's file, whose
friction has no load sensitivity and no asymmetry, so that the friction a measured
acceleration demonstrates is ``(|a| - margin) / g`` for the whole car. Each test starts from
:data:`OFF`, every rule of issue 18 off (:mod:`.plain_settings`), and turns on what it tests.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.estimation.innovation_statistics import MAX_SCALE, InnovationStatistics
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.report import Regime
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.vehicle.parameters import GRAVITY

from .driving import CAR, SETTINGS, TIRE, cruise, manoeuvre, measure
from .plain_settings import plain

DT = 0.01
MARGIN = 0.5
OFF = plain(SETTINGS)
"""The steady-state tyres' settings with every rule of issue 18 off (the defaults have them on)."""
BOUND = replace(OFF, demonstrated_friction_memory=1.5, demonstrated_friction_margin=MARGIN)


def corner(ay: float, ax: float = 0.0) -> VehicleMeasurement:
    """A measurement at 20 m/s straight ahead with the accelerations given (what the bound reads)."""
    return VehicleMeasurement(20.0, 0.0, 0.0, (0.0, 0.0), [20.0 / 0.31] * 4, ax, ay)


def lowered(estimator: FrictionEstimator, mu: float) -> FrictionEstimator:
    """The estimator with its friction states set to ``mu`` (as a self-confirming pull leaves them)."""
    estimator.x[: estimator.layout.n_friction] = mu
    estimator._draw_sigma_points(estimator.P)
    return estimator


def test_a_low_estimate_is_lifted_to_the_demonstrated_utilisation():
    est = lowered(FrictionEstimator(CAR, TIRE, BOUND), 0.1)
    ay = 0.5 * GRAVITY + MARGIN  # the car demonstrably uses 0.5 of its load laterally
    reports = [est.step(k * DT, corner(ay)) for k in range(50)]
    last = reports[-1]
    assert last.mu_y >= 0.5 - 1e-9
    assert last.lower_bound[1] == pytest.approx(0.5, abs=1e-9)
    assert last.lower_bound[0] == pytest.approx(0.5 / 1.5, abs=1e-9)  # mu_x through the anisotropy limit
    assert last.mu_x >= last.lower_bound[0] - 1e-12
    assert Regime.AT_LOWER_BOUND in last.regimes


def test_without_the_bound_nothing_lifts_a_low_estimate():
    est = lowered(FrictionEstimator(CAR, TIRE, OFF), 0.1)
    reports = [est.step(k * DT, corner(0.5 * GRAVITY + MARGIN)) for k in range(50)]
    assert reports[-1].mu_y < 0.3
    assert not reports[-1].lower_bound.any()
    assert Regime.AT_LOWER_BOUND not in reports[-1].regimes


def test_the_bound_lets_go_after_its_memory():
    est = FrictionEstimator(CAR, TIRE, BOUND)
    used = [est.step(k * DT, corner(0.5 * GRAVITY + MARGIN)).lower_bound[1] for k in range(100)]
    after = [est.step(1.0 + k * DT, corner(0.0)).lower_bound[1] for k in range(1, 301)]
    assert used[-1] == pytest.approx(0.5, abs=1e-9)
    assert after[99] == pytest.approx(0.5, abs=1e-9)  # 1 s later: held
    # the low-pass (0.2 s) brings 5.4 m/s^2 under the margin within 0.5 s, the memory holds that 1.5 s more
    assert 0.0 < after[170] < 0.5
    assert after[210] == 0.0  # nothing demonstrated any more


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vibration_does_not_raise_the_bound_above_the_truth(seed):
    # a car cornering at 0.3 g on a road of 0.35, with 0.9 m/s^2 of IMU vibration and 0.3 of bias
    rng = np.random.default_rng(seed)
    est = FrictionEstimator(CAR, TIRE, BOUND)
    bounds = [
        est.step(k * DT, corner(0.3 * GRAVITY + 0.3 + 0.9 * rng.standard_normal(), 0.3 + 0.9 * rng.standard_normal()))
        .lower_bound.max()
        for k in range(2000)
    ]  # fmt: skip
    assert max(bounds) < 0.35
    assert min(bounds[200:]) > 0.2  # and it does say the car is cornering


def test_a_state_excited_only_at_its_low_value_is_not_updated():
    # straight running with a little drive slip: tyres at ~0.1 of their grip, nothing the prior's
    # friction would feel; at mu 0.15 the sigma points saturate and the statistical slope is large
    vx, vy, r, steer, kappa = cruise(25.0)
    m = measure(vx, vy, r, steer, kappa * 8.0, 1.0, 0.7)
    judged_low = lowered(FrictionEstimator(CAR, TIRE, OFF), 0.15)
    judged_high = lowered(FrictionEstimator(CAR, TIRE, replace(OFF, excitation_at_prior=True)), 0.15)
    for k in range(20):
        low, high = judged_low.step(k * DT, m), judged_high.step(k * DT, m)
    assert low.observed.any() and low.updated  # the old rule: the low estimate makes itself observable
    assert not high.observed.any() and high.frozen
    assert np.allclose(high.mu, 0.15)
    assert set(high.regimes) == {Regime.FROZEN}


def test_an_excited_state_is_still_updated_when_judged_at_the_prior():
    est = FrictionEstimator(CAR, TIRE, replace(OFF, excitation_at_prior=True))
    rng = np.random.default_rng(0)
    reports = [est.step(k * DT, measure(*manoeuvre(k * DT), 0.8, 0.55, rng, 0.3)) for k in range(300)]
    assert sum(r.updated for r in reports) > 100
    assert np.all(np.abs(reports[-1].mu - (0.8, 0.55)) < 0.1)


def test_held_without_excitation_the_estimate_stays_and_its_std_grows_back_to_the_prior():
    est = FrictionEstimator(CAR, TIRE, replace(BOUND, excitation_at_prior=True))
    rng = np.random.default_rng(1)
    for k in range(300):  # read the road: std falls
        est.step(k * DT, measure(*manoeuvre(k * DT), 0.8, 0.55, rng, 0.3))
    read, std_read = est.mu, est.std
    assert np.all(std_read < 0.15)
    steady = measure(*cruise(25.0), 0.8, 0.55)
    dt = 0.02
    reports = [
        est.step(3.0 + k * dt, replace(steady, ax=steady.ax + 0.3 * rng.standard_normal(),
                                       ay=steady.ay + 0.3 * rng.standard_normal()))
        for k in range(1, round(60.0 / dt))
    ]  # fmt: skip
    assert all(r.frozen for r in reports[100:])
    assert np.array_equal(reports[-1].mu, read)  # held exactly: no creep
    assert np.allclose(reports[-1].std, SETTINGS.initial_std)  # grown back to the prior's


def test_adaptive_noise_grows_on_large_innovations():
    statistics = InnovationStatistics(2.0)
    configured = np.diag([0.09, 0.09])
    state_share = np.diag([0.01, 0.01])
    rng = np.random.default_rng(0)
    for _ in range(1000):  # 10 s of innovations of 0.9 m/s^2 on the first channel, 0.3 on the second
        y = rng.standard_normal(2) * np.sqrt([0.81 + 0.01, 0.09 + 0.01])
        scale = statistics.scale(2)
        noise = configured * np.sqrt(scale)[:, None] * np.sqrt(scale)
        statistics.add(DT, y, noise + state_share, noise, configured)
    scale = statistics.scale(2)
    assert scale[0] == pytest.approx(9.0, rel=0.35)
    assert scale[1] == pytest.approx(1.0, rel=0.35)


def test_adaptive_noise_never_falls_below_the_configured_one_nor_above_its_cap():
    statistics = InnovationStatistics(2.0)
    configured = np.diag([0.09, 0.09])
    for _ in range(500):
        statistics.add(DT, np.array([1e-4, 30.0]), configured * 1.5, configured, configured)
    assert statistics.scale(2)[0] == 1.0
    assert statistics.scale(2)[1] == MAX_SCALE


def test_adaptive_noise_in_the_filter_lowers_the_excitation_of_a_vibrating_car():
    # the same manoeuvre with 0.9 m/s^2 of vibration: a filter that knows (adapts R) sees less excitation
    fixed = FrictionEstimator(CAR, TIRE, OFF)
    adaptive = FrictionEstimator(CAR, TIRE, replace(OFF, innovation_window=2.0))
    rng = np.random.default_rng(2)
    steady = measure(*cruise(25.0), 0.8, 0.55)
    for k in range(400):  # 4 s of cruise: the innovations are the vibration
        m = replace(steady, ax=steady.ax + 0.9 * rng.standard_normal(), ay=steady.ay + 0.9 * rng.standard_normal())
        fixed.step(k * DT, m)
        adaptive.step(k * DT, m)
    scale = adaptive._statistics.scale(2)
    assert np.all(scale > 4.0)
    m = measure(*manoeuvre(0.5), 0.8, 0.55)
    e_fixed, e_adaptive = fixed.step(4.0, m).excitation, adaptive.step(4.0, m).excitation
    assert np.all(e_adaptive < e_fixed)


def test_correlated_model_error_inflates_its_part_of_the_noise():
    tau = 1.0
    settings = replace(OFF, ax_std=1e-3, ay_std=1e-3, yaw_rate_std=0.0, wheel_speed_std=0.0,
                       velocity_correlation=0.0, vx_std=0.0, vy_std=0.0)  # fmt: skip
    white = FrictionEstimator(CAR, TIRE, settings)
    coloured = FrictionEstimator(CAR, TIRE, replace(settings, model_error_correlation=tau))
    m = measure(*manoeuvre(0.5), 0.8, 0.55)
    for est in (white, coloured):
        est.step(0.0, m)
        est.step(DT, m)
    context = white.model.prepare(m)
    r_white = white._innovation(context, DT).noise.diagonal()
    r_coloured = coloured._innovation(context, DT).noise.diagonal()
    phi = math.exp(-DT / tau)
    model_error = np.square(SETTINGS.force_model_error * context.z)
    assert r_white == pytest.approx(1e-6 + model_error)
    assert r_coloured == pytest.approx(1e-6 + model_error * (1.0 + phi) / (1.0 - phi))


def test_the_rules_off_are_todays_filter():
    today = FrictionEstimator(CAR, TIRE, OFF)
    off = FrictionEstimator(CAR, TIRE, replace(OFF, demonstrated_friction_margin=0.7))  # memory 0: no bound
    rng = np.random.default_rng(4)
    for k in range(200):
        m = measure(*manoeuvre(k * DT), 0.8, 0.55, rng, 0.3)
        a, b = today.step(k * DT, m), off.step(k * DT, m)
    assert np.array_equal(a.mu, b.mu) and np.array_equal(a.std, b.std)


def test_per_axle_each_axle_carries_its_static_share_of_the_lateral_force():
    est = FrictionEstimator(CAR, TIRE, replace(BOUND, per_axle=True, excitation_at_prior=True))
    m = replace(corner(0.5 * GRAVITY + MARGIN), yaw_acceleration=0.0)
    report = [est.step(k * DT, m) for k in range(50)][-1]
    names = report.state_names
    bound = dict(zip(names, report.lower_bound.tolist(), strict=True))
    # steady state: each axle's share of m a_y is its share of the static load, so both use 0.5 laterally
    assert bound["mu_y_front"] == pytest.approx(0.5, abs=1e-9)
    assert bound["mu_y_rear"] == pytest.approx(0.5, abs=1e-9)
    # an axle's longitudinal share is unknown (drive layout, brake balance): only the ellipse's part
    assert bound["mu_x_front"] == pytest.approx(0.5 / 1.5, abs=1e-9)
    yawing = replace(m, yaw_acceleration=2.0)  # the yaw balance moves force between the axles: credit neither
    report = est.step(0.5, yawing)
    assert report.lower_bound[names.index("mu_y_front")] == pytest.approx(0.5, abs=1e-9)  # held from before
    fresh = FrictionEstimator(CAR, TIRE, replace(BOUND, per_axle=True))
    lowered_share = [fresh.step(k * DT, yawing) for k in range(50)][-1].lower_bound[names.index("mu_y_front")]
    expected = 0.5 - CAR.yaw_inertia * 2.0 / CAR.wheelbase / (CAR.mass * GRAVITY * CAR.l_r / CAR.wheelbase)
    assert lowered_share == pytest.approx(expected, abs=1e-9)


def test_per_axle_mu_x_is_excited_in_straight_braking():
    # the bound credits no axle with longitudinal force, but the use rule reads the car's
    est = FrictionEstimator(CAR, TIRE, replace(OFF, per_axle=True, excitation_at_prior=True))
    m = measure(20.0, 0.0, 0.0, (0.0, 0.0), np.full(4, -0.05), 0.8, 0.55)
    assert m.ax < -0.4 * GRAVITY
    report = [est.step(k * DT, m) for k in range(5)][-1]
    observed = dict(zip(report.state_names, report.observed.tolist(), strict=True))
    assert observed["mu_x_front"] and observed["mu_x_rear"]
