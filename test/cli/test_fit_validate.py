"""``tire-eucb fit`` and ``tire-eucb validate`` end to end, on synthetic test files in both layouts."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tire_eucb.identification.synthetic import SweepPlan, synthetic_run, write_csv, write_ttc_dat, write_ttc_mat
from tire_eucb.models.brush_tire import load_brush_tire
from tire_eucb.models.magic_formula import read_tir

ROOT = Path(__file__).resolve().parents[2]
MF61 = ROOT / "config" / "tires" / "MagicFormula61_Parameters.tir"
PLAN = SweepPlan(load_factors=(0.5, 0.8, 1.1), sweep_duration=3.0, warmup_duration=3.0)


def run_cli(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "tire_eucb", *map(str, args)], capture_output=True, text=True, timeout=300, check=False
    )


@pytest.fixture(scope="module")
def data(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("data")
    run = synthetic_run(MF61, PLAN, seed=4)
    paths = {"dat": folder / "run.dat", "mat": folder / "run.mat", "csv": folder / "run.csv"}
    write_ttc_dat(run, paths["dat"])
    write_ttc_mat(run, paths["mat"])
    steady = (run.phase != "warm-up") & (run.phase != "transition")  # a CSV holds steady points only
    write_csv(run.measurements.select(steady), paths["csv"])
    return paths


@pytest.mark.parametrize("kind", ["dat", "mat", "csv"])
def test_fit_eucb_writes_a_tyre_and_a_report(tmp_path: Path, data: dict[str, Path], kind: str) -> None:
    out, report = tmp_path / "tire.yaml", tmp_path / "report"
    result = run_cli("fit", "--model", "eucb", "--data", data[kind], "--output", out, "--report", report)
    assert result.returncode == 0, result.stderr
    tire = load_brush_tire(out)
    mf = read_tir(MF61)
    # the identified friction is near the Magic Formula's peak friction at the nominal load (D/F_z, 4.E13)
    assert tire.mu_x == pytest.approx(mf.coefficient("PDX1"), rel=0.15)
    assert tire.mu_y == pytest.approx(mf.coefficient("PDY1"), rel=0.15)
    with (report / "fit_deviation.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    whole = {r["channel"]: float(r["epsilon_percent"]) for r in rows if r["fz"] == ""}
    assert set(whole) == {"fx", "fy"} and all(0 < eps < 20 for eps in whole.values())
    assert len([r for r in rows if r["fz"]]) == 2 * len(PLAN.load_factors)
    assert (report / "fig15_fx_pure_fit.png").stat().st_size > 10_000
    assert (
        "converge" in (report / "fit_report.txt").read_text() or "satisfied" in (report / "fit_report.txt").read_text()
    )


def test_fit_mf_with_combined_and_validate(tmp_path: Path, data: dict[str, Path]) -> None:
    tire, tir, report = tmp_path / "tire.yaml", tmp_path / "fit.tir", tmp_path / "validation"
    assert run_cli("fit", "--model", "eucb-dynamic", "--data", data["dat"], "--output", tire).returncode in (0, 1)
    fit_report = tmp_path / "fit_mf"
    args = ("--model", "mf", "--combined", "--data", data["dat"], "--output", tir, "--report", fit_report)
    result = run_cli("fit", *args)
    assert result.returncode in (0, 1), result.stderr
    assert read_tir(tir).fitting_type == "6.1"
    text = (fit_report / "fit_report.txt").read_text()
    assert "solver: " in text
    pcx1 = next(line for line in text.splitlines() if line.strip().startswith("PCX1: fitted"))
    assert float(pcx1.split()[-1]) == pytest.approx(read_tir(tir).coefficient("PCX1"), rel=1e-5)
    result = run_cli("validate", "--data", data["dat"], "--tire", tire, "--mf", tir, "--report", report)
    assert result.returncode == 0, result.stderr
    with (report / "deviation.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == ["model", "channel", "fz", "alpha", "epsilon_percent"]
    models = {r["model"] for r in rows}
    assert {"eucb", "eucb-dynamic", "daucb", "combinator", "dugoff", "dugoff-modified", "mf", "combinator-mf"} <= models
    # one row per model x channel x load level x slip-angle level, plus the whole set
    per_group = [r for r in rows if r["model"] == "eucb" and r["channel"] == "fx" and r["fz"]]
    assert len(per_group) == len(PLAN.load_factors) * len(PLAN.combined_slip_angles)
    whole = {(r["model"], r["channel"]): float(r["epsilon_percent"]) for r in rows if r["fz"] == ""}
    assert all(np.isfinite(v) and v > 0 for v in whole.values())
    # the data come from a Magic Formula tyre, so MF with fitted combined coefficients wins
    assert whole[("mf", "fx")] < whole[("eucb", "fx")] and whole[("mf", "fy")] < whole[("eucb", "fy")]
    assert "Table" not in result.stdout and "eucb" in result.stdout
    assert len(list(report.glob("*_vs_eucb_*.png"))) == 4 * 2 * len(PLAN.combined_slip_angles)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["fit", "--model", "eucb", "--data", "nope.dat", "--output", "x.yaml"], "nope.dat"),
        (["fit", "--model", "eucb", "--data", "x.txt", "--output", "x.yaml"], "x.txt"),
        (["fit", "--model", "eucb", "--combined", "--data", "x.dat", "--output", "x.yaml"], "--model mf only"),
        (["validate", "--data", "x.dat", "--tire", "missing.yaml", "--report", "r"], "missing.yaml"),
        (["fit", "--model", "eucb", "--data", "x.dat", "--output", "x.tir"], "writes a .yaml or .yml file"),
        (["fit", "--model", "mf", "--data", "x.dat", "--output", "x.yaml"], "--model mf writes a .tir file"),
        (["fit", "--model", "eucb", "--data", "x.dat", "--output", "x.yaml", "--fz-nominal", "inf"], "finite"),
    ],
)
def test_bad_input_one_line_exit_2(tmp_path: Path, args: list[str], message: str) -> None:
    (tmp_path / "x.txt").write_text("hello\n")
    result = subprocess.run(
        [sys.executable, "-m", "tire_eucb", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        cwd=tmp_path,
    )
    assert result.returncode == 2
    assert message in result.stderr and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert not (tmp_path / "x.yaml").exists()


def test_validate_without_combined_points_is_one_clear_error(tmp_path: Path) -> None:
    run = synthetic_run(MF61, SweepPlan(load_factors=(0.6, 1.0), combined_slip_angles=(), sweep_duration=2.0), seed=1)
    write_ttc_dat(run, tmp_path / "pure.dat")
    (tmp_path / "t.yaml").write_text("kx: 1.0e5\nky: 1.0e5\nmu_x: 1.0\nmu_y: 1.0\nfz_nominal: 5000\n")
    result = run_cli(
        "validate", "--data", tmp_path / "pure.dat", "--tire", tmp_path / "t.yaml", "--report", tmp_path / "r"
    )
    assert result.returncode == 2 and "no combined-slip points" in result.stderr


def scaled(source: Path, path: Path, fx: float, fy: float) -> Path:
    """A copy of a measurement CSV with its forces scaled."""
    with source.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    for row in rows:
        row["fx"], row["fy"] = repr(float(row["fx"]) * fx), repr(float(row["fy"]) * fy)
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def test_fit_to_impossible_forces_fails_naming_bounds_and_deviation(tmp_path: Path, data: dict[str, Path]) -> None:
    huge = scaled(data["csv"], tmp_path / "huge.csv", 1e6, 1e6)
    out, report = tmp_path / "tire.yaml", tmp_path / "report"
    result = run_cli("fit", "--model", "eucb", "--data", huge, "--output", out, "--report", report)
    assert result.returncode == 1, result.stderr
    assert "warning: fx: failed: mu_x = 5 at its upper bound 5" in result.stdout
    assert "warning: fy: failed: ky = 1e+08 at its upper bound 1e+08; mu_y = 5 at its upper bound 5" in result.stdout
    assert "warning: fx: eps of eq (44) 100.0 % over all loads, above 50 %" in result.stdout
    assert "fit failed: fx: eps" in (report / "fit_report.txt").read_text()
    assert out.exists()  # as the README has it: a failed fit still writes tyre and report


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["fit", "--model", "eucb", "--output", "no_such/t.yaml"], "no_such/t.yaml: cannot write"),
        (["fit", "--model", "eucb", "--output", "t.yaml", "--report", "a_file"], "a_file: cannot make the folder"),
        (["validate", "--tire", "t0.yaml", "--report", "a_file"], "a_file: cannot make the folder"),
    ],
)
def test_bad_output_paths_one_line_exit_2_no_tyre_left(
    tmp_path: Path, data: dict[str, Path], args: list[str], message: str
) -> None:
    (tmp_path / "a_file").write_text("not a folder\n")
    (tmp_path / "t0.yaml").write_text("kx: 1.0e5\nky: 1.0e5\nmu_x: 1.0\nmu_y: 1.0\nfz_nominal: 5000\n")
    result = subprocess.run(
        [sys.executable, "-m", "tire_eucb", args[0], "--data", str(data["csv"]), *args[1:]],
        capture_output=True, text=True, timeout=300, check=False, cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 2
    assert message in result.stderr and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "t0.yaml"]


def test_validate_on_forces_measured_zero_is_one_clear_error(tmp_path: Path, data: dict[str, Path]) -> None:
    zero = scaled(data["csv"], tmp_path / "zero.csv", 0.0, 1.0)
    (tmp_path / "t.yaml").write_text("kx: 1.0e5\nky: 1.0e5\nmu_x: 1.0\nmu_y: 1.0\nfz_nominal: 5000\n")
    result = run_cli("validate", "--data", zero, "--tire", tmp_path / "t.yaml", "--report", tmp_path / "r")
    assert result.returncode == 2
    assert f"{zero}: the measured fx of the combined-slip points are all zero: eq (44)'s deviation" in result.stderr
    assert not (tmp_path / "r").exists()
