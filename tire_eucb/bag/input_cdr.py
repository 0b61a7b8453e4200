"""The three input messages decoded straight from their CDR bytes, only the fields the pipeline uses.

rosbags' ``deserialize_cdr`` builds every field of a message as a Python object: a
JointState's names and effort array, an Odometry's pose and two 36-element
covariances. Measured on the replay benchmark's bag, that is three quarters of the
reader's time. These decoders read the stamp and the used numbers at their offsets
and step over the rest.

The format is the rosbag2 default, XCDR1 (OMG DDS-XTYPES 1.3, sec. 7.4.3): a 4-byte
encapsulation header (``00 01`` little-endian, ``00 00`` big-endian, then two option
bytes), then the fields in declaration order, each aligned to its own size counted
from the end of that header (8 for a double); a string is its uint32 length, NUL
included, and the bytes; a sequence its uint32 count and the elements, aligned to
the element only when there is one. :func:`decode_input` accepts exactly what
rosbags does: the same encapsulations, a string's length within the buffer and its
NUL terminator, UTF-8 names, and at most 3 bytes of padding after the last field.
Anything else raises :class:`ValueError`, and the reader then asks rosbags
(:meth:`~tire_eucb.bag.reader.BagReader.records`), so that a message these decoders
refuse is treated exactly as before they existed.
"""

from __future__ import annotations

import struct
from collections.abc import Callable

from tire_eucb.bag.messages import IMU, JOINT_STATE, ODOMETRY, TYPESTORE
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput

BODY = 4
"""Bytes of the encapsulation header; alignment counts from here."""

_U32 = {"<": struct.Struct("<I"), ">": struct.Struct(">I")}
_STAMP = {"<": struct.Struct("<iI"), ">": struct.Struct(">iI")}
_DOUBLE = {"<": struct.Struct("<d"), ">": struct.Struct(">d")}

IMU_DOUBLES = 4 + 9 + 3 + 9 + 3 + 9
"""orientation, its covariance, angular_velocity, its covariance, linear_acceleration, its covariance."""
ODOMETRY_DOUBLES = 3 + 4 + 36 + 3 + 3 + 36
"""pose.pose (position, orientation), pose.covariance, twist.twist (linear, angular), twist.covariance."""
ODOMETRY_USED = (43, 44, 48)
"""Index among an Odometry's doubles of twist.twist.linear.x, .y and angular.z (the input's fields in order)."""
IMU_ORIENTATION_COVARIANCE = 4
"""Index among an Imu's doubles of ``orientation_covariance[0]``; the orientation's x, y, z, w are the first four."""
IMU_USED = (25, 26, 15, 27, 13, 14)
"""Index among an Imu's doubles of linear_acceleration.x, .y, angular_velocity.z, linear_acceleration.z,
angular_velocity.x, .y: the input's numeric fields in order."""
NO_ORIENTATION = -1.0
"""``orientation_covariance[0]`` of an IMU that gives no orientation (REP-145, sensor_msgs/Imu)."""

Decoded = tuple[JointStateInput | OdometryInput | ImuInput, int, str]
"""The pipeline input, ``header.stamp`` in ns, and ``child_frame_id`` (odometry; else empty)."""


def decode_input(raw: bytes | memoryview, msgtype: str) -> Decoded:
    """Decode a JointState, Odometry or Imu message (module docstring).

    Parameters
    ----------
    raw : bytes or memoryview
        The serialised message, encapsulation header included.
    msgtype : str
        Its ROS type name (:data:`~tire_eucb.bag.messages.JOINT_STATE` ...).

    Returns
    -------
    Decoded

    Raises
    ------
    ValueError
        On anything this decoder does not read as rosbags would (a buffer too short
        for a field included; ``UnicodeDecodeError`` is a ValueError too).
    """
    decoder = _DECODERS.get(msgtype)
    if decoder is None:
        raise ValueError(f"no decoder for {msgtype}")
    try:
        return decoder(raw)
    except struct.error as err:
        raise ValueError(f"message too short: {err}") from None


def _order(raw: bytes | memoryview) -> str:
    if len(raw) < BODY or raw[0] != 0 or raw[1] not in (0, 1):
        raise ValueError("not an XCDR1 encapsulation")
    return "<" if raw[1] else ">"


def _align(pos: int, size: int) -> int:
    return pos + (-(pos - BODY) % size)


def _string(raw: bytes | memoryview, pos: int, order: str) -> tuple[str, int]:
    """A string at ``pos`` (already aligned) and the position after it."""
    (length,) = _U32[order].unpack_from(raw, pos)
    end = pos + 4 + length
    if length < 1 or end > len(raw) or raw[end - 1] != 0:
        raise ValueError(f"bad string of length {length} at {pos}")
    return bytes(raw[pos + 4 : end - 1]).decode(), end


