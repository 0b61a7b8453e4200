"""ROS 2 Jazzy messages from plain values, as ``rosbags`` message objects.

The types come from rosbags' Jazzy typestore (:data:`TYPESTORE`), so no ROS install
is needed. Stamps are float seconds here and split into ``sec``/``nanosec`` by
:func:`header` (rounded to the nanosecond); :func:`stamp_ns` gives the same instant as
the int nanoseconds a bag's timestamps are (:func:`header_at_ns` and :func:`diagnostic_array`
take those, for outputs stamped exactly as their inputs). Covariances the simulator does not
know are zero-filled, with ``orientation_covariance[0] = -1`` on the IMU (REP-145:
no orientation estimate).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from rosbags.typesys import Stores, get_typestore

if TYPE_CHECKING:
    from rosbags.typesys.store import Msg

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
"""The ROS 2 Jazzy message types."""

JOINT_STATE = "sensor_msgs/msg/JointState"
ODOMETRY = "nav_msgs/msg/Odometry"
IMU = "sensor_msgs/msg/Imu"
VECTOR3_STAMPED = "geometry_msgs/msg/Vector3Stamped"
WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"

_T = TYPESTORE.types
_Time = _T["builtin_interfaces/msg/Time"]
_Header = _T["std_msgs/msg/Header"]
_Vector3 = _T["geometry_msgs/msg/Vector3"]
_Point = _T["geometry_msgs/msg/Point"]
_Quaternion = _T["geometry_msgs/msg/Quaternion"]
_Pose = _T["geometry_msgs/msg/Pose"]
_Twist = _T["geometry_msgs/msg/Twist"]
_Wrench = _T["geometry_msgs/msg/Wrench"]


def stamp_ns(stamp: float) -> int:
    """Float seconds to int nanoseconds, rounded."""
    return round(stamp * 1e9)


def header(stamp: float, frame_id: str = "") -> Msg:
    """``std_msgs/Header`` at ``stamp`` [s]."""
    return header_at_ns(stamp_ns(stamp), frame_id)


def header_at_ns(stamp_ns: int, frame_id: str = "") -> Msg:
    """``std_msgs/Header`` at ``stamp_ns`` [ns], exactly."""
    sec, nanosec = divmod(stamp_ns, 1_000_000_000)
    return _Header(stamp=_Time(sec=sec, nanosec=nanosec), frame_id=frame_id)


def header_seconds(msg_header: Any) -> float:
    """The stamp of a deserialised header (a message of any typestore) in float seconds."""
    stamp = msg_header.stamp
    sec: int = stamp.sec
    nanosec: int = stamp.nanosec
    return sec + 1e-9 * nanosec


def _vector(x: float, y: float, z: float) -> Msg:
    return _Vector3(x=float(x), y=float(y), z=float(z))


def joint_state(
    stamp: float, names: Sequence[str], positions: Sequence[float], velocities: Sequence[float], frame_id: str = ""
) -> Msg:
    """``sensor_msgs/JointState`` (no efforts)."""
    return _T[JOINT_STATE](
        header=header(stamp, frame_id),
        name=list(names),
        position=np.asarray(positions, dtype=np.float64),
        velocity=np.asarray(velocities, dtype=np.float64),
        effort=np.zeros(0, dtype=np.float64),
    )


def odometry(
    stamp: float,
    linear: tuple[float, float, float],
    angular: tuple[float, float, float],
    position: tuple[float, float, float] = (0.0, 0.0, 0.0),
    yaw: float = 0.0,
    frame_id: str = "odom",
    child_frame_id: str = "base_link",
) -> Msg:
    """``nav_msgs/Odometry``: pose in ``frame_id`` (planar, heading ``yaw`` [rad]), twist in ``child_frame_id``."""
    pose = _Pose(
        position=_Point(x=float(position[0]), y=float(position[1]), z=float(position[2])),
        orientation=_Quaternion(x=0.0, y=0.0, z=float(np.sin(0.5 * yaw)), w=float(np.cos(0.5 * yaw))),
    )
    twist = _Twist(linear=_vector(*linear), angular=_vector(*angular))
    return _T[ODOMETRY](
        header=header(stamp, frame_id),
        child_frame_id=child_frame_id,
        pose=_T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.zeros(36)),
        twist=_T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)),
    )


def imu(
    stamp: float,
    linear_acceleration: tuple[float, float, float],
    angular_velocity: tuple[float, float, float],
    frame_id: str = "base_link",
    orientation: tuple[float, float, float, float] | None = None,
) -> Msg:
    """``sensor_msgs/Imu``; without ``orientation`` (x, y, z, w) ``orientation_covariance[0] = -1`` (REP-145)."""
    covariance = np.zeros(9)
    if orientation is None:
        covariance[0] = -1.0
    x, y, z, w = (0.0, 0.0, 0.0, 1.0) if orientation is None else orientation
    return _T[IMU](
        header=header(stamp, frame_id),
        orientation=_Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)),
        orientation_covariance=covariance,
        angular_velocity=_vector(*angular_velocity),
        angular_velocity_covariance=np.zeros(9),
        linear_acceleration=_vector(*linear_acceleration),
        linear_acceleration_covariance=np.zeros(9),
    )


def tf_message(
    stamp: float,
    frame_id: str,
    child_frame_id: str,
    translation: tuple[float, float, float],
    rotation: tuple[float, float, float, float],
) -> Msg:
    """``tf2_msgs/TFMessage`` of one ``geometry_msgs/TransformStamped``.

    ``rotation`` (x, y, z, w) maps ``child_frame_id`` vectors into ``frame_id`` (tf2's convention).
    """
    x, y, z, w = rotation
    transform = _T["geometry_msgs/msg/Transform"](
        translation=_vector(*translation), rotation=_Quaternion(x=float(x), y=float(y), z=float(z), w=float(w))
    )
    stamped = _T["geometry_msgs/msg/TransformStamped"](
        header=header(stamp, frame_id), child_frame_id=child_frame_id, transform=transform
    )
    return _T[TF_MESSAGE](transforms=[stamped])


def vector3_stamped(stamp: float, x: float, y: float, z: float = 0.0, frame_id: str = "") -> Msg:
    """``geometry_msgs/Vector3Stamped``."""
    return _T[VECTOR3_STAMPED](header=header(stamp, frame_id), vector=_vector(x, y, z))


def wrench_stamped(
    stamp: float,
    force: tuple[float, float, float],
    torque: tuple[float, float, float] = (0.0, 0.0, 0.0),
    frame_id: str = "",
) -> Msg:
    """``geometry_msgs/WrenchStamped``."""
    return _T[WRENCH_STAMPED](
        header=header(stamp, frame_id), wrench=_Wrench(force=_vector(*force), torque=_vector(*torque))
    )


def diagnostic_status(
    level: int,
    name: str,
    message: str,
    values: Mapping[str, str] | Iterable[tuple[str, str]] = (),
    hardware_id: str = "",
) -> Msg:
    """``diagnostic_msgs/DiagnosticStatus``; ``level`` 0 OK, 1 WARN, 2 ERROR, 3 STALE (the ``byte`` field).

    ``values``: the key-value pairs, a mapping or pairs in order.
    """
    key_value = _T["diagnostic_msgs/msg/KeyValue"]
    pairs = values.items() if isinstance(values, Mapping) else values
    return _T["diagnostic_msgs/msg/DiagnosticStatus"](
        level=int(level),
        name=name,
        message=message,
        hardware_id=hardware_id,
        values=[key_value(key=str(k), value=str(v)) for k, v in pairs],
    )


def diagnostic_array(stamp_ns: int, statuses: Iterable[Msg]) -> Msg:
    """``diagnostic_msgs/DiagnosticArray`` at ``stamp_ns`` [ns] of :func:`diagnostic_status` entries."""
    return _T[DIAGNOSTIC_ARRAY](header=header_at_ns(stamp_ns), status=list(statuses))
