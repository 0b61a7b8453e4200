"""Error classes of tire_eucb.

One base class, a few subclasses. Messages say what was expected, what was got,
and name the file, key, line or field. Only the command line turns them into a
one-line message and exit code 2 (:mod:`tire_eucb.cli`).
"""

from __future__ import annotations


class TireEucbError(Exception):
    """Base class of every error this package raises on bad input."""


class TireFileError(TireEucbError):
    """A tyre parameter file (YAML or ``.tir``) is missing, unreadable or invalid."""


class TireFileWarning(UserWarning):
    """A tyre file that is usable but says less than it should (no default pressure, say)."""


class InputDataError(TireEucbError):
    """An input table (CSV, measurement file) is missing a column or holds a bad cell."""


class UsageError(TireEucbError):
    """A command-line request that cannot be carried out (unknown model, bad option)."""


class VehicleFileError(TireEucbError):
    """A vehicle parameter file or value is missing, unreadable or invalid."""


class EstimatorSettingsError(TireEucbError):
    """An estimator setting is out of its range."""


class ParameterError(TireEucbError):
    """A node parameter (or a parameter file) holds a value of the wrong type or out of range."""


class BagError(TireEucbError):
    """A rosbag2 bag is missing, unreadable, corrupt, or lacks the topics a command needs."""


class OutputError(TireEucbError):
    """An output file or folder cannot be written (a missing folder, a folder or file in the way, no permission)."""


class CalibrationFileError(TireEucbError):
    """A calibration file is unreadable, malformed, or belongs to another vehicle or tyre."""
