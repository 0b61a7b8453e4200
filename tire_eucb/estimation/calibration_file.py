"""The calibration file: what the filter learned of the car, kept from one run to the next.

A small YAML file (doc/calibration_states.md)::

    format: tire_eucb calibration 1
    vehicle: 3f2a9c01b7d4          # digest of the vehicle's parameters it was learned on
    tire: 9be01d5c44aa             # digest of the tyre's parameters
    learned: 2026-12-18T16:30:00Z  # UTC, when it was written
    states:
      radius_scale_front: {value: 0.9902, std: 0.0004}
      ...

Its states are the calibration states of :mod:`.state` (:data:`.state.CALIBRATION_STATES`),
each with the estimate's value and standard deviation. Read at start
(:func:`read_calibration`), its values are the calibration states' prior
(:func:`.state.calibration_states`), each standard deviation grown by the state's random
walk over the file's age (``sqrt(std^2 + q^2 age)``: what a random walk of density q
spreads in that time; at most the settings' prior std), so an old file counts for less.
A file for another vehicle or tyre (their digests differ) is refused: its radius and
stiffness scales are relative to the parameters it was learned with. Written atomically
(:func:`write_calibration`, :func:`tire_eucb.output_file.write_atomically`): a
reader finds the old file or the new one, never half of one.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import yaml

from tire_eucb.errors import CalibrationFileError
from tire_eucb.estimation.settings import CALIBRATION_FLAGS, EstimatorSettings
from tire_eucb.estimation.state import CALIBRATION_STATES, calibration_states
from tire_eucb.input_file import excerpt
from tire_eucb.models.brush_tire import BrushTire
from tire_eucb.output_file import write_atomically
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.yaml_file import read_yaml

FORMAT = "tire_eucb calibration 1"
"""The ``format`` key's value of this version."""

_KEYS = ("format", "vehicle", "tire", "learned", "states")


@dataclass(frozen=True)
class Calibration:
    """A calibration file's content (module docstring)."""

    vehicle: str
    """Digest of the vehicle's parameters (:func:`digest`)."""
    tire: str
    """Digest of the tyre's parameters."""
    learned: dt.datetime
    """When it was written (UTC)."""
    states: dict[str, tuple[float, float]]
    """Value and standard deviation per calibration state."""

    def prior(self, settings: EstimatorSettings, now: dt.datetime | None = None) -> dict[str, tuple[float, float]]:
        """The states' prior (value, std) at ``now`` (default: the present), the std grown by its age."""
        now = now or dt.datetime.now(dt.UTC)
        age = max((now - self.learned).total_seconds(), 0.0)
        every = replace(settings, **dict.fromkeys(CALIBRATION_FLAGS, True))
        defaults = {s.name: s for s in calibration_states(every)}
        out = {}
        for name, (value, std) in self.states.items():
            default = defaults[name]
            out[name] = (value, min(math.sqrt(std**2 + default.random_walk**2 * age), default.std))
        return out


def digest(item: VehicleParameters | BrushTire) -> str:
    """A short digest of the numbers of a vehicle or tyre (what a calibration belongs to)."""
    values = {f.name: getattr(item, f.name) for f in fields(item) if f.name not in ("description", "source", "name")}
    text = repr(sorted((k, v) for k, v in values.items() if isinstance(v, (int, float, bool))))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


_BOUNDS = {
    s.name: (s.lower, s.upper)
    for s in calibration_states(replace(EstimatorSettings(), **dict.fromkeys(CALIBRATION_FLAGS, True)))
}
"""Each calibration state's bounds (:mod:`.state`): a file's value outside them is refused."""


