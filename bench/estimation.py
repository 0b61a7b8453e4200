"""Benchmark of the friction estimator on the simulator's scenarios (issue 4).

Per scenario (:data:`tire_eucb.simulation.scenarios.SCENARIOS`) and per measurement
model of the filter (eucb, daucb, dugoff): the run's sensor messages go through the
node's :class:`~tire_eucb.pipeline.pipeline.Pipeline` and the estimate is scored
against the truth (:mod:`tire_eucb.simulation.evaluation`: RMSE over the excited
samples, settling to +-0.05 after excitation begins and after the friction step, the
largest move of the estimate). Then the median cost of one
``FrictionEstimator.step`` (four wheels, predict and update, EUCB) on excited
measurements of the ``mu_step`` run.

Diagnostics, to split the error: EUCB's estimate scored from the higher utilisations
:data:`HIGHER_UTILISATIONS` instead of 0.3 (where friction is more readable: what a relaxed
scoring would give); each scenario again with ideal sensors (no noise, no
bias) and EUCB, the difference being what the sensors cost; the filter with the
simulator's own tyre as its force model (``truth_tyre``, :mod:`tire_eucb.simulation.truth_force_model`),
with the run's sensors and with ideal ones, which leaves out what EUCB's mismatch costs;
and the model's floor (:mod:`tire_eucb.simulation.friction_floor`) with EUCB and with the
true tyre: the RMS over the excited samples of the friction that explains each truth
sample, what a perfect filter on that model would score (the ideal-sensor runs and the
floors do not depend on the seed: it only draws the sensors' noise). ``--quick`` runs a 6 s
``mu_step`` and a 10 s ``cruise`` with EUCB only.

The goals of issue 18 (:mod:`tire_eucb.simulation.goals`: the lowest report on a dry road,
tracking after a change of friction, per-side friction, the truth within +-3 sigma,
calibration after 60 s) per scenario, sensor model and seed, with the step cost per state
layout (:data:`LAYOUTS`): :func:`goals`, one JSON line per figure and a markdown table.

Alone (without the other sections of ``bench/run.py``): ``.venv/bin/python bench/estimation.py
[--quick] [--scenarios mu_step cruise] [--seeds 0 1 2] [--sensors ideal]`` prints the goals'
JSON lines and their table; ``--figures`` the older figures above instead (a seed other than 0
adds ``_seed<N>`` to their names).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.simulation.estimator_files import estimator_vehicle
from tire_eucb.simulation.evaluation import TRUTH_TYRE, EstimateSeries, Score, run_pipeline, score
from tire_eucb.simulation.friction_floor import FloorSummary, floor_summary, friction_floor
from tire_eucb.simulation.goals import (
    COVERAGE,
    DRY_REPORT_MINIMUM,
    SIDE_RMSE,
    TRACK_RMSE,
    TRACK_TIME,
    GoalScore,
    SegmentScore,
    goal_score,
)
from tire_eucb.simulation.real_car_sensors import REALISTIC_SENSORS, RealCarSensors
from tire_eucb.simulation.run import SimulationResult, simulate
from tire_eucb.simulation.scenarios import SCENARIOS
from tire_eucb.simulation.sensors import SensorSettings
from tire_eucb.simulation.truth_force_model import truth_force_model
from tire_eucb.simulation.truth_tire import TruthTire

MODELS = ("eucb", "daucb", "dugoff")
"""Measurement models compared."""

HIGHER_UTILISATIONS = (0.4, 0.5)
"""Utilisations from which the diagnostics score EUCB's estimate again (the goals' is 0.3)."""

IDEAL_SENSORS = SensorSettings(**{f.name: 0.0 for f in fields(SensorSettings) if f.name.endswith("_std")})
"""Sensors without noise or bias, at the default rates."""


def _value(x: float) -> float | str:
    return round(x, 4) if math.isfinite(x) else str(x)


SENSOR_MODELS: dict[str, SensorSettings | RealCarSensors | None] = {"ideal": None, "realistic": REALISTIC_SENSORS}
"""The simulator's sensor models by name, passed to ``simulate(sensors=...)``; ``ideal``: its default."""

