"""The node's parameters: one declaration per parameter, shared by the node and the replay.

Each :class:`ParameterSpec` has a dotted ROS name, a default (whose Python type is
the ROS parameter type: float, int, bool, str or a tuple of str), a description
and, for numbers, a range. The node declares exactly these with descriptors
(:mod:`tire_eucb.node.parameters`); the replay reads the same YAML file with
:func:`read_params_file`, so live and replay are configured alike.
``config/params.yaml`` documents each line.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from tire_eucb.errors import ParameterError
from tire_eucb.estimation.settings import node_parameters
from tire_eucb.input_file import PARAMETER_YAML, excerpt
from tire_eucb.models.registry import estimator_model_names
from tire_eucb.pipeline.input_table import INPUTS
from tire_eucb.vehicle.wheels import WHEEL_NAMES
from tire_eucb.yaml_file import read_yaml

NODE_NAME = "tire_eucb_node"
"""Default name of the node, the key of its section in a parameter file."""

ParameterValue = float | int | bool | str | tuple[str, ...]
"""A parameter's value."""


def as_number(value: ParameterValue) -> float:
    """A numeric parameter's value as a float (a checked value of a numeric :class:`ParameterSpec`)."""
    if isinstance(value, (str, tuple)):
        raise TypeError(f"not a numeric parameter value: {value!r}")
    return float(value)


def as_names(value: ParameterValue) -> tuple[str, ...]:
    """A name-list parameter's value (a checked value of a string-array :class:`ParameterSpec`)."""
    if not isinstance(value, tuple):
        raise TypeError(f"not a list of names: {value!r}")
    return value


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter: name, default (and so type), description, range."""

    name: str
    """Dotted ROS name."""
    default: ParameterValue
    """Default value; its type is the parameter's type."""
    description: str
    """One line for the descriptor."""
    minimum: float | None = None
    """Smallest allowed value (numbers), inclusive."""
    maximum: float | None = None
    """Largest allowed value (numbers), inclusive."""
    choices: tuple[str, ...] = ()
    """Allowed values (text), empty for any."""
    length: int | None = None
    """Required number of entries (text arrays)."""

    def check(self, value: Any) -> ParameterValue:
        """The value, of this parameter's type, or a :class:`ParameterError` saying why not.

        An int is accepted for a float parameter and a list for a text array.
        """
        expected = type(self.default)
        if expected is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if expected is tuple and isinstance(value, list):
            value = tuple(value)
        if not isinstance(value, expected) or (expected is int and isinstance(value, bool)):
            raise ParameterError(f"parameter {self.name!r} must be {_TYPE_NAMES[expected]}, got {excerpt(value)}")
        if isinstance(value, tuple):
            if not all(isinstance(v, str) and v for v in value):
                raise ParameterError(f"parameter {self.name!r} must hold non-empty names, got {excerpt(list(value))}")
            if self.length is not None and len(value) != self.length:
                raise ParameterError(f"parameter {self.name!r} must hold {self.length} names, got {len(value)}")
            if len(set(value)) != len(value):
                raise ParameterError(f"parameter {self.name!r} must not repeat a name, got {excerpt(list(value))}")
        if isinstance(value, float) and not math.isfinite(value):
            raise ParameterError(f"parameter {self.name!r} must be finite, got {excerpt(value)}")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            low, high = self.minimum, self.maximum
            if (low is not None and value < low) or (high is not None and value > high):
                raise ParameterError(f"parameter {self.name!r} must be in [{low}, {high}], got {excerpt(value)}")
        if self.choices and value not in self.choices:
            raise ParameterError(
                f"parameter {self.name!r} must be one of {', '.join(self.choices)}, got {excerpt(value)}"
            )
        return value


_TYPE_NAMES = {float: "a number", int: "an integer", bool: "true or false", str: "text", tuple: "a list of names"}

PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("tire_file", "", "EUCB tyre YAML; relative paths from the parameter file; empty: the shipped "
                  "config/tires/mf61_eucb.yaml"),
    ParameterSpec("calibration_file", "", "calibration YAML the filter starts from and the node writes on a clean "
                  "stop (doc/calibration_states.md); relative paths from the parameter file; empty: none"),
    ParameterSpec("force_model", "eucb", "tyre model of the forces and of the filter's measurement",
                  choices=estimator_model_names()),
    ParameterSpec("joints.wheels", tuple(f"wheel_{w}_joint" for w in WHEEL_NAMES),
                  "spin joints FL, FR, RL, RR in joint_states (velocity, rad/s)", length=4),
    ParameterSpec("joints.steer", ("steer_fl_joint", "steer_fr_joint"),
                  "road-wheel steer joints FL, FR in joint_states (position, rad, left positive)", length=2),
    ParameterSpec("frames.wheels", tuple(f"wheel_{w}" for w in WHEEL_NAMES),
                  "header.frame_id of tire_forces/fl, fr, rl, rr", length=4),
    ParameterSpec("frames.base", "base_link", "the vehicle's base frame (REP-103: x forward, y left, z up), "
                  "into which the imu samples are rotated"),
    ParameterSpec("imu.frame", "imu_link", "the imu frame_id the mount rotation imu.mount_* describes"),
    ParameterSpec("imu.mount_roll", 0.0, "mount rotation frames.base -> imu.frame about x, as "
                  "static_transform_publisher's --roll; /tf_static takes precedence [rad]", -math.pi, math.pi),
    ParameterSpec("imu.mount_pitch", 0.0, "likewise about y (--pitch) [rad]", -math.pi, math.pi),
    ParameterSpec("imu.mount_yaw", 0.0, "likewise about z (--yaw); v_base = Rz(yaw) Ry(pitch) Rx(roll) v_imu "
                  "[rad]", -math.pi, math.pi),
    ParameterSpec("imu.grade_time", 2.0, "time constant of the grade estimate (odometry dv/dt against the "
                  "specific force) that takes gravity out of the velocity propagation; 0: none [s]", 0.0, 600.0),
    ParameterSpec("imu.level_time", 0.0, "straight steady driving averaged to estimate and remove the residual "
                  "mount roll and pitch from the mean specific force; 0: not estimated [s]", 0.0, 36000.0),
    ParameterSpec("vehicle.mass", 1500.0, "total mass [kg]", 50.0, 100000.0),
    ParameterSpec("vehicle.yaw_inertia", 2700.0, "yaw moment of inertia about the CG [kg m^2]", 1.0, 1.0e6),
    ParameterSpec("vehicle.l_f", 1.2, "CG to front axle [m]", 0.05, 20.0),
    ParameterSpec("vehicle.l_r", 1.5, "CG to rear axle [m]", 0.05, 20.0),
    ParameterSpec("vehicle.track_front", 1.55, "front track [m]", 0.1, 5.0),
    ParameterSpec("vehicle.track_rear", 1.55, "rear track [m]", 0.1, 5.0),
    ParameterSpec("vehicle.cg_height", 0.55, "CG height above the ground [m]", 0.01, 5.0),
    ParameterSpec("vehicle.wheel_radius_front", 0.31, "front effective rolling radius [m]", 0.05, 2.0),
    ParameterSpec("vehicle.wheel_radius_rear", 0.31, "rear effective rolling radius [m]", 0.05, 2.0),
    ParameterSpec("vehicle.roll_stiffness_front_share", 0.6, "front share of the roll stiffness [-]", 0.01, 0.99),
    ParameterSpec("vehicle.drag_area", 0.64, "aerodynamic drag area C_d A [m^2], 0 for none", 0.0, 20.0),
    ParameterSpec("estimator.rate", 100.0, "filter steps per second of input time [Hz]", 1.0, 1000.0),
    *(ParameterSpec(f"estimator.{p.name}", p.default, p.description, p.minimum, p.maximum)
      for p in node_parameters()),  # the estimator's settings (tire_eucb.estimation.settings)
    *(ParameterSpec(spec.timeout_parameter, spec.timeout_default, f"age after which {spec.role} is stale [s]",
                    1e-3, 60.0) for spec in INPUTS),
    ParameterSpec("limits.max_speed", 100.0, "largest plausible |v| from odom [m/s]", 1.0, 1000.0),
    ParameterSpec("limits.max_yaw_rate", 5.0, "largest plausible |yaw rate| [rad/s]", 0.1, 100.0),
    ParameterSpec("limits.max_acceleration", 50.0, "largest plausible |a_x|, |a_y| from imu [m/s^2]", 1.0, 1000.0),
    ParameterSpec("limits.max_wheel_speed", 500.0, "largest plausible |wheel spin speed| [rad/s]", 1.0, 10000.0),
    ParameterSpec("limits.max_steer", 1.0, "largest plausible |road-wheel steer angle| [rad]", 0.01, 1.6),
    ParameterSpec("time_jump", 1.0, "a stamp this far from the inputs' time is a jump, taken if another "
                  "input follows it (back: a bag loop, reset), else dropped; above the timeouts [s]", 1e-3, 1e6),
    ParameterSpec("qos.reliable", False, "subscribe reliable instead of best effort (sensor-data QoS)"),
    ParameterSpec("qos.depth", 10, "subscription queue depth", 1, 10000),
    ParameterSpec("diagnostics.period", 1.0, "period of /diagnostics [s]", 0.01, 60.0),
    ParameterSpec("diagnostics.warn_throttle", 5.0, "least time between two warnings of one kind [s]", 0.0, 3600.0),
    ParameterSpec("diagnostics.late_after", 0.05, "wait between a message's reception and its callback after "
                  "which it is late [s]", 1e-4, 60.0),
    ParameterSpec("diagnostics.lost_share", 0.01, "share of an input's messages lost or late in a diagnostics "
                  "period above which the node's intake is WARN [-]", 0.0, 1.0),
)  # fmt: skip
"""Every parameter of the node, in the order of ``config/params.yaml``."""

