"""``tire-eucb simulate`` and ``demo``: arguments refused before anything is simulated."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "--scenario", "cruise", "--out", "bag", "--seed", "-1"], "--seed must be >= 0, got -1"),
        (
            ["simulate", "--scenario", "cruise", "--out", "bag", "--tire", str(ROOT / "config/tires/paper_sim.yaml")],
            "the simulated tyre is a Magic Formula .tir file",
        ),
        (
            ["simulate", "--scenario", "cruise", "--out", "bag", "--no-tf-static"],
            "--no-tf-static needs --sensors realistic",
        ),
        (["demo", "--out", "demo", "--seed", "-3"], "--seed must be >= 0, got -3"),
        (["demo", "--out", "demo", "--duration", "inf"], "--duration must be in (0, 3600] s, got inf"),
    ],
)
def test_bad_arguments_one_line_exit_2_nothing_written(tmp_path: Path, args: list[str], message: str) -> None:
    command = [sys.executable, "-m", "tire_eucb", *args]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, check=False, cwd=tmp_path)
    assert result.returncode == 2
    assert message in result.stderr and result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    assert list(tmp_path.iterdir()) == []
