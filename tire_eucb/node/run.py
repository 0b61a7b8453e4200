"""Running ``tire_eucb_node``: check the parameter files, init rclpy, spin, shut down.

:mod:`.main` is the entry point and imports this module only once it runs.

Signals: rclpy's handlers turn SIGINT and SIGTERM into a shutdown of the context,
which ends the spin (``ExternalShutdownException``), and then call the handler they
found at init. That one is :class:`_StopRequest`, installed first: before rclpy's
handlers are in it exits 0 at once (a stop during start-up, with nothing to clean
up; as :mod:`.main` does during the imports), and after that it only notes the
request. Python's own SIGINT handler would raise ``KeyboardInterrupt`` wherever the
main thread is, inside rclpy's C++ calls too, which turns it into a ``RuntimeError``
there. A signal that lands while a callback publishes
makes that publish, or the executor's next wait, fail on the shut-down context with
rclpy's ``RCLError`` (a ``RuntimeError``). That is the shutdown too, not a failure. Once
the spin has ended, further signals are ignored while the node is destroyed, so a second
Ctrl-C cannot interrupt the clean-up. A parameter file that cannot be used (bad YAML, a
value of the wrong type or out of range, a missing tyre file) is one line on standard
error and exit code 2.
"""

from __future__ import annotations

import os
import signal
import sys
from pathlib import Path

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from tire_eucb.errors import ParameterError, TireEucbError
from tire_eucb.input_file import PARAMETER_YAML, shorten
from tire_eucb.node.node import TireEucbNode
from tire_eucb.node.parameters import node_name, params_file_folder, params_files
from tire_eucb.pipeline.parameters import NODE_NAME, read_params_file
from tire_eucb.yaml_file import read_yaml

EXIT_USAGE = 2
"""Exit code of an unusable parameter file or argument."""


def run(argv: list[str]) -> int:
    """Run the node on the command line ``argv`` (program name first) and return the exit code.

    Returns
    -------
    int
        0 after a clean shutdown, 2 on an unusable parameter file or argument.
    """
    stop = _StopRequest()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, stop)
    try:
        for path in params_files(argv):
            _check_params_file(path, node_name(argv))
    except ParameterError as err:
        print(f"{NODE_NAME}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    try:
        rclpy.init(args=argv)
    except Exception as err:  # rcl raises a bare RCLError (no public class) on bad arguments
        print(f"{NODE_NAME}: error: {str(err).splitlines()[0]}", file=sys.stderr)
        return EXIT_USAGE
    stop.rclpy_handles_it = True
    node: Node | None = None
    clean = False  # the spin ended by a stop (signal, shutdown), not by an error
    try:
        # the executor first, at once: a signal while rclpy builds one leaves it half-built (its
        # finaliser raises), and the node takes long enough to build for a signal to land in it
        executor = SingleThreadedExecutor()
        node = TireEucbNode(params_file_folder(argv))
        executor.add_node(node)
        executor.spin()
        clean = True
    except (KeyboardInterrupt, ExternalShutdownException):
        clean = True
    except (TireEucbError, ParameterException) as err:
        print(f"{NODE_NAME}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError:
        if not stop.requested and rclpy.ok():  # no signal and the context alive: a real failure
            raise
        clean = True
    finally:
        _ignore_signals()
        if node is not None:
            if clean and isinstance(node, TireEucbNode):
                node.save_calibration()
            node.destroy_node()
        rclpy.try_shutdown()
        _ignore_signals()  # rclpy put back the handlers it found at init
    return 0


class _StopRequest:
    """The Python-level handler of SIGINT and SIGTERM (module docstring)."""

    def __init__(self) -> None:
        self.requested = False
        self.rclpy_handles_it = False

    def __call__(self, signum: int, frame: object) -> None:
        self.requested = True
        if not self.rclpy_handles_it:  # before rclpy.init: no node, nothing to clean up
            os._exit(0)


def _ignore_signals() -> None:
    """SIGINT and SIGTERM ignored from now on: the node is shutting down already."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)


def _check_params_file(path: Path, name: str) -> None:
    """Raise a one-line :class:`ParameterError` for a parameter file rcl or rclpy would take badly.

    rcl reports unreadable YAML as a multi-line log, rclpy ignores a parameter
    the node does not declare (a misspelt name), and a file that is empty or has
    no section for the node starts it on its defaults: so the file is parsed here
    first, refused without a section that can apply to the node (its name, its
    namespaced name, or a wildcard such as ``/**``), and a section of this node
    alone (no ``/**`` section shared with other nodes) is checked name by name,
    as the replay reads it.
    """
    data = read_yaml(path, PARAMETER_YAML, ParameterError)
    if data is None:
        raise ParameterError(f"{path}: the parameter file is empty; the node would run on its defaults")
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: expected a mapping of node names to ros__parameters")
    if not any("*" in str(key) or str(key).rstrip("/").rsplit("/", 1)[-1] == name for key in data):
        raise ParameterError(
            f"{path}: no section {name!r} or '/**' (it has {shorten(', '.join(map(repr, data))) or 'none'}); "
            "the node would run on its defaults"
        )
    if name in data and "/**" not in data:
        read_params_file(path, name)