BEFORE_ISSUE_18: dict[str, Any] = {
    "demonstrated_friction_memory": 0.0,
    "excitation_at_prior": False,
    "model_error_correlation": 0.0,
    "innovation_window": 0.0,
    "calibrate_radius": False,
    "calibrate_steer_offset": False,
    "yaw_acceleration_channel": False,
}
"""The settings that turn off what issue 18 added and turned on: the filter it started from (step cost)."""

LAYOUTS: dict[str, dict[str, Any]] = {
    "before_issue_18": BEFORE_ISSUE_18,
    "defaults": {},
    "per_axle": {"per_axle": True},
    "per_side": {"per_side": True},
    "all_states": {"per_side": True, "calibrate_stiffness": True, "calibrate_accel_bias": True},
}
"""State layouts whose step cost the goals report: name -> the settings that make it."""

QUICK_DURATIONS = {"mu_step": 14.0, "cruise": 10.0}
"""``--quick``: the scenarios and their shortened durations [s] (mu_step's change at 10 s included)."""


def step_cost_us(result: SimulationResult, repeats: int, settings: EstimatorSettings | None = None) -> float:
    """Median wall time of one filter step on the truth motion of ``result`` [us]."""
    truth = result.truth
    estimator = FrictionEstimator(estimator_vehicle(result.vehicle, result.tire), result.reference, settings)
    times = []
    for k in range(min(repeats, truth.t.size)):
        m = truth.measurement(k)
        start = time.perf_counter()
        estimator.step(float(truth.t[k]), m)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


def _emit_score(emit: Callable[[str, float | str, str], None], prefix: str, s: Score) -> None:
    emit(f"{prefix}_rmse", _value(s.rmse), "-")
    emit(f"{prefix}_rmse_x", _value(s.rmse_x), "-")
    emit(f"{prefix}_rmse_y", _value(s.rmse_y), "-")
    emit(f"{prefix}_settle", _value(s.settle), "s")
    if not math.isnan(s.settle_after_step):
        emit(f"{prefix}_settle_after_step", _value(s.settle_after_step), "s")
    emit(f"{prefix}_max_move", _value(s.false_move), "-")
    emit(f"{prefix}_excited_fraction", _value(s.excited_fraction), "-")
    emit(f"{prefix}_rmse_published", _value(s.rmse_published), "-")


def _emit_floor(emit: Callable[[str, float | str, str], None], prefix: str, f: FloorSummary) -> None:
    for axis in ("x", "y"):
        emit(f"{prefix}_rms_{axis}", _value(getattr(f, f"rms_{axis}")), "-")
        emit(f"{prefix}_outside_band_{axis}", _value(getattr(f, f"outside_{axis}")), "-")
        emit(f"{prefix}_unexplained_{axis}", getattr(f, f"unexplained_{axis}"), "samples")


def diagnostics(
    emit: Callable[[str, float | str, str], None], name: str, result: SimulationResult, estimate: EstimateSeries
) -> None:
    """The error-splitting figures of one scenario (module docstring); ``estimate`` is EUCB's on ``result``."""
    for utilisation in HIGHER_UTILISATIONS:
        label = f"estimation_{name}_eucb_from_utilisation_{round(100 * utilisation)}"
        _emit_score(emit, label, score(result, estimate, utilisation))
    ideal = simulate(result.scenario, seed=result.seed, sensors=IDEAL_SENSORS)
    _emit_score(emit, f"estimation_{name}_eucb_ideal_sensors", score(ideal, run_pipeline(ideal)))
    _emit_score(emit, f"estimation_{name}_truth_tyre", score(result, run_pipeline(result, TRUTH_TYRE)))
    _emit_score(emit, f"estimation_{name}_truth_tyre_ideal_sensors", score(ideal, run_pipeline(ideal, TRUTH_TYRE)))
    _emit_floor(emit, f"estimation_{name}_eucb_floor", floor_summary(result, friction_floor(result)))
    exact = truth_force_model(TruthTire(result.tire), result.reference)
    _emit_floor(emit, f"estimation_{name}_truth_tyre_floor", floor_summary(result, friction_floor(result, exact)))


