"""``tire-eucb calibrate``: the calibration states learned from bags, as a file (:mod:`tire_eucb.replay.calibrate`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from tire_eucb.bag.reader import parse_topic_remaps
from tire_eucb.cli.replay_command import add_topic_option
from tire_eucb.replay.calibrate import calibrate_bags


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``calibrate`` and its options."""
    parser = subparsers.add_parser(
        "calibrate",
        description="Replay rosbag2 bags through the node's pipeline and write what its calibration states "
        "(estimator.calibrate_* of --params) learned as a calibration file: the node's calibration_file.",
    )
    parser.add_argument("bags", nargs="+", type=Path, metavar="BAG", help="bag folders, .mcap or .db3 files, in order")
    parser.add_argument("--params", type=Path, help="node parameter file (default: the bag's params.yaml, else "
                        "the shipped defaults); must switch a calibration state on")  # fmt: skip
    parser.add_argument("--out", required=True, type=Path, help="calibration file to write (YAML)")
    add_topic_option(parser)
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Calibrate, print one line per state; exit 0."""
    result = calibrate_bags(args.bags, args.out, args.params, parse_topic_remaps(args.topic))
    for name, (value, std) in result.calibration.states.items():
        print(f"{name:20s} {value: .5f} +- {std:.5f}")
    print(f"calibration of {result.filter_steps} filter steps written to {args.out}")
    return 0
