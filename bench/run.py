"""Benchmark of the tyre models: one JSON object per line, ``{"name", "value", "unit"}``.

Run with ``.venv/bin/python bench/run.py`` (add ``--quick`` for a smoke run). The
process pins itself to one core, so the figures are single-core figures.
Timings are the median of repeated runs; the machine is described in the first
line.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from estimation import QUICK_DURATIONS, SENSOR_MODELS, estimation, goals
from node import node_bench
from replay import replay

from tire_eucb.models.eucb import eucb, eucb_dynamic, eucb_forces
from tire_eucb.models.magic_formula import mf_forces, read_tir
from tire_eucb.models.paper_tire import PAPER_SIM_TIRE
from tire_eucb.simulation.scenarios import SCENARIOS

ROOT = Path(__file__).resolve().parents[1]


def emit(name: str, value: float | str, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def median_seconds(call: Callable[[], object], repeats: int) -> float:
    call()  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def small_call_medians(call: Callable[[], object], batches: int, per_batch: int) -> tuple[float, float]:
    """Median over all calls, and the median of the quietest batch (a shared VM has noisy spells)."""
    call()
    medians, every = [], []
    for _ in range(batches):
        times = []
        for _ in range(per_batch):
            start = time.perf_counter()
            call()
            times.append(time.perf_counter() - start)
        medians.append(statistics.median(times))
        every += times
    return statistics.median(every), min(medians)


def machine() -> str:
    cpu = "unknown cpu"
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def identification(quick: bool) -> None:
    """Fit times and deviations (eq 44) of the identification workflow on synthetic MF data."""
    from tire_eucb.identification.deviation import deviation_percent
    from tire_eucb.identification.eucb_fit import fit_eucb
    from tire_eucb.identification.magic_formula_fit import fit_magic_formula
    from tire_eucb.identification.measurements import Measurements
    from tire_eucb.identification.selection import combined, pure_lateral, pure_longitudinal, select_steady
    from tire_eucb.identification.synthetic import SweepPlan, synthetic_run
    from tire_eucb.identification.validation import validate
    from tire_eucb.models.magic_formula import mf_pure_fx, mf_pure_fy

    mf = read_tir(ROOT / "config" / "tires" / "MagicFormula61_Parameters.tir")
    # a TTC-like run: five loads, pure sweeps and combined sweeps at 2 and 5 deg, noise and hysteresis
    plan = SweepPlan(sweep_duration=3.0 if quick else 6.0)
    steady, _ = select_steady(synthetic_run(mf, plan, seed=7).measurements)
    lon, lat = pure_longitudinal(steady), pure_lateral(steady)
    emit("fit_points_five_loads", len(lon) + len(lat), "pure-slip points (F_x and F_y)")
    for name, call in (
        ("fit_eucb_seconds", lambda: fit_eucb(lon, lat, offsets=True)),
        ("fit_eucb_dynamic_seconds", lambda: fit_eucb(lon, lat, dynamic=True, offsets=True)),
        ("fit_mf_pure_and_combined_seconds", lambda: fit_magic_formula(lon, lat, combined(steady))),
    ):
        start = time.perf_counter()
        call()
        emit(name, round(time.perf_counter() - start, 2), "s")
    static = fit_eucb(lon, lat, offsets=True).tire
    dynamic = fit_eucb(lon, lat, dynamic=True, offsets=True).tire
    mf_fit = fit_magic_formula(lon, lat, combined(steady)).tire
    for label, tire, model in (("eucb", static, eucb), ("eucb_dynamic", dynamic, eucb_dynamic)):
        emit(
            f"pure_fit_eps_fx_{label}_ttc_like",
            round(deviation_percent(model(tire, lon.kappa, 0.0, lon.fz, lon.vx)[0], lon.fx), 2),
            "%",
        )
        emit(
            f"pure_fit_eps_fy_{label}_ttc_like",
            round(deviation_percent(model(tire, 0.0, lat.alpha, lat.fz, lat.vx)[1], lat.fy), 2),
            "%",
        )
    emit(
        "pure_fit_eps_fx_mf_ttc_like",
        round(deviation_percent(mf_pure_fx(mf_fit, lon.kappa, lon.fz, 0.0, lon.vx), lon.fx), 2),
        "%",
    )
    emit(
        "pure_fit_eps_fy_mf_ttc_like",
        round(deviation_percent(mf_pure_fy(mf_fit, lat.alpha, lat.fz, 0.0, lat.vx), lat.fy), 2),
        "%",
    )
    # pure sweeps with 1 % noise and no hysteresis, on both MF versions
    for version in ("61", "52"):
        truth = read_tir(ROOT / "config" / "tires" / f"MagicFormula{version}_Parameters.tir")
        rng = np.random.default_rng(5)
        n = 121
        fz = np.repeat(np.array([0.45, 0.7, 1.0, 1.3, 1.6]) * truth.fnomin, n)
        kappa = np.tile(np.linspace(-0.3, 0.3, n), 5)
        alpha = np.tile(np.deg2rad(np.linspace(-12.0, 12.0, n)), 5)
        zero, vx, nan = np.zeros_like(fz), np.full_like(fz, truth.longvl), np.full_like(fz, np.nan)
        fx = mf_pure_fx(truth, kappa, fz)
        fy = mf_pure_fy(truth, alpha, fz)
        fx = fx + 0.01 * np.abs(fx).max() * rng.standard_normal(fx.size)
        fy = fy + 0.01 * np.abs(fy).max() * rng.standard_normal(fy.size)
        lon_n = Measurements(fz, kappa, zero, zero, vx, nan, fx, zero)
        lat_n = Measurements(fz, zero, alpha, zero, vx, nan, zero, fy)
        for label, dyn, model in (("eucb", False, eucb), ("eucb_dynamic", True, eucb_dynamic)):
            tire = fit_eucb(lon_n, lat_n, dynamic=dyn, offsets=True).tire
            emit(
                f"pure_fit_eps_fx_{label}_mf{version}_1pct_noise",
                round(deviation_percent(model(tire, kappa, 0.0, fz, vx)[0], fx), 2),
                "%",
            )
            emit(
                f"pure_fit_eps_fy_{label}_mf{version}_1pct_noise",
                round(deviation_percent(model(tire, 0.0, alpha, fz, vx)[1], fy), 2),
                "%",
            )
    # combined slip: every model, pure-slip parameters only (MF also with its fitted combined coefficients)
    result = validate(combined(steady), dynamic, [("mf", mf_fit)])
    for row in result.rows:
        if row.fz is None:
            emit(f"combined_eps_{row.channel}_{row.model}", round(row.epsilon_percent, 2), "%")
    static_row = validate(combined(steady), static).rows
    for row in static_row:
        if row.fz is None and row.model in ("eucb", "daucb", "dugoff"):
            emit(f"combined_eps_{row.channel}_{row.model}_from_static_fit", round(row.epsilon_percent, 2), "%")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, for a smoke run")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    big, batches = (3, 2) if args.quick else (15, 20)
    emit("machine", machine(), "")

    rng = np.random.default_rng(1)
    n = 1_000_000
    kappa = rng.uniform(-0.6, 0.6, n)
    alpha = rng.uniform(-0.25, 0.25, n)
    fz = rng.uniform(1000.0, 9000.0, n)
    sx = kappa / (1 + kappa)
    sy = -np.tan(alpha) / (1 + kappa)
    tire = PAPER_SIM_TIRE

    t = median_seconds(lambda: eucb_forces(sx, sy, fz, tire.kx, tire.ky, tire.mu_x, tire.mu_y), big)
    emit("eucb_combined_1e6_rate", round(n / t / 1e6, 2), "M evaluations/s")
    t_dyn = median_seconds(lambda: eucb_forces(sx, sy, fz, tire.kx, tire.ky, 0.9, 0.65, 1.1, 0.8), big)
    emit("eucb_dynamic_1e6_rate", round(n / t_dyn / 1e6, 2), "M evaluations/s")
    t_full = median_seconds(lambda: eucb(tire, kappa, alpha, fz), big)
    emit("eucb_from_practical_slips_1e6_rate", round(n / t_full / 1e6, 2), "M evaluations/s")

    # the node's per-message call: four wheels, theoretical slips and per-wheel loads in, forces out
    sx4, sy4, fz4 = sx[:4].copy(), sy[:4].copy(), fz[:4].copy()
    t4, t4_quiet = small_call_medians(
        lambda: eucb_forces(sx4, sy4, fz4, tire.kx, tire.ky, tire.mu_x, tire.mu_y), batches, 1000
    )
    emit("eucb_four_wheel_call_median", round(t4 * 1e6, 2), "us")
    emit("eucb_four_wheel_call_median_quietest_batch", round(t4_quiet * 1e6, 2), "us")
    k4, a4 = kappa[:4].copy(), alpha[:4].copy()
    t4_full, t4_full_quiet = small_call_medians(lambda: eucb(tire, k4, a4, fz4), batches, 1000)
    emit("eucb_four_wheel_from_practical_slips_median", round(t4_full * 1e6, 2), "us")
    emit("eucb_four_wheel_from_practical_slips_median_quietest_batch", round(t4_full_quiet * 1e6, 2), "us")

    mf = read_tir(ROOT / "config" / "tires" / "MagicFormula61_Parameters.tir")
    t_mf = median_seconds(lambda: mf_forces(mf, kappa, alpha, fz), max(3, big // 3))
    emit("mf61_combined_1e6_rate", round(n / t_mf / 1e6, 2), "M evaluations/s")
    emit("mf61_over_eucb_cost_ratio", round(t_mf / t_full, 2), "x (both from practical slips)")
    identification(args.quick)
    estimation(args.quick, emit)
    goal_scenarios = list(QUICK_DURATIONS) if args.quick else list(SCENARIOS)
    goals(emit, goal_scenarios, [0] if args.quick else [0, 1, 2], list(SENSOR_MODELS), args.quick)
    replay(args.quick, emit)
    node_bench(args.quick, emit)


if __name__ == "__main__":
    main()
