"""Entry point of ``tire_eucb_node`` (``ros2 run tire_eucb tire_eucb_node``, or ``tire-eucb-node``).

Spins the node until SIGINT or SIGTERM, then exits 0 (:mod:`.run`). This module
imports nothing heavy: rclpy, numpy and scipy take about a second to import,
and a SIGINT or SIGTERM in that second is a request to stop like any other, not a
traceback or a kill.
"""

from __future__ import annotations

import signal
import sys
from collections.abc import Sequence
from typing import NoReturn


def main(args: Sequence[str] | None = None) -> int:
    """Run the node and return the exit code.

    Parameters
    ----------
    args : sequence of str, optional
        Command line, program name first; default ``sys.argv``.

    Returns
    -------
    int
        0 after a clean shutdown (a SIGINT during start-up included), 2 on an unusable
        parameter file or argument.
    """
    argv = list(sys.argv if args is None else args)
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # as SIGINT until run() installs its own
    try:
        from tire_eucb.node.run import run  # here, not above: a signal during the import is a clean stop

        return run(argv)
    except KeyboardInterrupt:  # before rclpy's signal handlers are in, or after they are gone
        return 0


def console_main() -> NoReturn:
    """Entry point of the console scripts."""
    sys.exit(main())


if __name__ == "__main__":
    console_main()