def read_calibration(path: str | Path, vehicle: VehicleParameters, tire: BrushTire) -> Calibration:
    """The calibration of ``path``, checked against the vehicle and tyre it is for.

    Raises
    ------
    CalibrationFileError
        One line naming the file: unreadable, not a calibration of this format, a bad value,
        or learned on another vehicle or tyre.
    """
    path = Path(path)
    data = read_yaml(path, "calibration file", CalibrationFileError)
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else data
        raise CalibrationFileError(f"{path}: not a calibration file (format must be {FORMAT!r}, got {excerpt(found)})")
    unknown = sorted(set(map(str, data)) - set(_KEYS))
    missing = [key for key in _KEYS if key not in data]
    if unknown or missing:
        raise CalibrationFileError(
            f"{path}: {'unknown key ' + repr(unknown[0]) if unknown else 'missing key ' + repr(missing[0])}"
        )
    for key, item in (("vehicle", vehicle), ("tire", tire)):
        if str(data[key]) != digest(item):
            raise CalibrationFileError(
                f"{path}: learned on another {'tyre' if key == 'tire' else key} ({key} {excerpt(data[key])}, "
                f"this one is {digest(item)}); remove it or name another calibration_file"
            )
    learned = data["learned"]
    if isinstance(learned, str):
        try:
            learned = dt.datetime.fromisoformat(learned)
        except ValueError:
            raise CalibrationFileError(f"{path}: 'learned' is not an ISO 8601 time: {excerpt(learned)}") from None
    if not isinstance(learned, dt.datetime):
        raise CalibrationFileError(f"{path}: 'learned' is not an ISO 8601 time: {excerpt(learned)}")
    if learned.tzinfo is None:
        learned = learned.replace(tzinfo=dt.UTC)
    states = data["states"]
    if not isinstance(states, dict):
        raise CalibrationFileError(f"{path}: 'states' must be a mapping of state names to value and std")
    out: dict[str, tuple[float, float]] = {}
    for name, entry in states.items():
        if name not in CALIBRATION_STATES:
            raise CalibrationFileError(
                f"{path}: unknown state {excerpt(name)} (known: {', '.join(CALIBRATION_STATES)})"
            )
        value, std = _value_and_std(path, name, entry)
        lower, upper = _BOUNDS[str(name)]
        if not lower <= value <= upper:
            raise CalibrationFileError(
                f"{path}: state {name!r}: value {excerpt(value)} is outside the state's bounds [{lower:g}, {upper:g}]"
            )
        out[str(name)] = (value, std)
    return Calibration(str(data["vehicle"]), str(data["tire"]), learned, out)


def _value_and_std(path: Path, name: str, entry: Any) -> tuple[float, float]:
    if not isinstance(entry, dict) or set(entry) != {"value", "std"}:
        raise CalibrationFileError(f"{path}: state {name!r} must be {{value: ..., std: ...}}, got {excerpt(entry)}")
    value, std = entry["value"], entry["std"]
    for label, number in (("value", value), ("std", std)):
        if isinstance(number, bool) or not isinstance(number, (int, float)) or not math.isfinite(number):
            raise CalibrationFileError(
                f"{path}: state {name!r}: {label} must be a finite number, got {excerpt(number)}"
            )
    if not std > 0:
        raise CalibrationFileError(f"{path}: state {name!r}: std must be > 0, got {excerpt(std)}")
    return float(value), float(std)


def write_calibration(
    path: str | Path,
    states: Mapping[str, tuple[float, float]],
    vehicle: VehicleParameters,
    tire: BrushTire,
    now: dt.datetime | None = None,
) -> Calibration:
    """Write the calibration file ``path`` atomically (module docstring) and return what it holds.

    Raises
    ------
    OutputError
        If it cannot be written.
    """
    calibration = Calibration(digest(vehicle), digest(tire), (now or dt.datetime.now(dt.UTC)).replace(microsecond=0),
                              {k: (float(v), float(s)) for k, (v, s) in states.items()})  # fmt: skip
    document = asdict(calibration)
    document["learned"] = calibration.learned.isoformat().replace("+00:00", "Z")
    document["states"] = {k: {"value": v, "std": s} for k, (v, s) in calibration.states.items()}
    text = yaml.safe_dump({"format": FORMAT, **document}, sort_keys=False)
    write_atomically(path, lambda handle: handle.write(text))
    return calibration
