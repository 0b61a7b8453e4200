"""Reading the package's YAML files (tyres, vehicles, node parameters) with one-line errors.

:func:`read_yaml` parses a file; :func:`check_keys` and :func:`description_and_numbers` are the
checks a tyre file and a vehicle file share (known and required keys, a text description,
finite numbers), before each checks its own ranges.
"""

from __future__ import annotations

import re
from collections.abc import Hashable, Iterable
from pathlib import Path
from typing import Any

import yaml

from tire_eucb.errors import TireEucbError
from tire_eucb.number_check import require_number


class NumberFriendlyLoader(yaml.SafeLoader):
    """YAML's safe loader that also reads ``1.0e5`` as a number, and refuses a key given twice.

    YAML 1.1 (PyYAML) wants a sign in the exponent (``1.0e+5``) and would read the
    common ``1.0e5`` or ``9e4`` as text; YAML 1.2 and every other reader take it as a
    number, as an engineer writing the file means it.

    A mapping key given twice is an error in YAML 1.2 (keys are unique), but PyYAML keeps
    the last value silently: of a ``kx`` given twice in a tyre file, one is a mistake, and
    which one the file meant cannot be known.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        """The mapping of ``node``; a :class:`yaml.constructor.ConstructorError` on a repeated key."""
        first_line: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # ``<<: *base``: the keys it brings may be overridden, that is its purpose
            key = self.construct_object(key_node, deep=deep)
            line = key_node.start_mark.line + 1
            if not isinstance(key, Hashable):
                continue  # the base class refuses it, with its own message
            if key in first_line:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} given twice (lines {first_line[key]} and {line})", key_node.start_mark
                )
            first_line[key] = line
        return super().construct_mapping(node, deep=deep)


NumberFriendlyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def read_yaml(path: str | Path, what: str, error: type[TireEucbError]) -> Any:
    """Parse a YAML file.

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is, for messages ("tyre file", "vehicle file").
    error : type
        The error class to raise.

    Returns
    -------
    Any
        The parsed document.

    Raises
    ------
    TireEucbError
        Of class ``error``, naming the file (and line) when it cannot be read or parsed.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as err:
        raise error(f"{path}: cannot read {what} ({err.strerror})") from err
    except UnicodeDecodeError as err:
        raise error(f"{path}: cannot read {what}: not UTF-8 text (byte {err.start})") from err
    try:
        return yaml.load(text, Loader=NumberFriendlyLoader)  # a SafeLoader subclass: no arbitrary objects
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" line {mark.line + 1}:" if mark is not None else ""
        raise error(f"{path}:{where} not valid YAML ({getattr(err, 'problem', 'syntax error')})") from err


def check_keys(
    data: Any, source: str, kind: str, required: Iterable[str], known: Iterable[str], error: type[TireEucbError]
) -> None:
    """Raise ``error`` unless ``data`` is a mapping of ``known`` keys with all the ``required`` ones.

    Parameters
    ----------
    data : Any
        The parsed document.
    source : str
        Its name in messages (the file path).
    kind : str
        What the keys are, e.g. ``"tyre"``: "expected a mapping of tyre keys".
    required, known : iterable of str
        Keys that must be there; all keys allowed (the required ones included).
    error : type
        The error class.
    """
    if not isinstance(data, dict):
        raise error(f"{source}: expected a mapping of {kind} keys, got {type(data).__name__}")
    allowed = set(known)
    for key in data:
        if key not in allowed:
            raise error(f"{source}: unknown key {key!r} (known: {', '.join(sorted(allowed))})")
    for key in required:
        if key not in data:
            raise error(f"{source}: missing required key {key!r}")


def description_and_numbers(
    data: dict[str, Any], source: str, error: type[TireEucbError]
) -> tuple[str, dict[str, float]]:
    """The text ``description`` (default empty) and every other key as a finite number, else ``error``."""
    description = data.get("description", "")
    if not isinstance(description, str):
        raise error(f"{source}: key 'description' must be text, got {description!r}")
    numbers = {k: v for k, v in data.items() if k != "description"}
    for key, value in numbers.items():
        require_number(f"{source}: key {key!r}", value, lambda _v: True, "", error)
    return description, {k: float(v) for k, v in numbers.items()}