def estimation(quick: bool, emit: Callable[[str, float | str, str], None], seed: int = 0) -> None:
    """Emit the estimation figures (module docstring) through ``emit(name, value, unit)``."""
    if seed != 0:
        plain = emit

        def emit(name: str, value: float | str, unit: str) -> None:
            plain(f"{name}_seed{seed}", value, unit)

    runs = {"mu_step": 6.0, "cruise": 10.0} if quick else {name: None for name in SCENARIOS}
    models = ("eucb",) if quick else MODELS
    for name, duration in runs.items():
        start = time.perf_counter()
        result = simulate(SCENARIOS[name], seed=seed, duration=duration)
        emit(
            f"simulate_{name}_seconds_per_simulated_second",
            round((time.perf_counter() - start) / result.duration, 3),
            "s/s",
        )
        estimates = {model: run_pipeline(result, model) for model in models}
        for model, estimate in estimates.items():
            _emit_score(emit, f"estimation_{name}_{model}", score(result, estimate))
        if not quick:
            diagnostics(emit, name, result, estimates["eucb"])
        if name == "mu_step":
            emit("estimator_step_median", round(step_cost_us(result, 300 if quick else 2000), 1), "us")


@dataclass(frozen=True)
class GoalRow:
    """The goals of one run, for the table."""

    scenario: str
    sensors: str
    seed: int
    score: GoalScore


def goals(
    emit: Callable[[str, float | str, str], None],
    scenarios: list[str],
    seeds: list[int],
    sensors: list[str],
    quick: bool = False,
) -> tuple[list[GoalRow], dict[str, float]]:
    """Score the goals of each scenario, sensor model and seed, emitting every figure (module docstring).

    Returns the rows of the table and the step cost per layout [us].
    """
    rows = []
    for model in sensors:
        for name in scenarios:
            for seed in seeds:
                duration = QUICK_DURATIONS.get(name) if quick else None
                result = simulate(SCENARIOS[name], seed=seed, duration=duration, sensors=SENSOR_MODELS[model])
                row = GoalRow(name, model, seed, goal_score(result, run_pipeline(result)))
                _emit_goals(emit, f"goal_{name}_{model}_seed{seed}", row.score)
                rows.append(row)
    costs = {}
    timing = simulate(SCENARIOS["mu_step"], duration=6.0 if quick else None)
    for layout, overrides in LAYOUTS.items():
        costs[layout] = round(step_cost_us(timing, 300 if quick else 2000, EstimatorSettings(**overrides)), 1)
        emit(f"goal_step_cost_{layout}", costs[layout], "us")
    return rows, costs


def _emit_goals(emit: Callable[[str, float | str, str], None], prefix: str, g: GoalScore) -> None:
    for axis in ("x", "y"):
        emit(f"{prefix}_dry_min_{axis}", _value(getattr(g, f"dry_min_{axis}")), "-")
        emit(f"{prefix}_coverage_{axis}", _value(getattr(g, f"coverage_{axis}")), "-")
        _emit_segment(emit, f"{prefix}_start_{axis}", getattr(g, f"start_{axis}"))
        for i, segment in enumerate(getattr(g, f"changes_{axis}")):
            _emit_segment(emit, f"{prefix}_change{i}_{axis}", segment)
    for name, segment in g.sides.items():
        _emit_segment(emit, f"{prefix}_{name}", segment)
    for name, error in g.calibration.items():
        emit(f"{prefix}_calibration_{name}_error", "n/a" if error is None else _value(error), "-")


def _emit_segment(emit: Callable[[str, float | str, str], None], prefix: str, s: SegmentScore) -> None:
    emit(f"{prefix}_onset", _value(s.onset), "s")
    emit(f"{prefix}_track_time", _value(s.track_time), "s")
    emit(f"{prefix}_max_error", _value(s.max_error), "-")
    emit(f"{prefix}_rmse", _value(s.rmse), "-")


