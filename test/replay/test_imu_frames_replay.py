"""Replay of bags whose IMU is turned: /tf_static read from the bag, a wrong frame_id reported in results.mcap."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from estimation.driving import ROOT, manoeuvre, measure
from rosbags.highlevel import AnyReader

from replay.bags import EPOCH
from tire_eucb.bag.messages import IMU, JOINT_STATE, ODOMETRY, TYPESTORE, header, imu, joint_state, odometry, stamp_ns
from tire_eucb.bag.writer import BagWriter
from tire_eucb.cli import main
from tire_eucb.pipeline.parameters import write_params_file

_T = TYPESTORE.types
TIRE = ROOT / "config" / "tires" / "paper_sim.yaml"
NAMES = ["wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint", "steer_fl_joint", "steer_fr_joint"]
YAW_90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""base_link -> imu_link of an IMU turned 90 degrees left: v_base = R v_imu."""


def tf_static(parent: str, child: str, yaw: float) -> object:
    """A ``tf2_msgs/TFMessage`` of one transform turned ``yaw`` about z (translation 1 m forward: not read)."""
    rotation = _T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
    transform = _T["geometry_msgs/msg/Transform"](
        translation=_T["geometry_msgs/msg/Vector3"](x=1.0, y=0.0, z=0.3), rotation=rotation
    )
    stamped = _T["geometry_msgs/msg/TransformStamped"](
        header=header(EPOCH, parent), child_frame_id=child, transform=transform
    )
    return _T["tf2_msgs/msg/TFMessage"](transforms=[stamped])


def weaving_bag(path: Path, rotation: np.ndarray, frame_id: str, transform: object | None = None) -> Path:
    """3 s of the weaving manoeuvre, IMU with gravity mounted at ``rotation``; /tf_static 0.5 s in, if given."""
    with BagWriter(path) as bag:
        for k in range(300):
            t = EPOCH + 0.01 * k
            m = measure(*manoeuvre(0.01 * k), 1.0, 0.7)
            log = stamp_ns(t)
            f = rotation.T @ np.array([m.ax, m.ay, 9.80665])
            w = rotation.T @ np.array([0.0, 0.0, m.yaw_rate])
            bag.write("/odom", ODOMETRY, log, odometry(t, (m.vx, m.vy, 0.0), (0.0, 0.0, m.yaw_rate)))
            bag.write("/imu", IMU, log, imu(t, tuple(f), tuple(w), frame_id))
            speeds = [*m.wheel_speeds, 0.0, 0.0]
            bag.write("/joint_states", JOINT_STATE, log, joint_state(t, NAMES, [0.0] * 4 + list(m.steer), speeds))
            if transform is not None and k == 50:  # after the first IMU messages: read before them all the same
                bag.write("/tf_static", "tf2_msgs/msg/TFMessage", log, transform)
    return path


def replay(bag: Path, tmp_path: Path) -> Path:
    params = tmp_path / "params.yaml"
    write_params_file(params, {"tire_file": str(TIRE)})
    out = tmp_path / f"{bag.name}_out"
    assert main(["replay", str(bag), "--params", str(params), "--out", str(out)]) == 0
    return out


def numbers(path: Path) -> np.ndarray:
    """The file's numeric columns (friction.csv's regime_x, regime_y are words: :func:`words`)."""
    with path.open(newline="") as handle:
        header, *rows = list(csv.reader(handle))
    keep = [i for i, name in enumerate(header) if not name.startswith("regime")]
    return np.array([[float(row[i]) for i in keep] for row in rows])


def words(path: Path) -> list[list[str]]:
    """The file's word columns, ``regime_*``."""
    with path.open(newline="") as handle:
        header, *rows = list(csv.reader(handle))
    keep = [i for i, name in enumerate(header) if name.startswith("regime")]
    return [[row[i] for i in keep] for row in rows]


def imu_statuses(out: Path) -> list[tuple[int, str, dict[str, str]]]:
    """Level, message and values of every ``imu frame`` status in results.mcap."""
    found = []
    with AnyReader([out / "results.mcap"]) as reader:
        connections = [c for c in reader.connections if c.topic == "/diagnostics"]
        for connection, _, raw in reader.messages(connections):
            for status in reader.deserialize(raw, connection.msgtype).status:
                if status.name.endswith("imu frame"):
                    found.append((status.level, status.message, {kv.key: kv.value for kv in status.values}))
    return found


def test_an_imu_turned_90_degrees_in_tf_static_replays_as_an_aligned_one(tmp_path: Path) -> None:
    aligned = replay(weaving_bag(tmp_path / "aligned", np.eye(3), "base_link"), tmp_path)
    transform = tf_static("base_link", "imu_link", math.pi / 2)
    turned = replay(weaving_bag(tmp_path / "turned", YAW_90, "imu_link", transform), tmp_path)
    unrotated = replay(weaving_bag(tmp_path / "unrotated", YAW_90, "imu_link"), tmp_path)
    for name in ("forces.csv", "friction.csv"):
        np.testing.assert_allclose(numbers(turned / name), numbers(aligned / name), rtol=1e-6, atol=1e-6)
        assert words(turned / name) == words(aligned / name)
    assert np.max(np.abs(numbers(unrotated / "forces.csv") - numbers(aligned / "forces.csv"))) > 100.0
    level, message, values = imu_statuses(turned)[-1]
    assert level == 0 and "/tf_static base_link -> imu_link" in message
    assert values["tf_static"] == "read from the bag; 1 transforms" and values["gravity"] == "present"


def test_a_wrong_frame_id_is_counted_and_named_in_the_results_diagnostics(tmp_path: Path) -> None:
    out = replay(weaving_bag(tmp_path / "wrong", np.eye(3), "imu_wrong"), tmp_path)
    statuses = imu_statuses(out)
    assert statuses and all(level == 1 and "'imu_wrong' unknown" in message for level, message, _ in statuses)
    assert statuses[-1][2]["unknown frame: imu_wrong"] == statuses[-1][2]["unknown frame samples"]
    assert int(statuses[-1][2]["unknown frame samples"]) >= 190  # the last report, at 2 s of the 3
    summary = (out / "summary.txt").read_text()
    assert "warning: imu: frame_id 'imu_wrong' is neither 'base_link'" in summary and "(300 messages)" in summary
