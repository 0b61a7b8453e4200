"""Adding a tyre model is a kernel and one registry entry: here both live in the test.

A friction-limited linear tyre (``F = k S``, clipped at ``mu F_z`` per direction) is registered
in :data:`tire_eucb.models.registry.MODELS` for the test only, then evaluated through
``tire-eucb eval`` (the command's own code: its ``--model`` choices, the practical-slip wrapper
with a tyre YAML, the brush equivalent of a ``.tir`` file) and through the filter's measurement
model (its ``force_model`` lookup, sigma points). No package file knows the model.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from estimation.plain_settings import plain

from tire_eucb.cli import main
from tire_eucb.errors import UsageError
from tire_eucb.estimation.force_models import aligning_moment_unavailable, force_model
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import MeasurementModel
from tire_eucb.estimation.state import state_layout
from tire_eucb.kinematics import theoretical_from_practical
from tire_eucb.models import registry
from tire_eucb.models.brush_tire import BrushCoefficients, BrushTire, load_brush_tire
from tire_eucb.models.magic_formula import read_tir
from tire_eucb.models.magic_formula.brush_equivalent import brush_equivalent
from tire_eucb.models.tire_model import OperatingPoints, Slips, TireModel
from tire_eucb.vehicle.parameters import load_vehicle

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "config" / "tires" / "paper_sim.yaml"
MF61 = ROOT / "config" / "tires" / "MagicFormula61_Parameters.tir"
CAR = ROOT / "config" / "vehicles" / "passenger_car.yaml"

FloatArray = np.ndarray


def linear_model(slips: Slips, fz: FloatArray, c: BrushCoefficients) -> tuple[FloatArray, FloatArray]:
    """The test's tyre: linear in the theoretical slips up to the friction limit of each direction."""
    limit_x, limit_y = c.mu_x * np.maximum(fz, 0.0), c.mu_y * np.maximum(fz, 0.0)
    return np.clip(c.kx * slips.sx, -limit_x, limit_x), np.clip(c.ky * slips.sy, -limit_y, limit_y)


@pytest.fixture
def linear(monkeypatch: pytest.MonkeyPatch) -> TireModel:
    model = TireModel("linear", linear_model, estimator=True)
    monkeypatch.setitem(registry.MODELS, "linear", model)
    return model


def by_hand(tire: BrushTire, kappa: FloatArray, alpha: FloatArray, fz: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The linear tyre with the YAML's offsets and direction friction, written out."""
    slips = theoretical_from_practical(kappa, alpha + tire.alpha_offset)
    c = tire.coefficients(fz, sx=slips.sx)
    fx = np.clip(c.kx * slips.sx, -c.mu_x * fz, c.mu_x * fz)
    fy = np.clip(c.ky * slips.sy, -c.mu_y * fz, c.mu_y * fz) + tire.fy_offset * fz
    return fx, fy


POINTS = {
    "fz": np.array([4000.0, 4000.0, 2500.0, 6000.0, 0.0]),
    "kappa": np.array([0.0, 0.01, -0.2, 0.05, 0.1]),
    "alpha": np.array([0.0, -0.02, 0.1, 0.01, 0.05]),
}


def run_eval(tmp_path: Path, tire: Path) -> dict[str, FloatArray]:
    source = tmp_path / "points.csv"
    with source.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(list(POINTS))
        writer.writerows(zip(*POINTS.values(), strict=True))
    out = tmp_path / f"forces_{tire.suffix[1:]}.csv"
    assert main(["eval", "--model", "linear", "--tire", str(tire), "--input", str(source), "--output", str(out)]) == 0
    with out.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {key: np.array([float(row[key]) for row in rows]) for key in rows[0]}


def test_eval_offers_and_evaluates_a_registered_model_with_a_tyre_yaml(linear: TireModel, tmp_path: Path) -> None:
    table = run_eval(tmp_path, PAPER)
    assert "mz" not in table  # the model declares no aligning moment
    fx, fy = by_hand(load_brush_tire(PAPER), POINTS["kappa"], POINTS["alpha"], POINTS["fz"])
    np.testing.assert_allclose(table["fx"], fx, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(table["fy"], fy, rtol=1e-9, atol=1e-9)
    assert np.count_nonzero(table["fx"]) == 3  # zero slip, zero load: zero force


def test_eval_runs_a_registered_model_on_a_tir_files_brush_equivalent(linear: TireModel, tmp_path: Path) -> None:
    table = run_eval(tmp_path, MF61)
    tire = read_tir(MF61)
    c = brush_equivalent(tire, POINTS["fz"], 0.0, None, None)
    slips = theoretical_from_practical(POINTS["kappa"], POINTS["alpha"])
    np.testing.assert_allclose(table["fx"], np.clip(c.kx * slips.sx, -c.mu_x * POINTS["fz"], c.mu_x * POINTS["fz"]))
    np.testing.assert_allclose(table["fy"], np.clip(c.ky * slips.sy, -c.mu_y * POINTS["fz"], c.mu_y * POINTS["fz"]))


def test_an_unregistered_model_is_refused() -> None:
    assert "linear" not in registry.model_names()  # the fixture's entry went with its test
    with pytest.raises(UsageError, match="unknown model 'linear'"):
        registry.evaluate("linear", load_brush_tire(PAPER), OperatingPoints(0.0, 0.0, 4000.0))
    with pytest.raises(SystemExit):
        main(["eval", "--model", "linear", "--tire", str(PAPER), "--input", "x.csv", "--output", "y.csv"])


def test_the_filter_uses_a_registered_model_over_sigma_points(linear: TireModel) -> None:
    assert "linear" in registry.estimator_model_names()
    assert aligning_moment_unavailable("linear", load_brush_tire(PAPER)) == "force model linear gives none"
    vehicle, tire = load_vehicle(CAR), load_brush_tire(PAPER)
    layout = state_layout(plain(per_axle=False, velocity_correlation=0.0))  # friction alone: (mu_x, mu_y)
    model = MeasurementModel(vehicle, tire, layout, force_model("linear"))
    cornering = VehicleMeasurement(20.0, 0.3, 0.25, (0.04, 0.04), [20.0 / r for r in vehicle.wheel_radii()], 0.0, 4.0)
    context = model.prepare(cornering)
    states = np.array([[1.0, 0.9], [0.5, 0.2], [1.2, 0.05]])
    _, fy = model.wheel_forces(states, context)
    assert fy.shape == (3, 4)
    mu_y = states[:, 1:2] * context.load_factor_y
    expected = np.clip(context.ky * context.slips.sy, -mu_y * context.fz, mu_y * context.fz) + context.fy_offset
    np.testing.assert_array_equal(fy, expected)
    saturated = np.isclose(np.abs(fy[2] - context.fy_offset), 0.05 * context.load_factor_y * context.fz)
    assert saturated[:2].all()  # the front wheels of the low-friction sigma point slide
    predicted = model.predict(states, context)
    assert predicted.shape == (3, 2)
    assert predicted[0, 1] == predicted[1, 1] > predicted[2, 1] > 0.0  # linear below the limit, less a_y beyond


def test_the_choice_lists_are_the_registrys() -> None:
    from tire_eucb.pipeline.parameters import PARAMETERS

    force_model = next(spec for spec in PARAMETERS if spec.name == "force_model")
    assert force_model.choices == registry.estimator_model_names() == ("eucb", "daucb", "dugoff")
    assert registry.fit_model_names() == ("eucb", "eucb-dynamic", "mf")
    names = ("eucb", "eucb-dynamic", "aaucb", "saucb", "daucb", "combinator", "dugoff", "dugoff-modified", "mf")
    assert registry.model_names() == names
