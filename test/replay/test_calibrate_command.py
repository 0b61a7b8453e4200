"""``tire-eucb calibrate`` on real bags: the learned file, a replay that reads it, one-line errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from replay.bags import RADIUS, drive_bag
from tire_eucb.cli import main
from tire_eucb.estimation.calibration_file import read_calibration
from tire_eucb.estimation.settings import CALIBRATION_FLAGS
from tire_eucb.package_files import shipped_file
from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.parameters import read_params_file, write_params_file
from tire_eucb.pipeline.pipeline import Pipeline

WRONG_RADIUS = 1.05 * RADIUS
"""The parameters' rolling radius, 5 % above the one the bag's wheels roll at."""


def calibrating_params(path: Path, **overrides: object) -> Path:
    write_params_file(path, {
        "tire_file": str(shipped_file("config/tires/paper_sim.yaml")), "estimator.calibrate_radius": True,
        "vehicle.wheel_radius_front": WRONG_RADIUS, "vehicle.wheel_radius_rear": WRONG_RADIUS, **overrides,
    })  # fmt: skip
    return path


def test_calibrate_writes_the_learned_radius_and_a_replay_starts_from_it(tmp_path: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 3.0)
    params = calibrating_params(tmp_path / "params.yaml")
    out = tmp_path / "calibration.yaml"
    assert main(["calibrate", str(bag), "--params", str(params), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "radius_scale_front" in printed and f"written to {out}" in printed
    config = pipeline_config(read_params_file(params))
    calibration = read_calibration(out, config.vehicle, config.tire)
    for name in ("radius_scale_front", "radius_scale_rear"):
        value, std = calibration.states[name]
        assert value == pytest.approx(RADIUS / WRONG_RADIUS, rel=0.002) and 0 < std < 0.002
    # a second run reads it: its filter starts at the learned radius, and the replay takes it
    second = calibrating_params(tmp_path / "second.yaml", calibration_file=str(out))
    pipeline = Pipeline(pipeline_config(read_params_file(second)))
    layout = pipeline.estimator.layout
    assert pipeline.estimator.x[layout.radius_scales] == pytest.approx(RADIUS / WRONG_RADIUS, rel=0.002)
    assert main(["replay", str(bag), "--params", str(second), "--out", str(tmp_path / "replay")]) == 0
    summary = (tmp_path / "replay" / "summary.txt").read_text()
    assert f"calibration: {out}, learned " in summary and "radius_scale_front 0.95" in summary
    missing = calibrating_params(tmp_path / "missing.yaml", calibration_file=str(tmp_path / "not_yet.yaml"))
    assert main(["replay", str(bag), "--params", str(missing), "--out", str(tmp_path / "replay_missing")]) == 0
    summary = (tmp_path / "replay_missing" / "summary.txt").read_text()
    assert f"calibration: {tmp_path / 'not_yet.yaml'} is not there yet" in summary
    out.write_text("format: not a calibration\n")
    assert main(["replay", str(bag), "--params", str(second), "--out", str(tmp_path / "replay2")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "calibration_file" in err and "not a calibration file" in err


def test_calibrate_refuses_to_write_over_an_input(tmp_path: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0)
    params = calibrating_params(tmp_path / "params.yaml")
    before = params.read_text()
    assert main(["calibrate", str(bag), "--params", str(params), "--out", str(params)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not writing over an input" in err
    assert params.read_text() == before


def test_calibrate_without_a_calibration_state_is_one_line(tmp_path: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0)
    none_on = {f"estimator.{flag}": False for flag in CALIBRATION_FLAGS}  # the radius and steering offset default on
    params = calibrating_params(tmp_path / "params.yaml", **none_on)
    out = tmp_path / "calibration.yaml"
    assert main(["calibrate", str(bag), "--params", str(params), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no calibration state is on" in err and not out.exists()


def test_calibrate_a_missing_bag_is_one_line(tmp_path: Path, capsys) -> None:
    params = calibrating_params(tmp_path / "params.yaml")
    out = tmp_path / "calibration.yaml"
    assert main(["calibrate", str(tmp_path / "nothing"), "--params", str(params), "--out", str(out)]) == 2
    assert capsys.readouterr().err.count("\n") == 1 and not out.exists()


def test_calibrate_refuses_an_out_inside_a_bag_or_over_the_tyre_file(tmp_path: Path, capsys) -> None:
    """A bag's own files (its recording, its metadata, a file beside them, a link into it) and the
    tire_file the parameters name are never an output: one line, exit 2, every byte as it was."""
    bag = drive_bag(tmp_path / "bag", 1.0)
    tire = tmp_path / "tire.yaml"
    tire.write_bytes(shipped_file("config/tires/paper_sim.yaml").read_bytes())
    params = calibrating_params(tmp_path / "params.yaml", tire_file=str(tire))
    recording = {path: path.read_bytes() for path in bag.iterdir()}
    (tmp_path / "link").symlink_to(next(iter(recording)))
    outs = [*recording, bag / "new.yaml", tmp_path / "link", tire]
    for out in outs:
        assert main(["calibrate", str(bag), "--params", str(params), "--out", str(out)]) == 2, out
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("inside the bag" in err or "not writing over an input" in err), err
    assert {path: path.read_bytes() for path in bag.iterdir()} == recording
    assert tire.read_bytes() == shipped_file("config/tires/paper_sim.yaml").read_bytes()
