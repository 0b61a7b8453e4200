"""The filter on synthetic data (driving.py): 100 Hz, accelerometer noise 0.3 m/s^2 (the default setting)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.settings import PRIOR_MU
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.models.dugoff import dugoff_model

from .driving import CAR, SETTINGS, TIRE, cruise, manoeuvre, measure
from .plain_settings import plain

DT = 0.01
NOISE = 0.3
# Tolerance on the converged estimate: while excited the filter's reported standard deviation is
# 0.02-0.05 (noise 0.3 m/s^2 against a sensitivity of 5-25 noise units per unit mu, with the
# random walk of 0.1/sqrt(s) keeping it from shrinking further), so 0.08 is about 2-3 sigma;
# over ten seeds the largest final error seen was 0.045.
TOLERANCE = 0.08


def run(estimator, truth, t0, t1, motion=manoeuvre, seed=0, with_yaw=False):
    rng = np.random.default_rng(seed)
    reports = []
    for k in range(round((t1 - t0) / DT)):
        t = t0 + k * DT
        m = measure(*motion(t), *truth(t), rng, NOISE, with_yaw=with_yaw)
        reports.append(estimator.step(t, m))
    return reports


def test_converges_from_a_wrong_initial_friction():
    # the update's convergence alone: excitation judged at the prior and the calibration states (issue 18)
    # hold a high estimate until the car uses its friction (defaults: 141 updates, 0.74 / 0.49 after 3 s)
    est = FrictionEstimator(CAR, TIRE, plain(SETTINGS, initial_mu=1.3))
    truth = (0.8, 0.55)
    reports = run(est, lambda _t: truth, 0.0, 3.0)
    assert sum(r.updated for r in reports) > 200
    within = [np.all(np.abs(r.mu - truth) < 0.1) for r in reports]
    assert within.index(True) * DT < 1.0  # within 0.1 in less than a second
    assert np.all(np.abs(reports[-1].mu - truth) < TOLERANCE)
    assert np.all(reports[-1].std < 0.15)


def test_does_not_move_in_a_minute_of_cruise():
    est = FrictionEstimator(CAR, TIRE, replace(SETTINGS, initial_mu=1.0))
    steady = measure(*cruise(25.0), 0.4, 0.3)
    rng = np.random.default_rng(3)
    dt = 0.02  # 50 Hz keeps the test short; a minute all the same
    reports = [
        est.step(k * dt, replace(steady, ax=steady.ax + NOISE * rng.standard_normal(),
                                 ay=steady.ay + NOISE * rng.standard_normal()))
        for k in range(round(60.0 / dt))
    ]  # fmt: skip
    assert all(r.frozen for r in reports[1:])
    assert np.all(np.abs(reports[-1].mu - 1.0) < 0.05)
    assert np.all(reports[-1].std <= SETTINGS.initial_std + 1e-12)  # grown to the cap, not beyond


def test_follows_a_step_from_dry_to_wet():
    est = FrictionEstimator(CAR, TIRE, SETTINGS)
    dry, wet = (1.0, 0.7), (0.5, 0.35)
    reports = run(est, lambda t: dry if t < 3.0 else wet, 0.0, 7.0)
    mu = {round(r.t, 2): r.mu for r in reports}
    assert np.all(np.abs(mu[2.99] - dry) < TOLERANCE)
    # mu_y is excited by the weaving: followed 1.5 s after the step
    assert abs(mu[4.5][1] - wet[1]) < TOLERANCE
    # mu_x only while braking; the pulses cover 2.9-4.3 s and 5.7-7.1 s
    last = np.array([r.mu[0] for r in reports if r.t >= 6.5])
    assert abs(last.mean() - wet[0]) < TOLERANCE


def test_gate_rejects_a_single_outlier():
    est = FrictionEstimator(CAR, TIRE, SETTINGS)
    run(est, lambda _t: (1.0, 0.7), 0.0, 1.0)
    m = measure(*manoeuvre(1.0), 1.0, 0.7)
    before = est.mu
    report = est.step(1.0, replace(m, ay=m.ay + 8.0))  # a kerb strike
    assert report.gated and not report.updated
    np.testing.assert_array_equal(report.mu, before)
    assert report.mahalanobis > 4.0


def test_gate_accepts_a_persisting_change():
    # the gate alone: with the demonstrated-friction bound (issue 18) the estimate may not fall below the dry
    # road's use for 1.5 s (test_honest_friction), longer than this 0.3 s of ice
    settings = plain(SETTINGS, gate_accept_after=5)
    est = FrictionEstimator(CAR, TIRE, settings)
    run(est, lambda _t: (1.0, 0.7), 0.0, 1.0)
    reports = run(est, lambda _t: (0.2, 0.15), 1.0, 1.3)  # black ice
    assert [r.gated for r in reports[:4]] == [True] * 4
    assert reports[4].change_accepted and reports[4].updated
    assert reports[-1].mu[1] < 0.3


def test_non_finite_input_is_skipped_with_a_reason():
    est = FrictionEstimator(CAR, TIRE, SETTINGS)
    run(est, lambda _t: (0.8, 0.55), 0.0, 0.5)
    m = measure(*manoeuvre(0.5), 0.8, 0.55)
    before = (est.mu, est.std)
    for bad, field in [(replace(m, ax=math.nan), "ax"), (replace(m, wheel_speeds=(0, math.inf, 0, 0)), "wheel_speeds")]:
        report = est.step(0.5, bad)
        assert report.rejected_input == f"non-finite measurement field {field!r}"
        assert not report.updated
    assert est.step(math.nan, m).rejected_input.startswith("non-finite time")
    np.testing.assert_array_equal(est.mu, before[0])
    np.testing.assert_array_equal(est.std, before[1])
    assert est.step(0.5, m).updated  # and carries on


def test_standstill_makes_no_update():
    est = FrictionEstimator(CAR, TIRE, SETTINGS)
    for k in range(100):
        report = est.step(k * DT, VehicleMeasurement(0.0, 0.0, 0.0, (0.3, 0.3), (0.0,) * 4, 0.0, 0.0))
        assert report.standstill and not report.updated
    np.testing.assert_array_equal(report.mu, [PRIOR_MU, PRIOR_MU])


def test_reverse_driving_converges():
    # the signs of reverse driving alone: at 6 m/s issue 18's rules together hold friction for these 1.5 s in either
    # direction alike (defaults: no update forward or backward), the filter before them converges
    est = FrictionEstimator(CAR, TIRE, plain(SETTINGS, initial_mu=1.2))
    reports = run(est, lambda _t: (0.7, 0.5), 0.0, 1.5, motion=lambda t: manoeuvre(t, vx=-6.0))
    assert all(r.reset is False for r in reports)
    assert sum(r.updated for r in reports) > 100
    assert np.all(np.abs(reports[-1].mu - (0.7, 0.5)) < TOLERANCE)


def test_backwards_time_jump_resets():
    est = FrictionEstimator(CAR, TIRE, replace(SETTINGS, initial_mu=1.2))
    run(est, lambda _t: (0.5, 0.4), 0.0, 1.0)
    assert not np.allclose(est.mu, 1.2)
    report = est.step(0.2, measure(*manoeuvre(0.2), 0.5, 0.4))
    assert report.reset and report.resets == 1
    assert est.resets == 1
    later = est.step(0.21, measure(*manoeuvre(0.21), 0.5, 0.4))
    assert not later.reset and later.resets == 1


def test_per_axle_with_yaw_acceleration():
    # Front and rear are told apart only by the yaw moment, so the split is less certain than the
    # vehicle's total: each axle is checked against its own reported standard deviation.
    est = FrictionEstimator(CAR, TIRE, replace(SETTINGS, per_axle=True, initial_mu=1.2))
    truth = np.array([0.8, 0.55, 0.8, 0.55])
    reports = run(est, lambda _t: truth[:2], 0.0, 3.0, with_yaw=True)
    final = reports[-1]
    assert final.state_names == ("mu_x_front", "mu_y_front", "mu_x_rear", "mu_y_rear")
    assert final.mu_y == pytest.approx(min(final.mu[1], final.mu[3]))
    assert np.all(np.abs(final.mu - truth) < 3.0 * final.std + 0.02)
    assert np.all(final.std < 0.3)


def test_dugoff_measurement_model_runs():
    est = FrictionEstimator(CAR, TIRE, SETTINGS, force_model=dugoff_model)
    reports = run(est, lambda _t: (0.8, 0.55), 0.0, 1.0)
    assert sum(r.updated for r in reports) > 50
    assert np.all(np.isfinite(reports[-1].mu))


def test_sigma_points_are_filterpys():
    """The points drawn in one expression are those filterpy's MerweScaledSigmaPoints draws from the prior."""
    est = FrictionEstimator(CAR, TIRE, SETTINGS)
    run(est, lambda _t: (0.8, 0.55), 0.0, 0.5)
    x, p = est.x.copy(), est.P.copy()
    est._draw_sigma_points(p)
    assert est.sigmas.shape == (2 * len(x) + 1, len(x))
    np.testing.assert_allclose(est.sigmas, est.points.sigma_points(x, p), rtol=0, atol=1e-15)
