import math
import re

import numpy as np
import pytest

from tire_eucb.errors import EstimatorSettingsError, InputDataError
from tire_eucb.estimation.covariance import cap_variances, cholesky_lower, repair_covariance, upper_sqrt
from tire_eucb.estimation.excitation import excitation, sensitivity
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.process_model import ProcessModel
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import AxleState, State, StateLayout, VehicleState, state_layout
from tire_eucb.vehicle.wheels import Wheel


def test_measurement_structure_is_checked_and_nan_is_reported_not_raised():
    with pytest.raises(InputDataError, match="'wheel_speeds' must hold 4 numbers, got 3"):
        VehicleMeasurement(1.0, 0.0, 0.0, (0.0, 0.0), (1.0, 1.0, 1.0), 0.0, 0.0)
    with pytest.raises(InputDataError, match="'ax' must be a number"):
        VehicleMeasurement(1.0, 0.0, 0.0, (0.0, 0.0), (1.0,) * 4, "x", 0.0)
    m = VehicleMeasurement(1.0, 0.0, 0.0, (0.0, math.nan), np.ones(4), 0.0, 0.0)
    assert m.non_finite_field() == "steer"
    assert m.wheel_speeds == (1.0, 1.0, 1.0, 1.0)
    assert VehicleMeasurement(1.0, 0.0, 0.0, (0, 0), (1,) * 4, 0, 0, math.inf).non_finite_field() == "yaw_acceleration"


@pytest.mark.parametrize(
    ("field", "value", "expected"),
    [("mu_random_walk", 0.0, "> 0"), ("mu_max", 0.01, "> mu_min"), ("initial_mu", 2.0, "in [mu_min"),
     ("gate_probability", 1.0, "in (0, 1)"), ("gate_accept_after", 0, "integer >= 1"),
     ("ax_std", math.nan, "finite"), ("per_axle", 1, "true or false"), ("vx_std", -0.1, ">= 0"),
     ("relaxation_lateral", -1.0, ">= 0"), ("mu_correlation", 1.0, "in [0, 1)")],
)  # fmt: skip
def test_settings_errors_name_the_setting(field, value, expected):
    with pytest.raises(EstimatorSettingsError, match=rf"setting '{field}' must .*{re.escape(expected)}"):
        EstimatorSettings(**{field: value})


def test_state_layouts_map_wheels_to_states():
    vehicle = state_layout(EstimatorSettings())  # issue 18's defaults: the radius scales and steering offset too
    assert vehicle.names == ("mu_x", "mu_y", "vx_error", "vy_error", "radius_scale_front", "radius_scale_rear",
                             "steer_offset")  # fmt: skip
    assert vehicle.friction_names == ("mu_x", "mu_y")
    assert np.all(vehicle.wheel_mu_y == VehicleState.MU_Y)
    np.testing.assert_array_equal(vehicle.velocity_errors, [2, 3])
    axle = state_layout(EstimatorSettings(per_axle=True, velocity_correlation=0.0))
    assert axle.n_friction == 4
    assert axle.names[4:] == ("radius_scale_front", "radius_scale_rear", "steer_offset")
    np.testing.assert_array_equal(axle.mu_x_states, [AxleState.MU_X_FRONT, AxleState.MU_X_REAR])
    assert axle.velocity_errors.size == 0
    assert axle.wheel_mu_x[Wheel.RL] == AxleState.MU_X_REAR
    assert axle.wheel_mu_y[Wheel.FR] == AxleState.MU_Y_FRONT


