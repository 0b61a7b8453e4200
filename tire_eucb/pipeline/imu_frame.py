"""The IMU's samples in the vehicle's base frame: from ``header.frame_id`` by /tf_static or the mount rotation.

A ``sensor_msgs/Imu`` gives its specific force and angular velocity in its own
frame, ``header.frame_id`` (REP-145). The filter's measurement model wants them in
the vehicle's base frame (REP-103: x forward, y left, z up; ``frames.base``,
default ``base_link``). :class:`ImuFrames` finds the rotation ``R`` with
``v_base = R v_imu`` for each frame_id, in this order:

1. the base frame itself, or an empty frame_id (the base frame assumed; said once):
   no rotation;
2. a chain of /tf_static transforms from the base frame down to the frame_id
   (:meth:`ImuFrames.add_transform`; a ``geometry_msgs/TransformStamped`` of
   ``header.frame_id`` P and ``child_frame_id`` C has the rotation that maps
   C-frame vectors into P: ``v_P = R(q) v_C``);
3. the frame named by ``imu.frame`` (default ``imu_link``): the mount rotation
   ``imu.mount_roll``, ``imu.mount_pitch``, ``imu.mount_yaw``, the rotation of
   ``base_frame -> imu.frame`` as ``ros2 run tf2_ros static_transform_publisher``
   takes it (``R = R_z(yaw) R_y(pitch) R_x(roll)``, fixed axes, as tf2's
   ``Quaternion.setRPY``);
4. any other frame_id: not known. The sample is used unrotated, as if in the base
   frame (what the pipeline did before frames were read), counted and named in
   ``/diagnostics``, with a throttled warning: an IMU turned 90 degrees and read
   unrotated reads friction wrong by half its value.

A rotation that is the identity is not applied (the numbers stay bit for bit those
of an unrotated sample). A sample without a_z (NaN: an older record) is rotated with
a_z = 0, which is right only for a mount turned about z alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from tire_eucb.pipeline.inputs import ImuInput

FloatArray = NDArray[np.float64]

IDENTITY = np.eye(3)


@dataclass(frozen=True)
class ImuMount:
    """Where the IMU sits in the vehicle: the parameters ``frames.base`` and ``imu.*``."""

    base_frame: str
    """The vehicle's base frame (REP-103)."""
    imu_frame: str
    """The frame_id the mount rotation describes."""
    roll: float
    """Mount rotation about x [rad]."""
    pitch: float
    """Mount rotation about y [rad]."""
    yaw: float
    """Mount rotation about z [rad]."""

    def rotation(self) -> FloatArray:
        """``R`` with ``v_base = R v_imu`` (module docstring, 3)."""
        return rotation_rpy(self.roll, self.pitch, self.yaw)


@dataclass(frozen=True)
class StaticTransform:
    """The rotation of one /tf_static transform (``geometry_msgs/TransformStamped``)."""

    parent: str
    """``header.frame_id``."""
    child: str
    """``child_frame_id``."""
    rotation: tuple[float, float, float, float]
    """``transform.rotation`` (x, y, z, w): ``v_parent = R(q) v_child``."""


def rotation_rpy(roll: float, pitch: float, yaw: float) -> FloatArray:
    """``R_z(yaw) R_y(pitch) R_x(roll)``: roll, pitch, yaw about fixed x, y, z (REP-103)."""
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def rotation_quaternion(q: tuple[float, float, float, float]) -> FloatArray | None:
    """The rotation matrix of a quaternion (x, y, z, w), normalised; None if it is not finite or near zero."""
    x, y, z, w = q
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(norm) or norm < 1e-6:
        return None
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotate(sample: ImuInput, rotation: FloatArray, frame_id: str) -> ImuInput:
    """The sample's specific force and angular velocity rotated, ``v' = R v``, named ``frame_id``."""
    az = 0.0 if math.isnan(sample.az) else sample.az
    f = rotation @ np.array([sample.ax, sample.ay, az])
    w = rotation @ np.array([sample.roll_rate, sample.pitch_rate, sample.yaw_rate])
    return replace(
        sample,
        ax=float(f[0]),
        ay=float(f[1]),
        az=math.nan if math.isnan(sample.az) else float(f[2]),
        roll_rate=float(w[0]),
        pitch_rate=float(w[1]),
        yaw_rate=float(w[2]),
        frame_id=frame_id,
    )