def _cell(x: float | None, goal: Callable[[float], bool] | None = None) -> str:
    """A table cell: the value, bold when it misses its goal; ``n/a`` for None or NaN."""
    if x is None or math.isnan(x):
        return "n/a"
    text = f"{x:.3f}" if math.isfinite(x) else "never"
    return text if goal is None or goal(x) else f"**{text}**"


def _worst(segments: list[SegmentScore], field_name: str) -> float:
    values = [getattr(s, field_name) for s in segments if not math.isnan(getattr(s, field_name))]
    return max(values, default=math.nan)


def _tracking_cells(x: list[SegmentScore], y: list[SegmentScore]) -> tuple[str, str]:
    """The worst tracking time and RMSE of each direction's segments, as two cells."""
    tracked = lambda v: v <= TRACK_TIME  # noqa: E731
    accurate = lambda v: v <= TRACK_RMSE  # noqa: E731
    time_cell = f"{_cell(_worst(x, 'track_time'), tracked)} / {_cell(_worst(y, 'track_time'), tracked)}"
    rmse_cell = f"{_cell(_worst(x, 'rmse'), accurate)} / {_cell(_worst(y, 'rmse'), accurate)}"
    return time_cell, rmse_cell


def goal_table(rows: list[GoalRow], costs: dict[str, float]) -> str:
    """The goals as a markdown table (bold: a goal missed), with the step costs under it."""
    head = (
        "| scenario | sensors | seed | dry min mu_x / mu_y | from the prior: tracked in x / y [s] | RMSE x / y "
        "| after a change: tracked in x / y [s] | RMSE x / y | per side RMSE (worst) | within 3 sigma x / y "
        "| calibration error (worst) |"
    )
    lines = [head, "|" + "---|" * 11]
    dry = lambda v: v >= DRY_REPORT_MINIMUM  # noqa: E731
    for row in rows:
        g = row.score
        sides = _worst(list(g.sides.values()), "rmse") if g.sides else None
        errors = [abs(e) for e in g.calibration.values() if e is not None]
        calibration = max(errors) if errors else None
        cells = [
            row.scenario, row.sensors, str(row.seed),
            f"{_cell(g.dry_min_x, dry)} / {_cell(g.dry_min_y, dry)}",
            *_tracking_cells([g.start_x], [g.start_y]),
            *_tracking_cells(list(g.changes_x), list(g.changes_y)),
            _cell(sides, lambda v: v <= SIDE_RMSE),
            f"{_cell(g.coverage_x, lambda v: v >= COVERAGE)} / {_cell(g.coverage_y, lambda v: v >= COVERAGE)}",
            _cell(calibration),
        ]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("step cost (median, four wheels, predict + update): " + ", ".join(
        f"{layout} {cost:g} us" for layout, cost in costs.items()
    ))  # fmt: skip
    return "\n".join(lines)


def main() -> None:
    """Run the goals alone (JSON lines, then their table), or with ``--figures`` the older figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="one seed, short scenarios (EUCB only for --figures)")
    parser.add_argument("--scenarios", nargs="+", choices=sorted(SCENARIOS), help="default: all (quick: a few)")
    parser.add_argument("--seeds", type=int, nargs="+", help="sensor-noise seeds; default 0 1 2 (quick: 0)")
    parser.add_argument("--sensors", nargs="+", choices=sorted(SENSOR_MODELS), default=["ideal"])
    parser.add_argument("--figures", action="store_true", help="the older per-model figures instead of the goals")
    args = parser.parse_args()
    seeds = args.seeds or ([0] if args.quick else [0, 1, 2])
    if args.figures:
        for seed in seeds:
            estimation(args.quick, lambda name, value, unit: print(f"{name} {value} {unit}", flush=True), seed)
        return
    scenarios = args.scenarios or (list(QUICK_DURATIONS) if args.quick else list(SCENARIOS))

    def emit(name: str, value: float | str, unit: str) -> None:
        print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)

    rows, costs = goals(emit, scenarios, seeds, args.sensors, args.quick)
    print()
    print(goal_table(rows, costs))


if __name__ == "__main__":
    main()
