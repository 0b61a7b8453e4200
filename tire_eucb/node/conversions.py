"""Between rclpy messages and the pipeline's plain types.

Input stamps become seconds, ``sec + 1e-9 * nanosec``, as the pipeline wants.
Output stamps are never rebuilt from those seconds: the publishing code hands
the input message's own ``builtin_interfaces/Time`` through, so a published
force carries exactly (to the nanosecond) the stamp of the message it came from.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState

from tire_eucb.estimation.report import EstimateReport
from tire_eucb.pipeline.diagnostics import DiagnosticRecord
from tire_eucb.pipeline.imu_frame import StaticTransform
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput, PipelineInput
from tire_eucb.pipeline.pipeline import WheelForces


def stamp_seconds(stamp: Time) -> float:
    """A ``builtin_interfaces/Time`` in seconds."""
    seconds: float = stamp.sec + 1e-9 * stamp.nanosec
    return seconds


def seconds_stamp(seconds: float) -> Time:
    """Seconds as a ``builtin_interfaces/Time``, rounded to the nanosecond."""
    nanoseconds = round(seconds * 1e9)
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def joint_state_input(msg: JointState) -> JointStateInput:
    """The used fields of a ``sensor_msgs/JointState``."""
    return JointStateInput(
        stamp=stamp_seconds(msg.header.stamp), names=msg.name, positions=msg.position, velocities=msg.velocity
    )


def odometry_input(msg: Odometry) -> OdometryInput:
    """The used fields of a ``nav_msgs/Odometry`` (body-frame twist)."""
    twist = msg.twist.twist
    return OdometryInput(
        stamp=stamp_seconds(msg.header.stamp), vx=twist.linear.x, vy=twist.linear.y, yaw_rate=twist.angular.z
    )


NO_ORIENTATION = -1.0
"""``orientation_covariance[0]`` of an IMU that gives no orientation (REP-145, sensor_msgs/Imu)."""


def imu_input(msg: Imu) -> ImuInput:
    """The used fields of a ``sensor_msgs/Imu``, in the IMU's frame (``header.frame_id``)."""
    acc, gyro, q = msg.linear_acceleration, msg.angular_velocity, msg.orientation
    given = msg.orientation_covariance[0] != NO_ORIENTATION
    return ImuInput(
        stamp=stamp_seconds(msg.header.stamp),
        ax=acc.x,
        ay=acc.y,
        yaw_rate=gyro.z,
        az=acc.z,
        roll_rate=gyro.x,
        pitch_rate=gyro.y,
        frame_id=msg.header.frame_id,
        orientation=(q.x, q.y, q.z, q.w) if given else None,
    )


TF_MESSAGE = "tf2_msgs/msg/TFMessage"
"""The type of /tf_static."""


def static_transforms(msg: Any) -> list[StaticTransform]:
    """The rotations of a ``tf2_msgs/TFMessage`` (/tf_static), one per transform."""
    return [
        StaticTransform(
            parent=t.header.frame_id,
            child=t.child_frame_id,
            rotation=(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w),
        )
        for t in msg.transforms
    ]


CONVERTERS: dict[str, Callable[[Any], PipelineInput]] = {
    "joint_states": joint_state_input,
    "odom": odometry_input,
    "imu": imu_input,
}
"""The converter of each input role (:data:`tire_eucb.pipeline.input_table.INPUTS`)."""


def message_class(ros_type: str) -> type:
    """The rclpy message class of a type name ``package/msg/Name``."""
    package, _, name = ros_type.rpartition("/")
    return getattr(importlib.import_module(package.replace("/", ".")), name)  # type: ignore[no-any-return]


def fill_wrenches(messages: list[WrenchStamped], forces: WheelForces, stamp: Time, frames: tuple[str, ...]) -> None:
    """Write the forces into one ``WrenchStamped`` per wheel, FL, FR, RL, RR: (F_x, F_y, F_z) [N], M_z [N m].

    Wheel frame; ``torque.z`` is 0 when the force model gives no aligning moment.

    The messages are reused from one call to the next (``publish`` serialises at
    once): building four rclpy messages per wheel-speed message would cost more
    than the tyre model.

    Parameters
    ----------
    messages : list of WrenchStamped
        Four messages, overwritten.
    forces : WheelForces
        The pipeline's forces of one wheel-speed message.
    stamp : builtin_interfaces.msg.Time
        That message's stamp, copied unchanged.
    frames : tuple of str
        The wheels' frame names, FL, FR, RL, RR.
    """
    for i, (msg, frame) in enumerate(zip(messages, frames, strict=True)):
        msg.header.stamp = stamp
        msg.header.frame_id = frame
        force = msg.wrench.force
        force.x = float(forces.fx[i])
        force.y = float(forces.fy[i])
        force.z = float(forces.fz[i])
        msg.wrench.torque.z = float(forces.mz[i])


def friction_message(estimate: EstimateReport, stamp: Time, frame_id: str) -> Vector3Stamped:
    """The friction estimate: ``x`` = mu_x, ``y`` = mu_y, ``z`` = 0, stamped with the filter step's input."""
    msg = Vector3Stamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.vector.x = float(estimate.mu_x)
    msg.vector.y = float(estimate.mu_y)
    return msg


def diagnostic_array(records: list[DiagnosticRecord], stamp: Time) -> DiagnosticArray:
    """The records as one ``diagnostic_msgs/DiagnosticArray``."""
    msg = DiagnosticArray()
    msg.header.stamp = stamp
    msg.status = [
        DiagnosticStatus(
            level=bytes([int(record.level)]),
            name=record.name,
            message=record.message,
            hardware_id=record.hardware_id,
            values=[KeyValue(key=key, value=value) for key, value in record.values],
        )
        for record in records
    ]
    return msg