def _header(raw: bytes | memoryview, order: str) -> tuple[int, float, str, int]:
    """``header.stamp`` in ns and in seconds (as the reader's ``header_seconds``), frame_id, the position after it."""
    sec, nanosec = _STAMP[order].unpack_from(raw, BODY)
    frame_id, pos = _string(raw, BODY + 8, order)
    return sec * 1_000_000_000 + nanosec, sec + 1e-9 * nanosec, frame_id, pos


def _doubles(raw: bytes | memoryview, pos: int, order: str) -> tuple[tuple[float, ...], int]:
    """A sequence of doubles at ``pos`` and the position after it."""
    pos = _align(pos, 4)
    (count,) = _U32[order].unpack_from(raw, pos)
    pos += 4
    if count > TYPESTORE.max_sequence_length:
        raise ValueError(f"sequence of {count} doubles longer than rosbags reads")
    if count == 0:
        return (), pos
    pos = _align(pos, 8)
    if pos + 8 * count > len(raw):
        raise ValueError(f"sequence of {count} doubles past the end")
    return struct.unpack_from(f"{order}{count}d", raw, pos), pos + 8 * count


def _finish(raw: bytes | memoryview, pos: int) -> None:
    if pos + 3 < len(raw):  # rosbags' size check: only the last field's padding may follow
        raise ValueError(f"{len(raw) - pos} bytes after the message")


class _NameBlock:
    """The last JointState's ``name`` field: (its bytes, the names, the byte order).

    A joint_states stream repeats its names in every message: when the bytes at the
    field's (4-aligned) start are those of the last message's field, they decode to the
    same names (the field delimits itself), so they are compared instead of decoded.
    Replaced in one assignment, so a reader in another thread sees one field or the other.
    """

    last: tuple[bytes, tuple[str, ...], str] = (b"", (), "")


def _names(raw: bytes | memoryview, pos: int, order: str) -> tuple[tuple[str, ...], int]:
    """The ``name`` field at ``pos`` (4-aligned) and the position after it."""
    block, names, block_order = _NameBlock.last
    size = len(block)
    if size and order == block_order and raw[pos : pos + size] == block:
        return names, pos + size
    (count,) = _U32[order].unpack_from(raw, pos)
    end = pos + 4
    if end + 5 * count > len(raw) or count > TYPESTORE.max_sequence_length:
        raise ValueError(f"{count} names past the end")
    decoded = []
    for _ in range(count):
        name, end = _string(raw, _align(end, 4), order)
        decoded.append(name)
    _NameBlock.last = (bytes(raw[pos:end]), tuple(decoded), order)
    return _NameBlock.last[1], end


def _joint_state(raw: bytes | memoryview) -> Decoded:
    order = _order(raw)
    stamp_ns, stamp, _, pos = _header(raw, order)
    names, pos = _names(raw, _align(pos, 4), order)
    positions, pos = _doubles(raw, pos, order)
    velocities, pos = _doubles(raw, pos, order)
    _, pos = _doubles(raw, pos, order)  # effort
    _finish(raw, pos)
    return JointStateInput(stamp, names, positions, velocities), stamp_ns, ""


def _fixed_doubles(raw: bytes | memoryview, pos: int, order: str, count: int) -> tuple[float, ...]:
    """The ``count`` doubles from ``pos`` (8-aligned first) that end the message."""
    pos = _align(pos, 8)
    end = pos + 8 * count
    if end > len(raw):
        raise ValueError("message shorter than its fields")
    _finish(raw, end)
    return struct.unpack_from(f"{order}{count}d", raw, pos)


def _odometry(raw: bytes | memoryview) -> Decoded:
    order = _order(raw)
    stamp_ns, stamp, _, pos = _header(raw, order)
    child, pos = _string(raw, _align(pos, 4), order)
    values = _fixed_doubles(raw, pos, order, ODOMETRY_DOUBLES)
    return OdometryInput(stamp, *(values[i] for i in ODOMETRY_USED)), stamp_ns, child


def _imu(raw: bytes | memoryview) -> Decoded:
    order = _order(raw)
    stamp_ns, stamp, frame_id, pos = _header(raw, order)
    values = _fixed_doubles(raw, pos, order, IMU_DOUBLES)
    given = values[IMU_ORIENTATION_COVARIANCE] != NO_ORIENTATION
    orientation = (values[0], values[1], values[2], values[3]) if given else None
    ax, ay, yaw_rate, az, roll_rate, pitch_rate = (values[i] for i in IMU_USED)
    value = ImuInput(stamp, ax, ay, yaw_rate, az, roll_rate, pitch_rate, frame_id, orientation)
    return value, stamp_ns, ""


_DECODERS: dict[str, Callable[[bytes | memoryview], Decoded]] = {
    JOINT_STATE: _joint_state,
    IMU: _imu,
    ODOMETRY: _odometry,
}