SPECS: dict[str, ParameterSpec] = {spec.name: spec for spec in PARAMETERS}
"""The parameters by name."""


def defaults() -> dict[str, ParameterValue]:
    """Every parameter at its default value."""
    return {spec.name: spec.default for spec in PARAMETERS}


def check_values(values: Mapping[str, Any], source: str = "parameters") -> dict[str, ParameterValue]:
    """All parameters: the defaults updated by ``values``, each checked.

    Raises
    ------
    ParameterError
        On an unknown name or a bad value; the message names the parameter and source.
    """
    out = defaults()
    for name, value in values.items():
        spec = SPECS.get(name)
        if spec is None:
            raise ParameterError(f"{source}: unknown parameter {excerpt(name)}")
        try:
            out[name] = spec.check(value)
        except ParameterError as err:
            raise ParameterError(f"{source}: {err}") from None
    return out


def read_params_file(path: str | Path, node_name: str = NODE_NAME) -> dict[str, ParameterValue]:
    """The parameters of a ROS 2 parameter file, checked, defaults for the rest.

    The file's section ``node_name`` (or ``/**``, the wildcard, whose values the
    node's own section overrides) holds ``ros__parameters``, nested or dotted.
    ``use_sim_time`` is ROS's own and ignored here. A relative ``tire_file`` is
    made absolute from the file's folder.

    Raises
    ------
    ParameterError
        If the file cannot be read, has no section for the node, or holds an
        unknown or invalid parameter, or an integer where the node declares a
        double (rclpy would refuse the file; :meth:`ParameterSpec.check` alone
        takes it, for values set from Python).
    """
    path = Path(path)
    data = read_yaml(path, PARAMETER_YAML, ParameterError)
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: expected a mapping of node names to ros__parameters")
    sections = [key for key in ("/**", node_name, f"/{node_name}") if key in data]
    if not sections:
        raise ParameterError(f"{path}: no section {node_name!r} or '/**'")
    flat: dict[str, Any] = {}
    for key in sections:
        section = data[key]
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"), dict):
            raise ParameterError(f"{path}: section {key!r} has no ros__parameters mapping")
        flat.update(_flatten(section["ros__parameters"]))
    flat.pop("use_sim_time", None)
    for name, value in flat.items():
        spec = SPECS.get(name)
        if spec is not None and type(spec.default) is float and type(value) is int:
            # rclpy declares the parameter a double and refuses the file: the replay must too
            raise ParameterError(
                f"{path}: parameter {name!r} is the integer {value}, and ROS parameters are typed: "
                f"write {value}.0 (the node refuses an integer for a double)"
            )
    return resolve_tire_file(check_values(flat, str(path)), path.parent)


def resolve_tire_file(values: dict[str, ParameterValue], base: Path) -> dict[str, ParameterValue]:
    """The values with a relative ``tire_file`` and ``calibration_file`` made absolute from ``base``.

    ``base``: the parameter file's folder.
    """
    out = dict(values)
    for name in ("tire_file", "calibration_file"):
        given = str(values[name])
        if given and not Path(given).is_absolute():
            out[name] = str((base / given).resolve())
    return out


def write_params_file(path: str | Path, overrides: Mapping[str, Any], node_name: str = NODE_NAME) -> None:
    """Write a parameter file of the defaults updated by ``overrides`` (checked), nested by the dots.

    Raises
    ------
    ParameterError
        On an unknown name or a bad value.
    """
    values = check_values(overrides, "overrides")
    nested: dict[str, Any] = {}
    for name, value in values.items():
        *groups, leaf = name.split(".")
        level = nested
        for group in groups:
            level = level.setdefault(group, {})
        level[leaf] = list(value) if isinstance(value, tuple) else value
    text = yaml.safe_dump({node_name: {"ros__parameters": nested}}, sort_keys=False)
    Path(path).write_text(text, encoding="utf-8")


def _flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat
