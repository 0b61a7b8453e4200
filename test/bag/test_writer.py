"""Bag round trip: written with BagWriter, read back with rosbags' Reader."""

import pytest
from rosbags.rosbag2 import Reader

from tire_eucb.bag.messages import (
    DIAGNOSTIC_ARRAY,
    TYPESTORE,
    VECTOR3_STAMPED,
    WRENCH_STAMPED,
    diagnostic_array,
    diagnostic_status,
    header_seconds,
    stamp_ns,
    vector3_stamped,
    wrench_stamped,
)
from tire_eucb.bag.writer import BagWriter

T0 = 1_700_000_000.0


def _read(path):
    with Reader(path) as reader:
        return [(c.topic, c.msgtype, t, TYPESTORE.deserialize_cdr(raw, c.msgtype)) for c, t, raw in reader.messages()]


def test_round_trip_in_timestamp_order(tmp_path):
    path = tmp_path / "bag"
    with BagWriter(path) as bag:
        for k in (2, 0, 1):
            t = T0 + 0.01 * k
            bag.write("/friction", VECTOR3_STAMPED, stamp_ns(t), vector3_stamped(t, 0.9 - 0.1 * k, 0.8))
        bag.write("/tire_forces/fl", WRENCH_STAMPED, stamp_ns(T0 + 0.005),
                  wrench_stamped(T0 + 0.005, (1.0, -2.0, 3000.0), frame_id="wheel_fl"))  # fmt: skip
        status = diagnostic_status(1, "tire_eucb: inputs", "imu stale", {"imu_age": "0.3"})
        bag.write(
            "/diagnostics", DIAGNOSTIC_ARRAY, stamp_ns(T0 + 0.02), diagnostic_array(stamp_ns(T0 + 0.02), [status])
        )
    messages = _read(path)
    assert [m[0] for m in messages] == ["/friction", "/tire_forces/fl", "/friction", "/friction", "/diagnostics"]
    stamps = [m[2] for m in messages]
    assert stamps == sorted(stamps)
    for _, _, t, msg in messages:
        assert stamp_ns(header_seconds(msg.header)) == t
    assert [m[3].vector.x for m in messages if m[0] == "/friction"] == pytest.approx([0.9, 0.8, 0.7])
    wrench = messages[1][3]
    assert wrench.header.frame_id == "wheel_fl" and wrench.wrench.force.z == 3000.0
    diag = messages[-1][3].status[0]
    assert diag.level == 1 and diag.values[0].key == "imu_age" and diag.values[0].value == "0.3"


def test_a_bag_interrupted_by_an_error_is_still_readable(tmp_path):
    path = tmp_path / "bag"
    with pytest.raises(RuntimeError), BagWriter(path) as bag:
        bag.write("/friction", VECTOR3_STAMPED, stamp_ns(T0), vector3_stamped(T0, 0.5, 0.5))
        raise RuntimeError("interrupted")
    assert len(_read(path)) == 1


def test_one_type_per_topic(tmp_path):
    with BagWriter(tmp_path / "bag") as bag:
        bag.write("/x", VECTOR3_STAMPED, 1, vector3_stamped(1e-9, 0.0, 0.0))
        with pytest.raises(ValueError, match="has type"):
            bag.write("/x", WRENCH_STAMPED, 2, wrench_stamped(2e-9, (0.0, 0.0, 0.0)))
