"""Scenario schedules and the meaning of the truth friction."""

import numpy as np
import pytest

from tire_eucb.simulation.estimator_files import identify_eucb, nominal_load
from tire_eucb.simulation.run import default_tire, default_vehicle, simulate
from tire_eucb.simulation.scenarios import MU_STEP_TIME, SCENARIOS, iso_lane_change
from tire_eucb.simulation.truth_tire import TruthTire


def test_mu_step_switches_at_the_documented_time():
    friction = SCENARIOS["mu_step"].friction
    np.testing.assert_array_equal(friction(MU_STEP_TIME - 1e-6), 0.9)
    np.testing.assert_array_equal(friction(MU_STEP_TIME), 0.4)
    assert SCENARIOS["mu_step"].step_time == MU_STEP_TIME


def test_every_documented_scenario_exists():
    assert set(SCENARIOS) >= {"mu_step", "double_lane_change", "brake_low_mu", "split_mu", "cruise"}
    assert SCENARIOS["cruise"].duration == 60.0


def test_iso_lane_change_geometry():
    path = iso_lane_change(10.0)
    assert path(10.0 + 15.0) == 0.0
    assert path(10.0 + 45.0) == pytest.approx(3.5)
    assert path(10.0 + 60.0) == pytest.approx(3.5)
    assert path(10.0 + 95.0) == pytest.approx(0.0)


def test_split_mu_truth_is_the_load_weighted_mean():
    result = simulate(SCENARIOS["split_mu"], duration=0.5)
    truth = result.truth
    expected = (truth.wheel_mu_x * truth.fz).sum(axis=1) / truth.fz.sum(axis=1)
    np.testing.assert_allclose(truth.mu_x, expected)
    assert np.all((truth.mu_x > 0.3) & (truth.mu_x < 0.9))
    np.testing.assert_array_equal(truth.wheel_mu_x[:, [0, 2]], 0.3)


def test_friction_scale_scales_the_identified_friction():
    """The truth's premise: the similarity scale 0.7 gives an EUCB fit with 0.7 times the friction."""
    tire, fz0 = default_tire(), nominal_load(default_vehicle())
    reference = identify_eucb(tire, fz0)
    c = tire.resolved
    scaled_tire = tire.with_coefficients(LMUX=0.7, LMUY=0.7, LHX=0.7 * c["LHX"], LHY=0.7 * c["LHY"])
    scaled = identify_eucb(scaled_tire, fz0)
    assert scaled.mu_x == pytest.approx(0.7 * reference.mu_x, rel=0.03)
    assert scaled.mu_y == pytest.approx(0.7 * reference.mu_y, rel=0.03)
    assert scaled.kx == pytest.approx(reference.kx, rel=0.05)


def test_truth_tire_is_the_stretched_curve():
    """Similarity: F(s; lambda) = lambda F(s / lambda; 1) for pure slip, to rounding."""
    truth = TruthTire(default_tire())
    scale = np.array([0.3, 0.5, 0.8, 1.0])
    fz, vx, zero = np.full(4, 4000.0), np.full(4, 20.0), np.zeros(4)
    for slip in (0.004, -0.02, 0.06):
        fx, _ = truth.forces(np.full(4, slip), zero, fz, vx, scale, scale)
        fx1, _ = truth.forces(slip / scale, zero, fz, vx, np.ones(4), np.ones(4))
        np.testing.assert_allclose(fx, scale * fx1, rtol=1e-9)
        _, fy = truth.forces(zero, np.full(4, slip), fz, vx, scale, scale)
        _, fy1 = truth.forces(zero, slip / scale, fz, vx, np.ones(4), np.ones(4))
        np.testing.assert_allclose(fy, scale * fy1, rtol=1e-3)  # alpha enters through tan: ~1e-4


def test_truth_tire_is_the_stretched_curve_in_combined_slip():
    """Similarity holds for combined slip too: the weights G_xa, G_yk see the slips over lambda."""
    truth = TruthTire(default_tire())
    scale = np.array([0.3, 0.5, 0.8, 1.0])
    fz, vx, one = np.full(4, 4000.0), np.full(4, 20.0), np.ones(4)
    for kappa, alpha in ((0.01, 0.02), (-0.03, 0.05), (0.06, -0.08)):
        fx, fy = truth.forces(kappa * scale, alpha * scale, fz, vx, scale, scale)
        fx1, fy1 = truth.forces(kappa * one, alpha * one, fz, vx, one, one)
        np.testing.assert_allclose(fx, scale * fx1, rtol=1e-3)
        np.testing.assert_allclose(fy, scale * fy1, rtol=1e-3)


def test_truth_tire_on_a_low_friction_road_stays_inside_its_friction_ellipse():
    """On lambda = 0.35 the combined force reaches as far out of the pure-slip peaks' ellipse as on the
    test road (about 3 % for the shipped file), not 27 % as with the file's weights at unscaled slips."""
    truth = TruthTire(default_tire(), wheel_side=None)  # a grid of points, not four wheels
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 121), np.radians(np.linspace(-15.0, 15.0, 121)))
    fz, vx = np.full(kappa.shape, 4000.0), np.full(kappa.shape, 20.0)
    reach = []
    for lam in (1.0, 0.35):
        scale = np.full(kappa.shape, lam)
        fx, fy = truth.forces(kappa, alpha, fz, vx, scale, scale)
        fx_peak, fy_peak = np.abs(fx[60]).max(), np.abs(fy[:, 60]).max()  # alpha = 0 row, kappa = 0 column
        reach.append(np.hypot(fx / fx_peak, fy / fy_peak).max())
    assert reach[0] < 1.06
    assert reach[1] == pytest.approx(reach[0], abs=0.01)
