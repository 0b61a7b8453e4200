"""``tire-eucb replay`` on bags written here: outputs as the node publishes them, bad bags, remapping, jobs."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from replay.bags import drive_bag
from tire_eucb.bag.messages import VECTOR3_STAMPED, stamp_ns, vector3_stamped
from tire_eucb.bag.reader import BagReader
from tire_eucb.bag.writer import BagWriter
from tire_eucb.cli import main
from tire_eucb.estimation.report import Regime
from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.parameters import read_params_file, write_params_file
from tire_eucb.pipeline.pipeline import Pipeline

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
OUTPUTS = ("results.mcap", "forces.csv", "friction.csv", "report.png", "summary.txt", ".tire-eucb-files")


def replay(*args: str | Path) -> int:
    return main(["replay", *map(str, args)])


def replayed_summary(bag: Path, params: Path, out: Path) -> str:
    """Replay ``bag`` into ``out`` (it must succeed) and return its summary."""
    assert replay(bag, "--params", params, "--out", out) == 0
    return (out / "summary.txt").read_text()


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def read_results(path: Path) -> dict[str, list[tuple[int, object]]]:
    topics: dict[str, list[tuple[int, object]]] = {}
    with Reader(path) as reader:
        for conn, log_time, raw in reader.messages():
            topics.setdefault(conn.topic, []).append((log_time, TYPESTORE.deserialize_cdr(raw, conn.msgtype)))
    return topics


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_outputs_are_the_pipelines_as_the_node_publishes_them(tmp_path: Path, params: Path, storage: str, capsys):
    bag = drive_bag(tmp_path / "bag", 3.0, storage, truth_mu=0.8)
    out = tmp_path / "out"
    assert replay(bag, "--params", params, "--out", out) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUTS)
    assert "truth score" in capsys.readouterr().out

    config = pipeline_config(read_params_file(params))
    pipeline, expected = Pipeline(config), []
    with BagReader(bag) as reader:
        for record in reader.records():
            if record.role in ("joint_states", "odom", "imu"):
                result = pipeline.process(record.value)
                if result.forces is not None:
                    expected.append((record.stamp_ns, record.log_time, result.forces))
    topics = read_results(out / "results.mcap")
    assert set(topics) == {"/tire_forces/fl", "/tire_forces/fr", "/tire_forces/rl", "/tire_forces/rr", "/friction",
                           "/diagnostics"}  # fmt: skip
    rows = read_csv(out / "forces.csv")
    assert len(rows) == len(expected) == len(topics["/tire_forces/fl"]) > 250
    for i, wheel in enumerate(("fl", "fr", "rl", "rr")):
        for (stamp, log_time, forces), (got_log, msg), row in zip(expected, topics[f"/tire_forces/{wheel}"], rows,
                                                                   strict=True):  # fmt: skip
            got_stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
            assert (got_stamp, got_log, msg.header.frame_id) == (stamp, log_time, f"wheel_{wheel}")
            assert (msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z) == (
                forces.fx[i], forces.fy[i], forces.fz[i])  # fmt: skip
            assert float(row[f"fz_{wheel}"]) == forces.fz[i]
            assert row["time"] == f"{stamp // 10**9}.{stamp % 10**9:09d}"
    friction = read_csv(out / "friction.csv")
    assert len(friction) == len(topics["/friction"]) > 250
    assert float(friction[-1]["mu_x"]) == topics["/friction"][-1][1].vector.x
    assert topics["/friction"][-1][1].header.frame_id == "base_link"
    assert 2 <= len(topics["/diagnostics"]) <= 3
    assert all(status.hardware_id for _, msg in topics["/diagnostics"] for status in msg.status)


def test_bag_folder_params_are_used_and_named(tmp_path: Path, params: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0)
    (bag / "params.yaml").write_text(params.read_text())
    assert replay(bag, "--out", tmp_path / "out") == 0
    assert "params.yaml (found in the bag folder)" in (tmp_path / "out" / "summary.txt").read_text()


def test_missing_topic_is_one_line_and_no_output(tmp_path: Path, params: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0, skip=lambda role, k: role == "odom")
    assert replay(bag, "--params", params, "--out", tmp_path / "out") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "no usable /odom" in err and str(bag) in err
    assert not (tmp_path / "out" / "results.mcap").exists()


def test_wrong_message_type_on_odom_names_the_topic_and_type(tmp_path: Path, params: Path, capsys) -> None:
    def vector_odom(bag: BagWriter, t: float) -> None:
        bag.write("/odom", VECTOR3_STAMPED, stamp_ns(t), vector3_stamped(t, 20.0, 0.0))

    bag = drive_bag(tmp_path / "bag", 1.0, topics={"odom": "/odom_good"}, extra=vector_odom)
    assert replay(bag, "--params", params, "--out", tmp_path / "out") == 2
    err = capsys.readouterr().err
    assert "no usable /odom" in err
    assert "/odom has type geometry_msgs/msg/Vector3Stamped, expected nav_msgs/msg/Odometry: skipped" in err
    assert replay(bag, "--params", params, "--out", tmp_path / "out", "--topic", "odom=/odom_good") == 0


def test_stamp_problems_and_gaps_are_reported_and_survived(tmp_path: Path, params: Path) -> None:
    def stamp_of(role: str, k: int, t: float) -> float:
        if role == "joint_states" and k % 50 == 10:
            return t - 0.01  # duplicated
        if role == "imu" and k % 50 == 20:
            return t - 0.05  # out of order
        return t

    bag = drive_bag(tmp_path / "bag", 4.0, stamp_of=stamp_of, skip=lambda role, k: 150 <= k < 200)
    out = tmp_path / "out"
    summary = replayed_summary(bag, params, out)
    assert "joint_states 350 messages, 7 duplicated and 0 out-of-order stamps, 1 gaps > 0.1 s" in summary
    assert "imu          350 messages, 0 duplicated and 7 out-of-order stamps, 1 gaps > 0.1 s" in summary
    assert "odom stale" in summary
    assert "; dropped: duplicated stamp 7\n" in summary  # joint_states, as the node counts them
    assert "; dropped: out-of-order stamp 7\n" in summary  # imu
    assert len(read_csv(out / "forces.csv")) > 250


def test_a_looped_bag_resets_once_per_loop_and_says_so(tmp_path: Path, params: Path) -> None:
    bag = drive_bag(tmp_path / "bag", 3.0, stamp_of=lambda role, k, t: t - 1.5 if k >= 150 else t)  # back 1.5 s
    out = tmp_path / "out"
    summary = replayed_summary(bag, params, out)
    assert "joint_states 300 messages, 0 duplicated and 0 out-of-order stamps, 1 jumps back," in summary
    assert "the stamps jumped back 1 times (a loop or a restart)" in summary
    assert "dropped: none" in summary
    assert len(read_csv(out / "forces.csv")) >= 295  # forces resume at once after the loop


def test_truncated_mcap_replays_what_is_there(tmp_path: Path, params: Path) -> None:
    bag = drive_bag(tmp_path / "bag", 30.0)
    storage = bag / "bag.mcap"
    data = storage.read_bytes()
    storage.write_bytes(data[: len(data) // 2])
    out = tmp_path / "out"
    summary = replayed_summary(bag, params, out)
    assert "File end magic is invalid.; read bag.mcap record by record from its start" in summary
    assert "status: stopped early: " in summary and "the file ends inside the record at byte" in summary
    assert 500 < len(read_csv(out / "forces.csv")) < 2900
    read_results(out / "results.mcap")


def test_a_short_recording_cut_short_replays_what_is_there(tmp_path: Path, params: Path) -> None:
    bag = drive_bag(tmp_path / "bag", 3.0)  # one MCAP chunk, the topics inside it
    storage = bag / "bag.mcap"
    data = storage.read_bytes()
    storage.write_bytes(data[: int(len(data) * 0.6)])
    out = tmp_path / "out"
    assert replay(bag, "--params", params, "--out", out) == 0
    assert 100 < len(read_csv(out / "forces.csv")) < 300
    read_results(out / "results.mcap")


def test_an_output_folder_that_is_a_file_is_one_line(tmp_path: Path, params: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0)
    (tmp_path / "afile").write_text("mine")
    assert replay(bag, "--params", params, "--out", tmp_path / "afile") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "afile" in err and "Traceback" not in err
    assert (tmp_path / "afile").read_text() == "mine"


def test_a_bag_that_gives_nothing_leaves_no_output_folder(tmp_path: Path, params: Path, capsys) -> None:
    # the imu on another clock, 10 s ahead: each of its messages is dropped, no force is ever due
    bag = drive_bag(tmp_path / "bag", 1.0, stamp_of=lambda role, k, t: t + 10.0 if role == "imu" else t)
    assert replay(bag, "--params", params, "--out", tmp_path / "out") == 2
    assert "no force output" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    (tmp_path / "mine").mkdir()
    assert replay(bag, "--params", params, "--out", tmp_path / "mine") == 2
    assert (tmp_path / "mine").is_dir()  # a folder that was there stays


def test_not_a_bag_is_one_line(tmp_path: Path, params: Path, capsys) -> None:
    assert replay(tmp_path / "nothing", "--params", params, "--out", tmp_path / "out") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no such bag" in err
    assert not (tmp_path / "out").exists()


def test_remapped_inputs(tmp_path: Path, params: Path, capsys) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0, topics={"joint_states": "/car/joint_states", "imu": "/car/imu"})
    assert replay(bag, "--params", params, "--out", tmp_path / "out") == 2
    assert "/joint_states, /imu" in capsys.readouterr().err
    args = ("--topic", "joint_states=/car/joint_states", "--topic", "imu=car/imu")
    assert replay(bag, "--params", params, "--out", tmp_path / "out", *args) == 0


def test_several_bags_in_parallel_with_a_table(tmp_path: Path, params: Path, capsys) -> None:
    good = [drive_bag(tmp_path / name, 1.0, truth_mu=0.7) for name in ("a", "b")]
    bad = tmp_path / "c"
    bad.mkdir()
    out = tmp_path / "out"
    assert replay(*good, bad, "--params", params, "--out", out, "--jobs", "2") == 1  # one bag failed
    captured = capsys.readouterr()
    assert "c: not a rosbag2 folder" in captured.err
    rows = read_csv(out / "summary.csv")
    assert [r["status"] for r in rows] == ["complete", "complete", "failed"]
    assert rows[0]["out"] == str(out / "a") and rows[2]["out"] == ""  # a failed bag has no output folder
    assert rows[0]["rmse_mu_x"] and float(rows[0]["mu_x"]) > 0
    for name in ("a", "b"):
        assert sorted(p.name for p in (out / name).iterdir()) == sorted(OUTPUTS)
    assert "rmse_mu_x" in captured.out
    assert replay(bad, tmp_path / "missing", "--params", params, "--out", out, "--jobs", "2") == 2


def test_friction_csv_columns(tmp_path: Path, params: Path) -> None:
    bag = drive_bag(tmp_path / "bag", 1.0)
    assert replay(bag, "--params", params, "--out", tmp_path / "out") == 0
    rows = read_csv(tmp_path / "out" / "friction.csv")
    assert list(rows[0]) == ["time", "mu_x", "mu_y", "std_mu_x", "std_mu_y", "excitation_x", "excitation_y",
                             "updated", "frozen", "regime_x", "regime_y", "lower_bound_x", "lower_bound_y"]  # fmt: skip
    numbers = {k: v for k, v in rows[-1].items() if not k.startswith("regime")}
    assert np.isfinite([float(v) for v in numbers.values()]).all()
    regimes = {r.value for r in Regime}
    assert all(row["regime_x"] in regimes and row["regime_y"] in regimes for row in rows)
    assert all(float(row["lower_bound_x"]) == 0.0 for row in rows)  # the bound is off by default


def test_friction_csv_says_when_the_estimate_sits_at_the_demonstrated_friction(tmp_path: Path) -> None:
    golden = Path(__file__).parent / "data" / "golden"
    params = tmp_path / "params.yaml"
    values = read_params_file(golden / "params.yaml")
    write_params_file(params, {**values, "estimator.demonstrated_friction_memory": 1.5})
    assert replay(golden / "mu_step_8s_seed3", "--params", params, "--out", tmp_path / "out") == 0
    rows = read_csv(tmp_path / "out" / "friction.csv")
    bound_x = np.array([float(row["lower_bound_x"]) for row in rows])
    mu_x = np.array([float(row["mu_x"]) for row in rows])
    assert bound_x.max() > 0.3  # the brake pulses of the drive demonstrate friction
    assert np.all(mu_x >= bound_x - 1e-12)
    at_bound = [row["regime_x"] == "at_lower_bound" for row in rows]
    assert all(abs(m - b) < 1e-9 for m, b, at in zip(mu_x, bound_x, at_bound, strict=True) if at)
