"""The goal metrics of issue 18 on hand-made series: each goal can be met and missed."""

import math

import numpy as np
import pytest

from tire_eucb.simulation.evaluation import EstimateSeries
from tire_eucb.simulation.goals import (
    change_starts,
    coverage,
    dry_minimum,
    goal_score,
    track_segment,
    truth_at,
)
from tire_eucb.simulation.run import simulate
from tire_eucb.simulation.scenarios import SCENARIOS

T = np.arange(0.0, 10.0, 0.01)
"""Samples at 100 Hz [s]."""


def _dry_then_wet() -> np.ndarray:
    """Per-wheel friction: 0.9 for 5 s, then 0.4."""
    return np.repeat(np.where(T < 5.0, 0.9, 0.4)[:, None], 4, axis=1)


def test_a_dip_to_0_55_on_the_dry_road_is_a_false_alarm_and_a_low_report_on_the_wet_one_is_not():
    wheel_mu = _dry_then_wet()
    estimate = np.full(T.size, 0.85)
    estimate[(T > 2.0) & (T < 2.3)] = 0.55
    estimate[T >= 5.0] = 0.3  # low, but on the wet road
    assert dry_minimum(estimate, wheel_mu) == 0.55
    assert dry_minimum(np.where(estimate == 0.55, 0.65, estimate), wheel_mu) == 0.65
    estimate[0] = 0.1  # the first sample is the prior, before any measurement
    assert dry_minimum(np.where(estimate == 0.55, 0.65, estimate), wheel_mu) == 0.65


def test_dry_means_every_wheel_dry():
    wheel_mu = np.full((T.size, 4), 0.9)
    wheel_mu[:, 0] = 0.3  # split friction: not a dry road
    assert math.isnan(dry_minimum(np.full(T.size, 0.2), wheel_mu))


def _tracked_after(delay: float, onset: float = 6.0) -> np.ndarray:
    """An estimate of the wet road's 0.4 that reads 0.7 until ``onset + delay``, and 0.4 + 0.02 after."""
    t = T
    tracked = t >= onset + delay
    return np.where(tracked, 0.42, 0.7)


def test_a_change_tracked_in_0_8_s_meets_the_goal_and_in_1_5_s_misses_it():
    true = np.where(T < 5.0, 0.9, 0.4)
    utilisation = np.where(T >= 6.0, 0.6, 0.1)  # the tyres use 0.6 of the new grip from t = 6 s
    fast = track_segment(T, _tracked_after(0.8), true, utilisation, 5.0, math.inf)
    assert fast.onset == pytest.approx(6.0)
    assert fast.track_time == pytest.approx(0.8)
    assert fast.max_error == pytest.approx(0.02)
    assert fast.rmse == pytest.approx(0.02)
    assert fast.met
    slow = track_segment(T, _tracked_after(1.5), true, utilisation, 5.0, math.inf)
    assert slow.track_time == pytest.approx(1.5)
    assert slow.max_error == pytest.approx(0.3)
    assert not slow.met


def test_the_rmse_counts_only_the_samples_where_the_tyres_keep_using_the_grip():
    true = np.full(T.size, 0.4)
    utilisation = np.where((T >= 6.0) & (T < 8.0), 0.6, 0.1)
    estimate = np.where(T < 8.0, 0.43, 0.35)  # 0.03 high while used, 0.05 low when not
    segment = track_segment(T, estimate, true, utilisation, 5.0, math.inf)
    assert segment.rmse == pytest.approx(0.03)
    assert segment.samples == 100  # 7.0 to 8.0 s: from onset + 1 s while used
    assert segment.max_error == pytest.approx(0.05)  # every sample after onset + 1 s
    assert segment.met


def test_an_estimate_that_leaves_the_band_at_the_end_never_tracked_and_a_grip_never_used_scores_nan():
    true = np.full(T.size, 0.4)
    utilisation = np.where(T >= 6.0, 0.6, 0.1)
    late_jump = np.where(T < 9.99, 0.4, 0.7)
    assert track_segment(T, late_jump, true, utilisation, 5.0, math.inf).track_time == math.inf
    unused = track_segment(T, true, true, np.zeros(T.size), 5.0, math.inf)
    assert math.isnan(unused.onset) and unused.samples == 0 and not unused.met


def test_coverage_counts_the_samples_within_three_sigma():
    true = np.full(T.size, 0.9)
    estimate = np.full(T.size, 0.7)
    std = np.where(T < 2.5, 0.05, 0.1)  # 3 sigma: 0.15 (truth outside) for the first quarter, 0.3 (inside) after
    assert coverage(estimate, std, true) == pytest.approx(750 / 999)  # the first sample excluded


def test_changes_are_the_jumps_of_some_wheel():
    wheel_mu = _dry_then_wet()
    wheel_mu[T >= 8.0, 2] = 0.42  # a drift of 0.02 is no change
    assert change_starts(T, wheel_mu) == [pytest.approx(5.0)]


def test_truth_is_held_from_its_last_sample():
    assert truth_at(np.array([0.0, 1.0, 2.0]), np.array([5.0, 6.0, 7.0]), np.array([0.5, 1.0, 2.5])).tolist() == [
        5.0,
        6.0,
        7.0,
    ]


def test_goal_score_of_a_run_takes_the_states_that_exist():
    """The truth of a simulated split-friction stop read 0.02 high with 0.01 std: covered (3 sigma = 0.03),
    0.04 high: not; per-side states scored where they exist, none invented; a calibration state without
    its truth is n/a."""
    result = simulate(SCENARIOS["split_mu"], duration=5.0)
    truth = result.truth
    left = truth.wheel_mu_x[:, 0]
    right = truth.wheel_mu_x[:, 1]
    std = np.full(truth.t.size, 0.01)
    estimate = EstimateSeries(
        truth.t.copy(), truth.mu_x + 0.02, truth.mu_y + 0.02, std, std,
        {"mu_x_left": left + 0.2, "mu_x_right": right.copy(), "radius_scale_front": np.ones(truth.t.size)},
    )  # fmt: skip
    g = goal_score(result, estimate)
    assert g.coverage_x == pytest.approx(1.0) and g.coverage_y == pytest.approx(1.0)
    assert math.isnan(g.dry_min_x)  # split friction: the road is not dry
    assert g.changes_x == () and g.changes_y == ()
    assert set(g.sides) == {"mu_x_left", "mu_x_right"}
    assert g.sides["mu_x_left"].rmse == pytest.approx(0.2)  # the left wheels brake on 0.3 under ABS: used
    assert g.calibration == {"radius_scale_front": None}  # a state without its truth in the run: n/a
    narrow = EstimateSeries(truth.t.copy(), truth.mu_x + 0.04, truth.mu_y, std, std)
    assert goal_score(result, narrow).coverage_x == pytest.approx(0.0)