def test_a_layout_takes_its_indices_from_its_entries():
    """Per-side friction and an extra nuisance state: wheels, axes, bounds and P0 follow from the entries."""
    left, right = (Wheel.FL, Wheel.RL), (Wheel.FR, Wheel.RR)
    states = (
        State("mu_x_left", 0.7, 0.3, 0.05, 1.5, 0.1, friction_axis="x", road=0, wheels=left),
        State("mu_y_left", 0.7, 0.3, 0.05, 1.5, 0.1, friction_axis="y", road=0, wheels=left),
        State("mu_x_right", 0.7, 0.3, 0.05, 1.5, 0.1, friction_axis="x", road=1, wheels=right),
        State("mu_y_right", 0.7, 0.3, 0.05, 1.5, 0.1, friction_axis="y", road=1, wheels=right),
        State("radius_scale_front", 1.0, 0.01, 0.9, 1.1, 1e-4),
    )
    layout = StateLayout(states, friction_correlation=0.5)
    assert layout.n_friction == 4 and layout.index("radius_scale_front") == 4
    np.testing.assert_array_equal(layout.wheel_mu_x, [0, 2, 0, 2])
    np.testing.assert_array_equal(layout.wheel_mu_y, [1, 3, 1, 3])
    np.testing.assert_array_equal(layout.mu_y_states, [1, 3])
    np.testing.assert_array_equal(layout.lower, [0.05] * 4 + [0.9])
    np.testing.assert_allclose(layout.covariance[0, 3], 0.5 * 0.09)
    np.testing.assert_array_equal(layout.covariance[4], [0.0] * 4 + [0.01**2])
    q = ProcessModel(layout).noise(2.0)  # random walks: q_i q_j dt, correlated as P0
    np.testing.assert_allclose(q[0, 2], 0.5 * 0.1**2 * 2.0)
    np.testing.assert_allclose(q[4], [0.0] * 4 + [1e-8 * 2.0])
    with pytest.raises(ValueError, match="friction states must come first"):
        StateLayout(states[4:] + states[:4])
    with pytest.raises(ValueError, match="leaves a wheel without a mu_x state"):
        _ = StateLayout(states[1:]).wheel_mu_x


def test_covariance_repair_and_upper_factor():
    bad = np.array([[1.0, 2.0], [2.0 + 1e-12, 1.0]])  # eigenvalues 3 and -1, slightly unsymmetric
    fixed = repair_covariance(bad)
    assert np.allclose(fixed, fixed.T)
    assert np.linalg.eigvalsh(fixed).min() > 0
    u = upper_sqrt(bad)
    assert np.allclose(u, np.triu(u))
    np.testing.assert_allclose(u.T @ u, fixed, atol=1e-9)
    good = np.array([[4.0, 1.0], [1.0, 2.0]])
    np.testing.assert_allclose(upper_sqrt(good).T @ upper_sqrt(good), good)


def test_direct_cholesky_is_numpys_factor_and_refuses_an_indefinite_matrix():
    rng = np.random.default_rng(3)
    for n in (2, 4, 6):
        b = rng.standard_normal((n, n)) * rng.uniform(1e-3, 10.0, n)
        p = b @ b.T + 1e-6 * np.eye(n)
        assert np.array_equal(cholesky_lower(p), np.linalg.cholesky(p))
    assert cholesky_lower(np.array([[1.0, 2.0], [2.0, 1.0]])) is None


def test_variance_cap_keeps_correlation():
    p = np.array([[1.0, 0.3], [0.3, 0.04]])
    capped = cap_variances(p, 0.09)
    np.testing.assert_allclose(np.diag(capped), [0.09, 0.04])
    assert capped[0, 1] / math.sqrt(capped[0, 0] * capped[1, 1]) == pytest.approx(0.3 / math.sqrt(0.04))


def test_excitation_of_a_linear_model_is_its_noise_normalised_slope():
    j_true = np.array([[2.0, 0.0], [0.0, 0.5]])
    p = np.array([[0.04, 0.01], [0.01, 0.09]])
    pxz = p @ j_true.T  # exact for a linear model
    j = sensitivity(pxz, p)
    np.testing.assert_allclose(j, j_true)
    np.testing.assert_allclose(excitation(j, np.diag([0.25, 0.25])), [4.0, 1.0])
