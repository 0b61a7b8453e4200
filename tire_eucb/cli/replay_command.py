"""``tire-eucb replay``: bags through the node's pipeline offline, in bag time (:mod:`tire_eucb.replay`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tire_eucb.bag.reader import DEFAULT_TOPICS, parse_topic_remaps
from tire_eucb.errors import UsageError
from tire_eucb.replay.several import SUMMARY_CSV, replay_bags, table_text

EXIT_INTERRUPTED = 130
"""Exit code after Ctrl-C or SIGTERM (128 + SIGINT); the outputs hold what was processed."""

EXIT_SOME_FAILED = 1
"""Exit code when some of several bags failed and the others were replayed (the table says which)."""

EXIT_NOTHING = 2
"""Exit code when no bag could be processed."""


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``replay`` and its options."""
    parser = subparsers.add_parser(
        "replay",
        description="Read rosbag2 bags (sqlite3 or MCAP), run the node's pipeline in bag time and write "
        "results.mcap (the node's output topics), forces.csv, friction.csv, report.png and summary.txt.",
    )
    parser.add_argument("bags", nargs="+", type=Path, metavar="BAG", help="bag folders, .mcap or .db3 files")
    parser.add_argument("--out", required=True, type=Path, help="output folder (with several bags, one per bag)")
    parser.add_argument(
        "--params", type=Path, help="node parameter file (default: the bag's params.yaml, else the shipped defaults)"
    )
    add_topic_option(parser)
    parser.add_argument("--jobs", type=int, default=1, help="bags replayed in parallel (processes); default 1")
    parser.set_defaults(run=run)


def add_topic_option(parser: argparse.ArgumentParser) -> None:
    """The ``--topic ROLE=NAME`` option of the commands that read bags (``replay``, ``calibrate``)."""
    parser.add_argument(
        "--topic",
        action="append",
        default=[],
        metavar="ROLE=NAME",
        help=f"bag topic of a role, repeatable; roles and defaults: "
        f"{', '.join(f'{k}={v}' for k, v in DEFAULT_TOPICS.items())}",
    )


def run(args: argparse.Namespace) -> int:
    """Replay, print the summary (or the table across bags).

    Exit 0, 130 after Ctrl-C or SIGTERM, 1 if some of several bags failed, 2 if nothing was processed.
    """
    if args.jobs < 1:
        raise UsageError(f"--jobs must be >= 1, got {args.jobs}")
    topics = parse_topic_remaps(args.topic)
    try:
        outcomes = replay_bags(args.bags, args.out, args.params, topics, jobs=args.jobs, progress=True)
    except KeyboardInterrupt:
        print("tire-eucb replay: interrupted before the replay started; nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
    if len(outcomes) == 1 and outcomes[0].result is not None:
        print(outcomes[0].result.summary, end="")
    else:
        for outcome in outcomes:
            if outcome.error is not None:
                print(f"tire-eucb replay: error: {outcome.error}", file=sys.stderr)
        print(table_text(outcomes), end="")
        print(f"table: {args.out / SUMMARY_CSV}")
    results = [o.result for o in outcomes if o.result is not None]
    if not results:
        return EXIT_INTERRUPTED if any(o.error is None for o in outcomes) else EXIT_NOTHING
    if any(r.interrupted for r in results):
        return EXIT_INTERRUPTED
    return EXIT_SOME_FAILED if any(o.error is not None for o in outcomes) else 0
