"""The ``tire-eucb`` command line: argument parsing and exit codes only.

Every subcommand module offers ``add_parser(subparsers)`` and ``run(args) -> int``.
Errors of this package (:class:`~tire_eucb.errors.TireEucbError`) and bad
arguments become one line on standard error and exit code 2, and so does an
operating-system error that no reader or writer turned into one (a figure that
cannot be saved into a folder without write permission, say).

Only the module of the subcommand given is imported (:data:`COMMANDS`): ``eval``
does not load the simulator, the replay or matplotlib, and ``tire-eucb --help``
loads none. Ctrl-C (SIGINT) at any moment is one line, ``interrupted``, and exit
130 (:func:`console_main`): a command that must finish its files catches it itself
(``replay``, ``play``).
"""

from __future__ import annotations

import os
import signal
import sys

EXIT_USAGE = 2
"""Exit code for bad input or arguments."""

EXIT_INTERRUPTED = 130
"""Exit code after Ctrl-C (128 + SIGINT)."""

COMMANDS: dict[str, tuple[str, str]] = {
    "eval": ("eval_command", "evaluate a tyre model at the points of a CSV file"),
    "curves": ("curves_command", "draw the paper's Figs. 5-12 (EUCB against AAUCB, SAUCB, DAUCB) to PNG"),
    "fit": ("fit_command", "identify tyre parameters from the pure-slip points of test data"),
    "validate": ("validate_command", "predict the combined-slip points of test data with every model (eq 44)"),
    "simulate": (
        "simulate_command",
        "drive a scenario in the simulator and write a rosbag2 with the truth and estimator files",
    ),
    "replay": ("replay_command", "run bags through the node's pipeline offline and write its outputs"),
    "calibrate": ("calibrate_command", "learn the calibration states from bags and write a calibration file"),
    "demo": ("demo_command", "simulate a friction step, replay it and print the score"),
    "play": ("play_command", "publish a bag's messages on DDS at the recorded rate, with /clock"),
}
"""Each subcommand's module in :mod:`tire_eucb.cli` and its line in ``tire-eucb --help``."""


def _interrupted(command: str | None) -> str:
    return f"tire-eucb {command}: interrupted" if command in COMMANDS else "tire-eucb: interrupted"


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    """Ctrl-C: ``KeyboardInterrupt``, or, inside an import, the line and exit 130 at once.

    An exception raised inside an import can land in a C extension's initialisation
    (numpy, rclpy), which does not always pass it on; an import writes no file, so
    there is nothing to finish, unless an output folder is being written
    (:func:`~tire_eucb.output_rule.locks_held`): then ``KeyboardInterrupt`` too, so
    that its staging folder and lock are removed. Defined and, for the console script,
    installed before this module's other imports, so that Ctrl-C during them is the
    same one line.
    """
    rule = sys.modules.get("tire_eucb.output_rule")
    writing = rule is not None and rule.locks_held() > 0
    while frame is not None and not writing:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            command = next((a for a in sys.argv[1:] if not a.startswith("-")), None)
            os.write(2, f"{_interrupted(command)}\n".encode())
            os._exit(EXIT_INTERRUPTED)
        frame = frame.f_back
    raise KeyboardInterrupt


def _started_as_console() -> bool:
    """Whether this process is ``tire-eucb`` (the console script or ``python -m tire_eucb``)."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    return os.path.basename(getattr(main, "__file__", "") or "") == "tire-eucb" or (
        spec is not None and spec.name == "tire_eucb.__main__"
    )


if _started_as_console():
    signal.signal(signal.SIGINT, _on_sigint)

import argparse  # noqa: E402 (after the Ctrl-C handler: _on_sigint)
import importlib  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from typing import TYPE_CHECKING, NoReturn  # noqa: E402

from tire_eucb.errors import TireEucbError  # noqa: E402

if TYPE_CHECKING:
    from types import FrameType


class _OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, not usage plus message."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of ``tire-eucb``: subcommand ``command`` with all its options, the others by name.

    Parameters
    ----------
    command : str, optional
        The subcommand to parse for; its module is imported. None or an unknown name:
        none is (enough for ``--help`` and for refusing the name).
    """
    parser = _OneLineParser(prog="tire-eucb", description="EUCB tyre forces and friction estimation.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_OneLineParser)
    for name, (module, summary) in COMMANDS.items():
        if name == command:
            importlib.import_module(f"{__name__}.{module}").add_parser(sub)
        else:
            sub.add_parser(name, help=summary)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``tire-eucb`` and return its exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success, 2 on bad input, 130 after Ctrl-C.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    command = next((a for a in argv if not a.startswith("-")), None)  # no top-level option takes a value
    warnings.formatwarning = lambda message, *_: f"tire-eucb {command}: warning: {message}\n"
    try:
        args = build_parser(command).parse_args(argv)
        return int(args.run(args))
    except TireEucbError as err:
        message = str(err)
    except OSError as err:
        message = f"{err.filename}: {err.strerror}" if err.filename is not None else str(err)
    except KeyboardInterrupt:
        print(_interrupted(command), file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"tire-eucb {command}: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def console_main() -> NoReturn:
    """Entry point of the ``tire-eucb`` console script (and of ``python -m tire_eucb``)."""
    signal.signal(signal.SIGINT, _on_sigint)
    code = main()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the work is done: a late Ctrl-C changes no exit code
    sys.exit(code)
