"""The input messages' direct CDR decoding against rosbags: the same values, the same refusals."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tire_eucb.bag.input_cdr import decode_input
from tire_eucb.bag.messages import IMU, JOINT_STATE, ODOMETRY, TYPESTORE, header_at_ns
from tire_eucb.bag.reader import imu_record

_T = TYPESTORE.types
finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
any_float = st.floats(width=64)
stamps = st.integers(0, 2**31 - 1).flatmap(lambda s: st.integers(0, 999_999_999).map(lambda n: (s, n)))
text = st.text(max_size=12)


def _vector(values: list[float]) -> object:
    return _T["geometry_msgs/msg/Vector3"](x=values[0], y=values[1], z=values[2])


def _header(stamp: tuple[int, int], frame: str) -> object:
    return header_at_ns(stamp[0] * 1_000_000_000 + stamp[1], frame)


@st.composite
def joint_states(draw: st.DrawFn) -> object:
    n = draw(st.integers(0, 7))
    names = draw(st.lists(text, min_size=n, max_size=n))
    sizes = [draw(st.sampled_from([0, n])) for _ in range(3)]
    arrays = [np.array(draw(st.lists(any_float, min_size=k, max_size=k)), dtype=np.float64) for k in sizes]
    return _T[JOINT_STATE](
        header=_header(draw(stamps), draw(text)), name=names, position=arrays[0], velocity=arrays[1], effort=arrays[2]
    )


@st.composite
def imus(draw: st.DrawFn) -> object:
    values = draw(st.lists(any_float, min_size=37, max_size=37))
    if draw(st.booleans()):
        values[4] = -1.0  # no orientation (REP-145)
    return _T[IMU](
        header=_header(draw(stamps), draw(text)),
        orientation=_T["geometry_msgs/msg/Quaternion"](x=values[0], y=values[1], z=values[2], w=values[3]),
        orientation_covariance=np.array(values[4:13]),
        angular_velocity=_vector(values[13:16]),
        angular_velocity_covariance=np.array(values[16:25]),
        linear_acceleration=_vector(values[25:28]),
        linear_acceleration_covariance=np.array(values[28:37]),
    )


@st.composite
def odometries(draw: st.DrawFn) -> object:
    values = draw(st.lists(finite, min_size=85, max_size=85))
    pose = _T["geometry_msgs/msg/Pose"](
        position=_T["geometry_msgs/msg/Point"](x=values[0], y=values[1], z=values[2]),
        orientation=_T["geometry_msgs/msg/Quaternion"](x=values[3], y=values[4], z=values[5], w=values[6]),
    )
    twist = _T["geometry_msgs/msg/Twist"](linear=_vector(values[43:46]), angular=_vector(values[46:49]))
    return _T[ODOMETRY](
        header=_header(draw(stamps), draw(text)),
        child_frame_id=draw(text),
        pose=_T["geometry_msgs/msg/PoseWithCovariance"](pose=pose, covariance=np.array(values[7:43])),
        twist=_T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.array(values[49:85])),
    )


messages = st.one_of(
    joint_states().map(lambda m: (m, JOINT_STATE)),
    imus().map(lambda m: (m, IMU)),
    odometries().map(lambda m: (m, ODOMETRY)),
)


def rosbags_fields(raw: bytes, msgtype: str) -> tuple:
    """What the reader took from rosbags' message before: stamp [ns] and [s], the used fields, child frame."""
    msg = TYPESTORE.deserialize_cdr(raw, msgtype)
    stamp = msg.header.stamp
    ns, seconds = stamp.sec * 1_000_000_000 + stamp.nanosec, stamp.sec + 1e-9 * stamp.nanosec
    if msgtype == JOINT_STATE:
        return ns, seconds, list(msg.name), [*map(float, msg.position)], [*map(float, msg.velocity)], ""
    if msgtype == IMU:
        acc, gyro, q = msg.linear_acceleration, msg.angular_velocity, msg.orientation
        orientation = None if msg.orientation_covariance[0] == -1.0 else (q.x, q.y, q.z, q.w)
        return (ns, seconds, float(acc.x), float(acc.y), float(gyro.z), float(acc.z), float(gyro.x), float(gyro.y),
                msg.header.frame_id, orientation, "")  # fmt: skip
    twist = msg.twist.twist
    return ns, seconds, float(twist.linear.x), float(twist.linear.y), float(twist.angular.z), msg.child_frame_id


def fast_fields(raw: bytes, msgtype: str) -> tuple:
    value, ns, child = decode_input(raw, msgtype)
    if msgtype == JOINT_STATE:
        return ns, value.stamp, list(value.names), list(value.positions), list(value.velocities), child
    if msgtype == IMU:
        return (ns, value.stamp, value.ax, value.ay, value.yaw_rate, value.az, value.roll_rate, value.pitch_rate,
                value.frame_id, value.orientation, child)  # fmt: skip
    return ns, value.stamp, value.vx, value.vy, value.yaw_rate, child


