"""``tire-eucb demo``: simulate, replay, score; again in the same folder."""

from __future__ import annotations

from pathlib import Path

from tire_eucb.cli import main
from tire_eucb.simulation.evaluation import run_pipeline, score
from tire_eucb.simulation.run import simulate
from tire_eucb.simulation.scenarios import SCENARIOS


def test_demo_twice_in_the_same_folder(tmp_path: Path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        assert main(["demo", "--duration", "3"]) == 0
        out = capsys.readouterr().out
        assert "truth score" in out and "RMSE mu_x" in out
        assert "report: tire_eucb_demo/replay/report.png" in out
    assert (tmp_path / "tire_eucb_demo" / "replay" / "results.mcap").is_file()
    assert (tmp_path / "tire_eucb_demo" / "bag" / "params.yaml").is_file()


def test_demo_benchmark_score_is_the_benchmarks(tmp_path: Path, capsys) -> None:
    """The demo's benchmark line scores the replayed estimates as bench/estimation.py scores the pipeline's."""
    assert main(["demo", "--duration", "4", "--out", str(tmp_path / "demo")]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("benchmark score"))
    result = simulate(SCENARIOS["mu_step"], seed=0, duration=4.0)
    expected = score(result, run_pipeline(result))
    assert f"RMSE {expected.rmse:.3f} (mu_x {expected.rmse_x:.3f}, mu_y {expected.rmse_y:.3f})" in line


def test_demo_too_short_to_excite_says_so(tmp_path: Path, capsys) -> None:
    assert main(["demo", "--duration", "0.3", "--out", str(tmp_path / "demo")]) == 0
    out = capsys.readouterr().out
    assert "benchmark score: no sample with true utilisation >= 0.3" in out and "nan" not in out
