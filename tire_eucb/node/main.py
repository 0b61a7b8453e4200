"""Entry point of ``tire_eucb_node`` (``ros2 run tire_eucb tire_eucb_node``, or ``tire-eucb-node``).

Spins the node until SIGINT or SIGTERM, then exits 0 (:mod:`.run`). This module
imports nothing heavy: rclpy, numpy and scipy take about a second to import,
and a SIGINT or SIGTERM in that second is a request to stop like any other, not a
traceback or a kill.
"""

from __future__ import annotations

import os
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
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _stop_at_once)  # until run() installs its own
    try:
        from tire_eucb.node.run import run  # here, not above: a signal during the import is a clean stop

        return run(argv)
    except KeyboardInterrupt:  # after rclpy's signal handlers are gone
        return 0


def _stop_at_once(signum: int, frame: object) -> None:
    """A stop requested before the node exists: nothing to clean up, so exit 0 at once.

    Raising ``KeyboardInterrupt`` instead would land wherever the import is, inside a C
    extension's initialisation too, where it is not always caught.
    """
    os._exit(0)


def console_main() -> NoReturn:
    """Entry point of the console scripts."""
    sys.exit(main())


if __name__ == "__main__":
    console_main()
