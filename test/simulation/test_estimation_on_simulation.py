"""The estimator on simulated drives: it converges with excitation and stays put without."""

import math

import numpy as np
import pytest
from estimation.plain_settings import plain

from tire_eucb.estimation.settings import PRIOR_MU
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.simulation.estimator_files import estimator_vehicle
from tire_eucb.simulation.evaluation import EstimateSeries, run_pipeline, score
from tire_eucb.simulation.run import simulate
from tire_eucb.simulation.scenarios import SCENARIOS


def test_converges_under_braking_on_a_known_friction():
    """Truth motion, the filter before issue 18's rules: 1 s after the brakes come on (0.25 g on mu 0.3) the
    estimate is within 0.05.

    0.05, not less: the true tyre is the Magic Formula, the filter's EUCB; their F_x curves
    differ by up to 10 % below the peak (:mod:`tire_eucb.simulation.estimator_files`), ~0.02 in mu here.
    Issue 18's defaults hold this stop at the prior 0.7 (excitation 0.69 at the prior with the
    rolling-radius state's spread, below the threshold 1).
    """
    result = simulate(SCENARIOS["brake_low_mu"], duration=4.0)
    truth = result.truth
    estimator = FrictionEstimator(estimator_vehicle(result.vehicle, result.tire), result.reference, plain())
    mu = []
    for k in range(truth.t.size):
        mu.append(estimator.step(float(truth.t[k]), truth.measurement(k)).mu_x)
    late = np.array(mu)[truth.t >= 3.0]
    assert abs(late.mean() - truth.mu_x[-1]) < 0.05
    assert mu[0] == PRIOR_MU  # it did move there from the mid-range prior


def test_does_not_move_while_cruising():
    result = simulate(SCENARIOS["cruise"], duration=20.0)
    s = score(result, run_pipeline(result))
    assert s.excited_fraction == 0.0
    assert s.false_move <= 0.05


def test_scores_of_a_known_error():
    """A straight stop read 0.1 high in x and 0.2 high in y: only x is excited, so the benchmark's RMSE
    is 0.1; the published RMSE counts both from the first excited sample on, sqrt((0.1^2 + 0.2^2) / 2)."""
    result = simulate(SCENARIOS["brake_low_mu"], duration=4.0)
    truth = result.truth
    estimate = EstimateSeries(truth.t.copy(), truth.mu_x + 0.1, truth.mu_y + 0.2)
    s = score(result, estimate)
    assert np.isnan(s.rmse_y)
    assert s.rmse == pytest.approx(0.1)
    assert s.rmse_published == pytest.approx(np.sqrt((0.1**2 + 0.2**2) / 2.0))
    assert s.settle == math.inf  # never within 0.05


def test_scoring_from_a_higher_utilisation():
    """An error only below utilisation 0.5 counts when scoring from 0.3, not from 0.5."""
    result = simulate(SCENARIOS["brake_low_mu"], duration=4.0)
    truth = result.truth
    below = truth.utilisation_x < 0.5
    estimate = EstimateSeries(truth.t.copy(), truth.mu_x + np.where(below, 0.1, 0.0), truth.mu_y)
    between = below & (truth.utilisation_x >= 0.3)
    assert between.any() and not below.all()
    from_default, from_half = score(result, estimate), score(result, estimate, 0.5)
    assert from_default.rmse_x == pytest.approx(0.1 * np.sqrt(between.sum() / (truth.utilisation_x >= 0.3).sum()))
    assert from_half.rmse_x == 0.0
    half = (truth.utilisation_x >= 0.5) | (truth.utilisation_y >= 0.5)
    assert from_half.excited_fraction == pytest.approx(half.mean())
