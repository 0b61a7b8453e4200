"""The bag reader on real bags written here: both storages, remapping, truth, and bad bags."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer

from tire_eucb.bag.messages import (
    IMU,
    JOINT_STATE,
    ODOMETRY,
    TYPESTORE,
    VECTOR3_STAMPED,
    imu,
    joint_state,
    odometry,
    stamp_ns,
    vector3_stamped,
)
from tire_eucb.bag.reader import DEFAULT_TOPICS, BagReader, TruthFriction, parse_topic_remaps
from tire_eucb.bag.writer import BagWriter
from tire_eucb.errors import BagError, UsageError
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput

T0 = 1_700_000_000.0
NAMES = ["wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint"]


def write_bag(path: Path, storage: str = "mcap", n: int = 50, odom_topic: str = "/odom", odom_type: str = ODOMETRY):
    with BagWriter(path, storage) as bag:
        for k in range(n):
            t = T0 + 0.01 * k
            bag.write("/joint_states", JOINT_STATE, stamp_ns(t), joint_state(t, NAMES, [0.0] * 4, [64.5 + k] * 4))
            bag.write("/imu", IMU, stamp_ns(t), imu(t, (0.5, -0.25, 9.81), (0.0, 0.0, 0.125)))
            if odom_type == ODOMETRY:
                bag.write(odom_topic, ODOMETRY, stamp_ns(t), odometry(t, (20.0, 0.5, 0.0), (0.0, 0.0, 0.1)))
            else:
                bag.write(odom_topic, odom_type, stamp_ns(t), vector3_stamped(t, 20.0, 0.0))
            bag.write("/truth/friction", VECTOR3_STAMPED, stamp_ns(t), vector3_stamped(t, 0.9, 0.8))
    return path


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_round_trip_in_log_time_order(tmp_path: Path, storage: str) -> None:
    bag = write_bag(tmp_path / "bag", storage)
    with BagReader(bag) as reader:
        records = list(reader.records())
        assert reader.stopped is None
        assert reader.warnings == []
    assert [r.log_time for r in records] == sorted(r.log_time for r in records)
    assert {r.role for r in records} == {"joint_states", "imu", "odom", "truth_friction"}
    js = [r for r in records if r.role == "joint_states"]
    assert len(js) == 50
    assert isinstance(js[3].value, JointStateInput)
    assert list(js[3].value.names) == NAMES
    np.testing.assert_array_equal(js[3].value.velocities, [67.5] * 4)
    assert js[3].stamp_ns == stamp_ns(T0 + 0.03)
    assert js[3].value.stamp == pytest.approx(T0 + 0.03, abs=1e-9)
    odom = next(r.value for r in records if r.role == "odom")
    assert isinstance(odom, OdometryInput)
    assert (odom.vx, odom.vy, odom.yaw_rate) == (20.0, 0.5, 0.1)
    imu_in = next(r.value for r in records if r.role == "imu")
    assert isinstance(imu_in, ImuInput)
    assert (imu_in.ax, imu_in.ay, imu_in.yaw_rate) == (0.5, -0.25, 0.125)
    truth = next(r.value for r in records if r.role == "truth_friction")
    assert truth == TruthFriction(truth.stamp, 0.9, 0.8)


def test_storage_file_inside_the_folder_is_accepted(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag")
    with BagReader(bag / "bag.mcap") as reader:
        assert sum(1 for _ in reader.records()) == 200


def test_folder_without_metadata_reads_its_one_storage_file(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag")
    (bag / "metadata.yaml").unlink()
    with BagReader(bag) as reader:
        assert sum(1 for _ in reader.records()) == 200
        assert "no metadata.yaml" in reader.warnings[0]


def test_remapped_topic(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", odom_topic="/car/odom")
    with BagReader(bag) as reader:
        assert not reader.present("odom")
    with BagReader(bag, parse_topic_remaps(["odom=car/odom"])) as reader:
        assert reader.present("odom")
        assert sum(r.role == "odom" for r in reader.records()) == 50


def test_remap_errors() -> None:
    assert parse_topic_remaps([])["imu"] == DEFAULT_TOPICS["imu"]
    with pytest.raises(UsageError, match="expected ROLE=NAME"):
        parse_topic_remaps(["odom"])
    with pytest.raises(UsageError, match="unknown role 'wheel'"):
        parse_topic_remaps(["wheel=/x"])


def test_wrong_type_on_an_input_topic_is_skipped_with_a_warning(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", odom_type=VECTOR3_STAMPED)
    with BagReader(bag) as reader:
        assert not reader.present("odom")
        assert any("/odom has type geometry_msgs/msg/Vector3Stamped, expected nav_msgs/msg/Odometry" in w
                   for w in reader.warnings)  # fmt: skip
        assert {r.role for r in reader.records()} == {"joint_states", "imu", "truth_friction"}


@pytest.mark.parametrize("make", ["missing", "empty_dir", "text_file", "bad_metadata"])
def test_not_a_bag(tmp_path: Path, make: str) -> None:
    path = tmp_path / "x"
    if make == "empty_dir":
        path.mkdir()
    elif make == "text_file":
        path = tmp_path / "x.txt"
        path.write_text("hello")
    elif make == "bad_metadata":
        path = write_bag(tmp_path / "bag")
        (path / "metadata.yaml").write_text("rosbag2_bagfile_information: {version: 9}\n")
        (path / "bag.mcap").write_bytes(b"not an mcap file")
    with pytest.raises(BagError, match=str(path.name)):
        BagReader(path)


def test_truncated_mcap_keeps_what_was_written(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", n=3000)  # several chunks
    storage = bag / "bag.mcap"
    data = storage.read_bytes()
    storage.write_bytes(data[: len(data) // 2])
    with BagReader(bag) as reader:
        records = list(reader.records())
        assert any("record by record from its start" in w for w in reader.warnings)
        assert f"(of {len(data) // 2})" in reader.stopped
    assert 1000 < len(records) < 12000
    assert [r.log_time for r in records] == sorted(r.log_time for r in records)


@pytest.mark.parametrize("compression", ["none", "zstd"])
def test_a_recording_of_one_chunk_cut_short_keeps_the_messages_before_the_cut(tmp_path: Path, compression) -> None:
    # a short recording is one chunk (rosbags closes one at 1 MiB), schemas and channels inside it
    bag = tmp_path / "bag"
    writer = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    if compression == "zstd":
        writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    with writer:
        conn = writer.add_connection("/imu", IMU, typestore=TYPESTORE)
        for k in range(2000):
            t = T0 + 0.01 * k
            raw = TYPESTORE.serialize_cdr(imu(t, (0.01 * k, 0.0, 9.81), (0.0, 0.0, 0.1)), IMU)
            writer.write(conn, stamp_ns(t), raw)
    storage = bag / "bag.mcap"
    data = storage.read_bytes()
    assert data[43] == 0x06  # the chunk record, after the magic and the header record
    (length,) = struct.unpack("<Q", data[44:52])
    storage.write_bytes(data[: 52 + length // 2])  # cut in the middle of the chunk
    with BagReader(bag) as reader:
        assert reader.present("imu")
        records = list(reader.records())
        assert "the file ends inside the record at byte 43" in reader.stopped
    # every complete message before the cut; with zstd, up to the last complete block (128 KiB)
    low = 550 if compression == "zstd" else 990
    assert low < len(records) <= 1000
    assert [r.value.ax for r in records] == pytest.approx([0.01 * k for k in range(len(records))])


def test_an_overwritten_stretch_of_an_indexed_mcap_is_reported_with_what_was_read(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", n=300)  # one chunk: rosbags skips the rest of it without an error
    storage = bag / "bag.mcap"
    data = bytearray(storage.read_bytes())
    middle = len(data) // 2
    data[middle : middle + 4096] = bytes(range(256)) * 16
    storage.write_bytes(bytes(data))
    with BagReader(bag) as reader:
        records = list(reader.records())
        assert reader.stopped is not None and "damaged: " in reader.stopped
        assert f"{len(records)} of the 1200 messages the bag's index counts" in reader.stopped
    assert 300 < len(records) < 900


def test_a_chunk_that_rosbags_cannot_parse_gives_its_messages_before_the_damage(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", n=300)  # one chunk: rosbags raises on it before yielding any message
    storage = bag / "bag.mcap"
    data = bytearray(storage.read_bytes())
    assert data[43] == 0x06 and data[52 + 28 : 52 + 32] == bytes(4)  # the chunk, uncompressed
    offset = 52 + 28 + 4 + 8  # its records: opcode, length, content
    for _ in range(400):  # the schemas, channels and the first messages
        (length,) = struct.unpack_from("<Q", data, offset + 1)
        offset += 9 + length
    data[offset + 1 : offset + 9] = b"\xff" * 8  # a record's length overwritten: nothing after it parses
    storage.write_bytes(bytes(data))
    with BagReader(bag) as reader:
        records = list(reader.records())
        assert any("read the rest of bag.mcap record by record" in w for w in reader.warnings)
        assert reader.stopped is not None and "damaged: " in reader.stopped
    assert 200 < len(records) < 400
    assert [r.log_time for r in records] == sorted(r.log_time for r in records)


def test_corrupt_bytes_in_an_mcap_chunk_end_or_skip_cleanly(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", n=3000)
    storage = bag / "bag.mcap"
    data = bytearray(storage.read_bytes())
    middle = len(data) // 3
    data[middle : middle + 2000] = bytes(range(256)) * 7 + bytes(208)
    storage.write_bytes(bytes(data))
    with BagReader(bag) as reader:
        records = list(reader.records())
        problems = reader.stopped or "; ".join(reader.warnings)
    assert 0 < len(records) < 12000
    assert problems


@pytest.mark.parametrize("text", ["foo: [\n", ""])
def test_an_unreadable_metadata_file_reads_the_storage_file_alone(tmp_path: Path, text: str) -> None:
    bag = write_bag(tmp_path / "bag")
    (bag / "metadata.yaml").write_text(text)
    with BagReader(bag) as reader:
        assert sum(1 for _ in reader.records()) == 200
        assert reader.stopped is None
        assert len(reader.warnings) == 1 and reader.warnings[0].endswith("; read bag.db3 alone".replace("db3", "mcap"))
        assert "\n" not in reader.warnings[0]


def test_sqlite_file_with_a_page_overwritten_keeps_the_rows_before_it(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "sqlite3", n=1000)
    storage = bag / "bag.db3"
    data = bytearray(storage.read_bytes())
    middle = len(data) // 2 // 4096 * 4096
    data[middle : middle + 4096] = bytes(range(256)) * 16
    storage.write_bytes(bytes(data))
    with BagReader(bag) as reader:
        records = list(reader.records())
        assert "read the rows of bag.db3 directly" in reader.warnings[0]
        assert reader.stopped is not None and "malformed" in reader.stopped
    assert 500 < len(records) < 4000
    assert [r.log_time for r in records] == sorted(r.log_time for r in records)


def test_truncated_sqlite_file_is_one_clear_error(tmp_path: Path) -> None:
    bag = write_bag(tmp_path / "bag", "sqlite3", n=3000)
    storage = bag / "bag.db3"
    data = storage.read_bytes()
    storage.write_bytes(data[: len(data) // 2])
    with pytest.raises(BagError, match=r"bag: cannot open bag: .*malformed"):
        BagReader(bag)