class ImuFrames:
    """The rotation of each IMU frame_id into the base frame (module docstring).

    Parameters
    ----------
    mount : ImuMount
        The parameters.
    transforms : dict
        The /tf_static transforms known so far, by child frame; shared with the
        caller, who keeps them across reconfigurations (/tf_static is sent once).
    """

    def __init__(self, mount: ImuMount, transforms: dict[str, StaticTransform]) -> None:
        self.transforms = transforms
        self.configure(mount)
        self.rotation = IDENTITY
        """The rotation of the latest sample into the base frame."""
        self.unknown: dict[str, int] = {}
        """Samples per frame_id that no transform or parameter covers."""
        self.source = "no sample yet"
        """How the latest sample was rotated, for ``/diagnostics``."""
        self.frame_id: str | None = None
        """The latest sample's frame_id."""
        self._said: set[str] = set()

    def configure(self, mount: ImuMount) -> None:
        """Rotate by these parameters from now on (a parameter update)."""
        self.mount = mount
        self._mount_rotation = mount.rotation()

    def add_transform(self, transform: StaticTransform) -> None:
        """Take one /tf_static transform (a later one of the same child replaces it)."""
        self.transforms[transform.child] = transform

    def to_base(self, sample: ImuInput) -> tuple[ImuInput, str | None]:
        """The sample in the base frame, and a warning to log (throttled by the caller), or None."""
        frame = sample.frame_id
        self.frame_id = frame
        self.rotation = IDENTITY
        base = self.mount.base_frame
        if frame in ("", base):
            self.source = "base frame" if frame else "empty frame_id: base frame assumed"
            return sample, self._once(frame, f"imu: {self.source}") if not frame else None
        chain = self._chain(frame)
        if chain is not None:
            rotation, path = chain
            self.source = f"/tf_static {path}"
            return self._apply(sample, rotation), self._once(
                f"tf {frame}", f"imu: frame {frame!r} rotated by {self.source}"
            )
        if frame == self.mount.imu_frame:
            self.source = "mount parameters imu.mount_roll, imu.mount_pitch, imu.mount_yaw"
            return self._apply(sample, self._mount_rotation), None
        self.unknown[frame] = self.unknown.get(frame, 0) + 1
        self.source = f"unknown frame {frame!r}: used unrotated"
        return sample, (
            f"imu: frame_id {frame!r} is neither {base!r} nor covered by /tf_static or imu.frame "
            f"({self.mount.imu_frame!r}): used unrotated, as if in {base!r}"
        )

    def _apply(self, sample: ImuInput, rotation: FloatArray) -> ImuInput:
        self.rotation = rotation
        if np.array_equal(rotation, IDENTITY):
            return replace(sample, frame_id=self.mount.base_frame)
        return rotate(sample, rotation, self.mount.base_frame)

    def _once(self, key: str, text: str) -> str | None:
        if key in self._said:
            return None
        self._said.add(key)
        return text

    def _chain(self, frame: str) -> tuple[FloatArray, str] | None:
        """The rotation from ``frame`` up the /tf_static tree to the base frame, and the path; None if none."""
        rotation = IDENTITY
        names = [frame]
        while names[-1] != self.mount.base_frame:
            transform = self.transforms.get(names[-1])
            if transform is None or transform.parent in names:
                return None
            step = rotation_quaternion(transform.rotation)
            if step is None:
                return None
            rotation = step @ rotation
            names.append(transform.parent)
        return rotation, " -> ".join(reversed(names))
