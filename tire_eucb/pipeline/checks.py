"""Plausibility checks of the pipeline's inputs: each returns why a message is dropped, or None.

A message is dropped, never repaired: a NaN or infinite used value, an array
whose length does not match ``name``, a configured joint missing from a message
that holds some of them, and a value beyond :class:`~.config.InputLimits`
(a sensor fault or a unit error: 600 rad/s of wheel speed is 670 km/h on a
0.31 m tyre).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput

if TYPE_CHECKING:
    from tire_eucb.pipeline.config import PipelineConfig


def holds_configured_joints(msg: JointStateInput, config: PipelineConfig) -> bool:
    """The message names at least one configured wheel or steer joint.

    One that names none is another publisher's on a shared ``joint_states`` topic (an
    arm, a suspension): the pipeline ignores it and counts it, it is no fault.
    """
    names = set(msg.names)
    return any(n in names for n in (*config.wheel_joints, *config.steer_joints))


def check_joint_states(msg: JointStateInput, config: PipelineConfig) -> str | None:
    """Why a joint_states message that holds configured joints is unusable, or None.

    A message may hold the wheels, the steer joints, both, or other joints as well.
    """
    names = list(msg.names)
    wheels = [n in names for n in config.wheel_joints]
    steers = [n in names for n in config.steer_joints]
    if any(wheels) and not all(wheels):
        missing = [n for n, present in zip(config.wheel_joints, wheels, strict=True) if not present]
        return f"wheel joints missing: {', '.join(missing)}"
    if any(steers) and not all(steers):
        missing = [n for n, present in zip(config.steer_joints, steers, strict=True) if not present]
        return f"steer joints missing: {', '.join(missing)}"
    if len(set(names)) != len(names):
        return "a joint name appears twice"
    limits = config.limits
    if any(wheels):
        if len(msg.velocities) != len(names):
            return f"velocity and name of different lengths: {len(msg.velocities)} entries for {len(names)} names"
        speeds = [msg.velocities[names.index(n)] for n in config.wheel_joints]
        reason = _bad_values("wheel speed", speeds, limits.max_wheel_speed)
        if reason:
            return reason
    if any(steers):
        if len(msg.positions) != len(names):
            return f"position and name of different lengths: {len(msg.positions)} entries for {len(names)} names"
        angles = [msg.positions[names.index(n)] for n in config.steer_joints]
        return _bad_values("steer angle", angles, limits.max_steer)
    return None


def check_odometry(msg: OdometryInput, config: PipelineConfig) -> str | None:
    """Why an odom message is unusable, or None."""
    limits = config.limits
    return _bad_values("odom velocity", [msg.vx, msg.vy], limits.max_speed) or _bad_values(
        "odom yaw rate", [msg.yaw_rate], limits.max_yaw_rate
    )


def check_imu(msg: ImuInput, config: PipelineConfig) -> str | None:
    """Why an imu message is unusable, or None.

    ``a_z`` may be NaN (a record that has none). The orientation is not judged: one that is
    no rotation (zero-filled by a driver that ignores REP-145's -1) is simply not used
    (:meth:`.gravity.Gravity.kinematic`).
    """
    limits = config.limits
    accelerations = [msg.ax, msg.ay] + ([] if math.isnan(msg.az) else [msg.az])
    return (
        _bad_values("imu acceleration", accelerations, limits.max_acceleration)
        or _bad_values("imu yaw rate", [msg.yaw_rate], limits.max_yaw_rate)
        or _bad_values("imu roll or pitch rate", [msg.roll_rate, msg.pitch_rate], limits.max_yaw_rate)
    )


def _bad_values(what: str, values: list[float], limit: float) -> str | None:
    for value in values:
        if not math.isfinite(value):
            return f"non-finite {what} {value!r}"
        if abs(value) > limit:
            return f"implausible {what} {value!r} (limit {limit})"
    return None
