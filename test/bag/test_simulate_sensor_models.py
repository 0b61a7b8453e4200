"""``tire-eucb simulate --sensors``: the ideal bag as before, the realistic bag's IMU, /tf_static and truth files."""

import csv
import hashlib
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from rosbags.highlevel import AnyReader
from scipy.spatial.transform import Rotation

from tire_eucb.cli import main

GOLDEN_BAG = Path(__file__).parents[1] / "replay" / "data" / "golden" / "mu_step_8s_seed3"
SENSOR_TOPICS = ("/joint_states", "/imu", "/odom")


def _sensor_digests(bag: Path) -> dict[str, str]:
    digests = {topic: hashlib.sha256() for topic in SENSOR_TOPICS}
    with AnyReader([bag]) as reader:
        for connection, timestamp, raw in reader.messages():
            if connection.topic in digests:
                digests[connection.topic].update(timestamp.to_bytes(8, "little") + bytes(raw))
    return {topic: digest.hexdigest() for topic, digest in digests.items()}


def test_the_ideal_sensors_still_give_the_golden_bag(tmp_path):
    """The golden bag is ``simulate --scenario mu_step --duration 8 --seed 3``'s sensor topics, recorded before
    the real-car model existed (test/replay/data/golden/README.md): the default must give them to the bit."""
    out = tmp_path / "ideal"
    assert main(["simulate", "--scenario", "mu_step", "--duration", "8", "--seed", "3", "--out", str(out)]) == 0
    assert _sensor_digests(out) == _sensor_digests(GOLDEN_BAG)
    info = yaml.safe_load((out / "simulation.yaml").read_text())
    assert info["sensors"] == "ideal" and info["calibration_truth"] is None and info["tf_static"] is False


def _messages(bag: Path) -> dict[str, list]:
    found: dict[str, list] = {}
    with AnyReader([bag]) as reader:
        for connection, _, raw in reader.messages():
            found.setdefault(connection.topic, []).append(reader.deserialize(raw, connection.msgtype))
    return found


@pytest.fixture(scope="module")
def realistic(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("real") / "bag"
    args = ["simulate", "--scenario", "mixed_drive", "--sensors", "realistic", "--seed", "1", "--duration", "3"]
    assert main([*args, "--out", str(out)]) == 0
    return out


def test_the_realistic_bag_carries_the_mount_in_tf_static_and_the_imu_in_its_frame(realistic):
    messages = _messages(realistic)
    with AnyReader([realistic]) as reader:
        (connection,) = [c for c in reader.connections if c.topic == "/tf_static"]
        (qos,) = connection.ext.offered_qos_profiles
    assert qos.durability.name == "TRANSIENT_LOCAL" and qos.reliability.name == "RELIABLE" and qos.depth == 1
    (tf,) = messages["/tf_static"]
    (transform,) = tf.transforms
    assert transform.header.frame_id == "base_link" and transform.child_frame_id == "imu_link"
    q = transform.transform.rotation
    roll_pitch_yaw = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_euler("ZYX", degrees=True)[::-1]
    np.testing.assert_allclose(roll_pitch_yaw, [1.5, 3.0, 2.0], atol=1e-9)
    info = yaml.safe_load((realistic / "simulation.yaml").read_text())
    assert info["sensors"] == "realistic" and info["tf_static"] is True
    np.testing.assert_allclose(info["calibration_truth"]["mount_quaternion_xyzw"], [q.x, q.y, q.z, q.w])
    imu = messages["/imu"]
    assert {m.header.frame_id for m in imu} == {"imu_link"}
    assert all(m.orientation_covariance[0] == -1.0 for m in imu)
    az = np.array([m.linear_acceleration.z for m in imu])
    assert az.mean() == pytest.approx(9.81, abs=0.15)  # REP-145: gravity's reaction on the up axis
    assert np.std([m.angular_velocity.x for m in imu]) > 0.0 and np.std([m.angular_velocity.y for m in imu]) > 0.0
    assert 20 * 3 - 2 <= len(messages["/odom"]) <= 20 * 3  # 20 Hz
    assert 80 * 3 <= len(messages["/joint_states"]) <= 100 * 3


def test_the_truth_files_carry_grade_bank_and_the_real_car_constants(realistic):
    with (realistic / "truth.csv").open(newline="") as file:
        rows = list(csv.DictReader(file))
    assert len(rows) == 301  # 100 Hz in [0, 3] s
    for column in ("t", "mu_x", "mu_fl", "grade", "bank", "pitch", "roll", "fz_rr"):
        assert column in rows[0]
    assert max(abs(float(r["grade"])) for r in rows) > 0.0
    truth = yaml.safe_load((realistic / "simulation.yaml").read_text())["calibration_truth"]
    assert set(truth["rolling_radius_scale"]) == {"fl", "fr", "rl", "rr"}
    assert truth["stiffness_ratio_filter_over_truth"] == pytest.approx(1.3)
    assert truth["steer_offset_rad"] == pytest.approx(math.radians(0.4))
    assert len(truth["accel_bias_imu"]) == len(truth["gyro_bias_imu"]) == 3


def test_no_tf_static_leaves_the_mount_out(tmp_path):
    out = tmp_path / "unknown"
    args = ["simulate", "--scenario", "dry_cruise", "--sensors", "realistic", "--duration", "0.5", "--no-tf-static"]
    assert main([*args, "--out", str(out)]) == 0
    assert "/tf_static" not in _messages(out)
    assert yaml.safe_load((out / "simulation.yaml").read_text())["tf_static"] is False
