"""The pipeline's inputs: the used fields of the three subscribed messages, free of ROS.

The node (:mod:`tire_eucb.node`) and the bag replay (:mod:`tire_eucb.replay`) turn
``sensor_msgs/JointState``, ``nav_msgs/Odometry`` and ``sensor_msgs/Imu`` into
these and hand them to :class:`tire_eucb.pipeline.pipeline.Pipeline`. Stamps are
seconds (``header.stamp.sec + 1e-9 * nanosec``). Nothing is checked here: the
pipeline checks every message (:mod:`tire_eucb.pipeline.checks`) so that live and
replay reject the same ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class JointStateInput:
    """``sensor_msgs/JointState``: wheel spin speeds and/or road-wheel steer angles."""

    stamp: float
    """``header.stamp`` [s]."""
    names: Sequence[str]
    """``name``."""
    positions: Sequence[float]
    """``position`` [rad]; may be empty when no steer joint is in the message."""
    velocities: Sequence[float]
    """``velocity`` [rad/s]; may be empty when no wheel joint is in the message."""


@dataclass(frozen=True, slots=True)
class OdometryInput:
    """``nav_msgs/Odometry``: the body-frame twist (``child_frame_id``)."""

    stamp: float
    """``header.stamp`` [s]."""
    vx: float
    """``twist.twist.linear.x`` [m/s]."""
    vy: float
    """``twist.twist.linear.y`` [m/s]."""
    yaw_rate: float
    """``twist.twist.angular.z`` [rad/s]."""


@dataclass(frozen=True, slots=True)
class ImuInput:
    """``sensor_msgs/Imu``: specific force and angular velocity in the IMU's frame (REP-145)."""

    stamp: float
    """``header.stamp`` [s]."""
    ax: float
    """``linear_acceleration.x`` [m/s^2]."""
    ay: float
    """``linear_acceleration.y`` [m/s^2]."""
    yaw_rate: float
    """``angular_velocity.z`` [rad/s]."""
    az: float = math.nan
    """``linear_acceleration.z`` [m/s^2]; NaN when the source gives none (older records)."""
    roll_rate: float = 0.0
    """``angular_velocity.x`` [rad/s]."""
    pitch_rate: float = 0.0
    """``angular_velocity.y`` [rad/s]."""
    frame_id: str = ""
    """``header.frame_id``; empty: the vehicle's base frame is assumed."""
    orientation: tuple[float, float, float, float] | None = None
    """``orientation`` (x, y, z, w), None when ``orientation_covariance[0]`` is -1 (not given)."""


PipelineInput = JointStateInput | OdometryInput | ImuInput
"""Any of the three inputs."""
