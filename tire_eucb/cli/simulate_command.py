"""``tire-eucb simulate``: a scenario driven in the simulator, written as a rosbag2 with its estimator files.

The bag folder gets, besides the MCAP file and ``metadata.yaml``
(:mod:`tire_eucb.bag.simulation_bag`): ``vehicle.yaml`` and ``tire.yaml`` (the
matching vehicle and the EUCB tyre identified from the true tyre,
:mod:`tire_eucb.simulation.estimator_files`), ``params.yaml`` (node parameters using
them), ``truth.csv`` (the truth series, :mod:`tire_eucb.simulation.truth_file`) and
``simulation.yaml`` (scenario, seed, tyre, duration, epoch, sensor model and, with
``--sensors realistic``, the real car's constants under ``calibration_truth``). The folder is
built in a hidden staging folder of this run's own next to ``--out``
(``.<name>.<pid>.<random>``) and moved there when complete. An existing ``--out`` is
replaced only if it is empty or holds nothing but the files its ``.tire-eucb-files``
lists as this command's (:mod:`tire_eucb.output_rule`); anything else is refused, so no
other data is ever deleted. One run at a time writes an ``--out``: the run holds
the lock ``.<name>.lock`` beside it, and a second run is refused at once
(:class:`~tire_eucb.output_rule.FolderLock`).
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
from pathlib import Path

import yaml

from tire_eucb.bag.simulation_bag import write_simulation_bag
from tire_eucb.cli.arguments import require_duration, require_non_negative
from tire_eucb.errors import UsageError
from tire_eucb.output_rule import FolderLock, check_replaceable, make_missing, mark_own, remove_if_empty
from tire_eucb.simulation.estimator_files import write_estimator_files
from tire_eucb.simulation.real_car_sensors import REALISTIC_SENSORS, RealCarSensors
from tire_eucb.simulation.run import DEFAULT_TIRE, simulate
from tire_eucb.simulation.scenarios import SCENARIOS
from tire_eucb.simulation.sensors import SensorSettings
from tire_eucb.simulation.truth_file import TRUTH_CSV, calibration_truth, write_truth_csv

MARKER = "simulation.yaml"
"""The file that describes the run (the folder's own manifest marks it as this command's)."""

WRITTEN_BY = "tire-eucb simulate"
"""Its ``written_by`` value."""

SENSOR_MODELS: dict[str, SensorSettings | RealCarSensors] = {"ideal": SensorSettings(), "realistic": REALISTIC_SENSORS}
"""The sensor models of ``--sensors``: a test vehicle's (:mod:`tire_eucb.simulation.sensors`) or a
production car's (:mod:`tire_eucb.simulation.real_car_sensors`)."""


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``simulate`` and its options."""
    parser = subparsers.add_parser(
        "simulate",
        description="Simulate a car on Magic Formula tyres through a named scenario; write an MCAP bag.",
    )
    parser.add_argument("--scenario", required=True, choices=sorted(SCENARIOS), help="the scenario")
    parser.add_argument("--out", required=True, help="bag folder to write (replaced if written by this command)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sensor noise, >= 0 (default 0)")
    parser.add_argument("--tire", default=None, help=f"true tyre, a .tir file (default {DEFAULT_TIRE})")
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s] (default the scenario's)")
    parser.add_argument(
        "--sensors",
        choices=sorted(SENSOR_MODELS),
        default="ideal",
        help="sensor model: ideal (default) or realistic (a production car's: CAN wheel speeds, "
        "IMU with gravity in a rotated imu_link, 20 Hz INS, radius and stiffness errors)",
    )
    parser.add_argument(
        "--no-tf-static",
        action="store_true",
        help="with --sensors realistic: leave /tf_static (the IMU's mount) out of the bag",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Simulate and write the bag folder; raises TireEucbError on bad input."""
    out = Path(args.out)
    _check_out(out)
    require_duration("--duration", args.duration)
    require_non_negative("--seed", args.seed)
    if args.no_tf_static and not isinstance(SENSOR_MODELS[args.sensors], RealCarSensors):
        raise UsageError(f"--no-tf-static needs --sensors realistic (the {args.sensors} IMU has no mount to leave out)")
    if args.tire is not None and Path(args.tire).suffix.lower() != ".tir":
        raise UsageError(f"--tire {args.tire}: the simulated tyre is a Magic Formula .tir file")
    made = make_missing(out.parent)
    try:
        with FolderLock(out.parent, f".{out.name}.lock", guards=out):
            _write(args, out)
    except BaseException:
        remove_if_empty(made)
        raise
    return 0


def _write(args: argparse.Namespace, out: Path) -> None:
    """Simulate and write ``out``, its lock held."""
    scenario = SCENARIOS[args.scenario]
    _check_out(out)  # again, under the lock
    result = simulate(scenario, args.seed, args.tire, duration=args.duration, sensors=SENSOR_MODELS[args.sensors])
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.{os.getpid()}.", dir=out.parent))
    partial = staging / out.name
    try:
        write_simulation_bag(result, partial, tf_static=not args.no_tf_static)
        write_estimator_files(partial, result.vehicle, result.tire)
        write_truth_csv(result, partial / TRUTH_CSV)
        info = {
            "written_by": WRITTEN_BY,
            "scenario": scenario.name,
            "description": scenario.description,
            "seed": args.seed,
            "tire": str(result.tire.source),
            "duration": result.duration,
            "epoch": result.epoch,
            "truth_mu_ref": {"mu_x": result.reference.mu_x, "mu_y": result.reference.mu_y},
            "sensors": args.sensors,
            "tf_static": result.errors is not None and not args.no_tf_static,
            "calibration_truth": calibration_truth(result),
        }
        (partial / MARKER).write_text(yaml.safe_dump(info, sort_keys=False), encoding="utf-8")
        mark_own(partial, WRITTEN_BY)
        _check_out(out)
        if out.exists():
            out.rename(staging / ".old")  # its files are all this command's (checked): removed with the staging
        partial.rename(out)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    print(f"wrote {out} ({scenario.name}, {result.duration:g} s, {len(result.samples)} sensor messages)")


def _check_out(out: Path) -> None:
    """Refuse an ``--out`` that is a file or a folder holding anything this command did not write."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a folder")
    check_replaceable(out, WRITTEN_BY)
