"""A tyre on the other side of the car than its file describes is the file's mirror image (TYRESIDE)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tire_eucb.errors import TireFileError
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import MeasurementModel
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import state_layout
from tire_eucb.models.brush_tire import brush_tire_from_mapping, load_brush_tire, write_brush_tire
from tire_eucb.models.magic_formula import mf_forces, read_tir
from tire_eucb.models.registry import OperatingPoints, aligning_moment, evaluate, model_names
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.vehicle.parameters import load_vehicle
from tire_eucb.vehicle.wheels import WHEEL_SIDES, Wheel

ROOT = Path(__file__).resolve().parents[2]
TIRES = ROOT / "config" / "tires"
MF61 = read_tir(TIRES / "MagicFormula61_Parameters.tir")  # TYRESIDE = 'RIGHT'
SHIPPED = load_brush_tire(TIRES / "mf61_eucb.yaml")  # identified from it: side right
WITH_MOMENT = replace(SHIPPED, a=0.1)

RNG = np.random.default_rng(7)
N = 200
POINTS = OperatingPoints(
    kappa=RNG.uniform(-0.3, 0.3, N),
    alpha=RNG.uniform(-0.2, 0.2, N),
    fz=RNG.uniform(500.0, 7000.0, N),
    gamma=RNG.uniform(-0.05, 0.05, N),
    vx=RNG.uniform(2.0, 30.0, N),
)
NEGATED = replace(POINTS, alpha=-POINTS.alpha, gamma=-POINTS.gamma)  # type: ignore[operator]


def test_the_files_name_their_side_and_a_file_without_one_is_left():
    assert MF61.side == "right"
    assert SHIPPED.side == "right"
    assert read_tir(TIRES / "MagicFormula52_Parameters.tir").side == "left"  # no TYRESIDE: MFeval's 'LEFT'
    assert load_brush_tire(TIRES / "paper_sim.yaml").side == "left"


def test_a_side_that_is_no_side_is_refused(tmp_path: Path):
    text = (TIRES / "MagicFormula61_Parameters.tir").read_text().replace("'RIGHT'", "'MIDDLE'")
    (tmp_path / "bad.tir").write_text(text)
    with pytest.raises(TireFileError, match=r"TYRESIDE: 'MIDDLE' is not a side"):
        read_tir(tmp_path / "bad.tir")
    (tmp_path / "blank.tir").write_text(text.replace("'MIDDLE'", ""))
    assert read_tir(tmp_path / "blank.tir").side == "left"  # blank: not given
    core = {"kx": 9e4, "ky": 4e4, "mu_x": 1.0, "mu_y": 0.9, "fz_nominal": 4000.0}
    with pytest.raises(TireFileError, match=r"key 'side' must be one of \['left', 'right'\], got 'up'"):
        brush_tire_from_mapping({**core, "side": "up"})
    with pytest.raises(TireFileError, match=r"key 'side' must be text"):
        brush_tire_from_mapping({**core, "side": 1})


def test_the_yaml_side_is_written_and_read_back(tmp_path: Path):
    write_brush_tire(SHIPPED, tmp_path / "t.yaml")
    assert 'side: "right"' in (tmp_path / "t.yaml").read_text()
    assert load_brush_tire(tmp_path / "t.yaml") == replace(SHIPPED, source=str(tmp_path / "t.yaml"))
    write_brush_tire(replace(SHIPPED, side="left"), tmp_path / "l.yaml")
    assert "side" not in (tmp_path / "l.yaml").read_text()  # the default is left out


@pytest.mark.parametrize("model", [m for m in model_names() if m != "eucb-dynamic"])  # its tyre needs eq 30's keys
def test_every_model_mirrored_is_the_model_at_negated_alpha_and_gamma_with_negated_fy_and_mz(model: str):
    tire = MF61 if model == "mf" else WITH_MOMENT
    own = "right"
    fx, fy = evaluate(model, tire, POINTS, "left")
    fx0, fy0 = evaluate(model, tire, NEGATED, own)
    np.testing.assert_allclose(fx, fx0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fy, -fy0, rtol=0, atol=1e-12)
    mz, mz0 = aligning_moment(model, tire, POINTS, "left"), aligning_moment(model, tire, NEGATED, own)
    assert (mz is None) == (mz0 is None)
    if mz is not None and mz0 is not None:
        np.testing.assert_allclose(mz, -mz0, rtol=0, atol=1e-12)
    same = evaluate(model, tire, POINTS, own)
    np.testing.assert_array_equal(same[1], evaluate(model, tire, POINTS)[1])  # the own side: the file as given


def test_a_mirrored_brush_tyre_is_the_tyre_with_its_offsets_negated():
    """The brush kernels are odd in alpha, so the mirror only flips the offsets' lateral sign."""
    flipped = replace(SHIPPED, alpha_offset=-SHIPPED.alpha_offset, fy_offset=-SHIPPED.fy_offset)
    for model in ("eucb", "dugoff", "daucb", "combinator"):
        fx, fy = evaluate(model, SHIPPED, POINTS, "left")
        fx1, fy1 = evaluate(model, flipped, POINTS)
        np.testing.assert_allclose(fx, fx1, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(fy, fy1, rtol=1e-12, atol=1e-9)
    assert SHIPPED.alpha_offsets(WHEEL_SIDES).tolist() == [-SHIPPED.alpha_offset, SHIPPED.alpha_offset] * 2
    shift = 1000.0 * SHIPPED.fy_offset
    assert SHIPPED.fy_shift(1000.0, WHEEL_SIDES).tolist() == pytest.approx([-shift, shift] * 2)


def test_the_truth_tyre_mirrors_the_wheels_on_the_other_side():
    """TruthTire at friction scale 1: the right wheels (the file's side) are MF as given, the left ones MF at
    negated alpha with F_y negated, to 1e-12."""
    kappa = np.array([0.02, -0.05, 0.1, 0.0])
    alpha = np.array([0.03, -0.01, 0.0, 0.08])
    fz = np.array([4000.0, 3500.0, 3000.0, 2500.0])
    vx = np.full(4, 20.0)
    fx, fy = TruthTire(MF61).forces(kappa, alpha, fz, vx, np.ones(4), np.ones(4))
    fx_own, fy_own = mf_forces(MF61, kappa, alpha, fz, vx=vx)
    fx_neg, fy_neg = mf_forces(MF61, kappa, -alpha, fz, vx=vx)
    right, left = [Wheel.FR, Wheel.RR], [Wheel.FL, Wheel.RL]
    np.testing.assert_allclose(fx[right], fx_own[right], rtol=0, atol=1e-12)
    np.testing.assert_allclose(fy[right], fy_own[right], rtol=0, atol=1e-12)
    np.testing.assert_allclose(fx[left], fx_neg[left], rtol=0, atol=1e-12)
    np.testing.assert_allclose(fy[left], -fy_neg[left], rtol=0, atol=1e-12)


def test_four_tyres_of_one_file_cancel_sideways_at_zero_slip():
    """Running straight on free-rolling wheels, the filter's model of the shipped car and tyre sums to no lateral
    force: each wheel carries its offsets' residual force (about 40-50 N), the left and right ones opposite.
    Unmirrored, the four summed to -0.12 m/s^2 of lateral acceleration."""
    vehicle = load_vehicle(ROOT / "config" / "vehicles" / "passenger_car.yaml")
    model = MeasurementModel(vehicle, SHIPPED, state_layout(EstimatorSettings()))
    speeds = 25.0 / np.asarray(vehicle.wheel_radii())
    context = model.prepare(VehicleMeasurement(25.0, 0.0, 0.0, (0.0, 0.0), speeds, 0.0, 0.0))
    _, fy = model.wheel_forces(np.array([0.9, 0.9]), context)
    assert np.all(np.abs(fy) > 30.0)
    assert fy[Wheel.FL] == pytest.approx(-fy[Wheel.FR], abs=1e-9)
    assert fy[Wheel.RL] == pytest.approx(-fy[Wheel.RR], abs=1e-9)
    assert abs(np.sum(fy)) / vehicle.mass < 1e-12
    unmirrored = np.sum(SHIPPED.fy_shift(context.fz)) - np.sum(context.ky * SHIPPED.alpha_offset)
    assert unmirrored / vehicle.mass == pytest.approx(-0.12, abs=0.01)  # what the four gave before


def test_the_simulated_car_runs_straight_without_crabbing():
    """The simulator's truth mirrors its left wheels: running straight, the car has no side slip and the
    lateral forces cancel on each axle (unmirrored, four right tyres held it at a side slip of -0.003 m/s)."""
    from tire_eucb.simulation.run import simulate
    from tire_eucb.simulation.scenarios import SCENARIOS

    truth = simulate(SCENARIOS["brake_low_mu"], duration=1.5).truth
    assert np.max(np.abs(truth.vy)) < 1e-12
    assert np.min(np.abs(truth.fy[-1])) > 5.0  # the offsets are at work (S_Hy and S_Vy nearly cancel)
    np.testing.assert_allclose(truth.fy[:, Wheel.FL], -truth.fy[:, Wheel.FR], rtol=0, atol=1e-9)
    np.testing.assert_allclose(truth.fy[:, Wheel.RL], -truth.fy[:, Wheel.RR], rtol=0, atol=1e-9)


def test_eval_takes_the_side_the_tyre_is_mounted_on(tmp_path: Path):
    """``tire-eucb eval --side``: default the file's own side (MF61's right); on the left the mirror image."""
    import csv
    import subprocess
    import sys

    (tmp_path / "in.csv").write_text("fz,kappa,alpha,gamma\n4000,0.02,0.05,0.01\n4000,-0.1,-0.03,0\n")

    def run(*side: str) -> list[dict[str, float]]:
        out = tmp_path / f"out{'_'.join(side)}.csv"
        done = subprocess.run(
            [sys.executable, "-m", "tire_eucb", "eval", "--model", "mf", "--tire",
             str(TIRES / "MagicFormula61_Parameters.tir"), "--input", str(tmp_path / "in.csv"), "--output", str(out),
             *side],
            capture_output=True, text=True, timeout=120, check=False,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        with out.open() as handle:
            return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(handle)]

    own, right, left = run(), run("--side", "right"), run("--side", "left")
    assert own == right
    for row, mirrored in zip(own, left, strict=True):
        fx, fy = mf_forces(MF61, row["kappa"], -row["alpha"], row["fz"], -row["gamma"])
        assert mirrored["fx"] == pytest.approx(float(fx), rel=1e-9)
        assert mirrored["fy"] == pytest.approx(-float(fy), rel=1e-9)
        assert mirrored["fy"] != pytest.approx(row["fy"], rel=1e-3)
