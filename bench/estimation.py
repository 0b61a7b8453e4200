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

Alone (without the other sections of ``bench/run.py``):
``.venv/bin/python bench/estimation.py [--quick] [--seed 0 1]``; a seed other than 0
adds ``_seed<N>`` to the names.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import fields

from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.simulation.estimator_files import estimator_vehicle
from tire_eucb.simulation.evaluation import TRUTH_TYRE, EstimateSeries, Score, run_pipeline, score
from tire_eucb.simulation.friction_floor import FloorSummary, floor_summary, friction_floor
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


def step_cost_us(result: SimulationResult, repeats: int) -> float:
    """Median wall time of one filter step on the truth motion of ``result`` [us]."""
    truth = result.truth
    estimator = FrictionEstimator(estimator_vehicle(result.vehicle, result.tire), result.reference)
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


def main() -> None:
    """Run the estimation section alone and print ``name value unit`` lines."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short runs, EUCB only")
    parser.add_argument("--seed", type=int, nargs="+", default=[0], help="sensor-noise seeds")
    args = parser.parse_args()
    for seed in args.seed:
        estimation(args.quick, lambda name, value, unit: print(f"{name} {value} {unit}", flush=True), seed)


if __name__ == "__main__":
    main()