@settings(max_examples=150, deadline=None)
@given(messages, st.booleans())
def test_decodes_what_rosbags_decodes(message: tuple[object, str], little_endian: bool) -> None:
    msg, msgtype = message
    raw = bytes(TYPESTORE.serialize_cdr(msg, msgtype, little_endian=little_endian))
    # repr compares NaNs as equal and keeps -0.0 apart from 0.0: bit for bit
    assert repr(fast_fields(raw, msgtype)) == repr(rosbags_fields(raw, msgtype))


@settings(max_examples=300, deadline=None)
@given(messages, st.data())
def test_a_damaged_message_is_refused_unless_rosbags_reads_it_alike(
    message: tuple[object, str], data: st.DataObject
) -> None:
    msg, msgtype = message
    raw = bytearray(TYPESTORE.serialize_cdr(msg, msgtype))
    damage = data.draw(st.sampled_from(["cut", "extend", "flip"]))
    if damage == "cut":
        raw = raw[: data.draw(st.integers(0, max(len(raw) - 1, 0)))]
    elif damage == "extend":
        raw += bytes(data.draw(st.integers(1, 16)))
    else:
        where = data.draw(st.integers(0, len(raw) - 1))
        raw[where] ^= 1 << data.draw(st.integers(0, 7))
    raw_bytes = bytes(raw)
    try:
        fast = fast_fields(raw_bytes, msgtype)
    except ValueError:
        return  # refused: the reader asks rosbags, as before
    assert repr(fast) == repr(rosbags_fields(raw_bytes, msgtype))


def test_refuses_other_encapsulations() -> None:
    msg = _T[IMU](
        header=header_at_ns(1, "imu"),
        orientation=_T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        orientation_covariance=np.zeros(9), angular_velocity=_vector([0.0, 0.0, 0.1]),
        angular_velocity_covariance=np.zeros(9), linear_acceleration=_vector([1.0, 2.0, 9.8]),
        linear_acceleration_covariance=np.zeros(9),
    )  # fmt: skip
    raw = bytearray(TYPESTORE.serialize_cdr(msg, IMU))
    value, ns, _ = decode_input(bytes(raw), IMU)
    assert (value.ax, value.ay, value.yaw_rate, ns) == (1.0, 2.0, 0.1, 1)
    with pytest.raises(ValueError, match="no decoder"):
        decode_input(bytes(raw), "sensor_msgs/msg/MagneticField")
    raw[1] = 0x07  # XCDR2 little-endian
    with pytest.raises(ValueError, match="XCDR1"):
        decode_input(bytes(raw), IMU)


@pytest.mark.parametrize("damage", ["terminator", "name count", "trailing", "short"])
def test_refuses_what_rosbags_refuses(damage: str) -> None:
    from rosbags.serde import SerdeError

    msg = _T[JOINT_STATE](
        header=header_at_ns(5, "base"), name=["wheel_fl"], position=np.zeros(0), velocity=np.array([3.0]),
        effort=np.zeros(0),
    )  # fmt: skip
    raw = bytearray(TYPESTORE.serialize_cdr(msg, JOINT_STATE))
    assert fast_fields(bytes(raw), JOINT_STATE) == rosbags_fields(bytes(raw), JOINT_STATE)
    if damage == "terminator":
        raw[16 + len("base")] = ord("x")  # frame_id's NUL
    elif damage == "name count":
        raw[24:28] = (1000).to_bytes(4, "little")
    elif damage == "trailing":
        raw += bytes(8)
    else:
        raw = raw[:-4]
    with pytest.raises(SerdeError):
        TYPESTORE.deserialize_cdr(bytes(raw), JOINT_STATE)
    with pytest.raises(ValueError):
        decode_input(bytes(raw), JOINT_STATE)


def test_names_repeated_from_the_last_message_only_when_their_bytes_are() -> None:
    def message(names: list[str], frame: str) -> bytes:
        speeds = np.arange(len(names), dtype=np.float64)
        js = _T[JOINT_STATE](
            header=header_at_ns(7, frame), name=names, position=np.zeros(0), velocity=speeds, effort=np.zeros(0)
        )
        return bytes(TYPESTORE.serialize_cdr(js, JOINT_STATE))

    sequence = [(["fl", "fr"], ""), (["fl", "fr"], "base_link"), (["fl", "fx"], ""), (["fl"], "b"), (["fl", "fr"], "")]
    for names, frame in sequence:  # the frame shifts the field's offset; the names must follow every change
        raw = message(names, frame)
        assert fast_fields(raw, JOINT_STATE) == rosbags_fields(raw, JOINT_STATE)


@settings(max_examples=100, deadline=None)
@given(imus(), st.booleans())
def test_the_reader_gives_the_same_imu_record_through_rosbags(msg: object, little_endian: bool) -> None:
    raw = bytes(TYPESTORE.serialize_cdr(msg, IMU, little_endian=little_endian))
    value, _, _ = decode_input(raw, IMU)
    through_rosbags = imu_record(value.stamp, TYPESTORE.deserialize_cdr(raw, IMU))
    assert repr(through_rosbags) == repr(value)
