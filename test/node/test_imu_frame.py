"""The node over real DDS: an IMU frame_id that nothing covers is counted, named and warned; no tf2_msgs is said."""

from __future__ import annotations

import importlib.util
import time

from .harness import Sample, wait_until


def test_a_wrong_imu_frame_is_named_in_the_diagnostics_and_the_log(start_node, probe):
    node = start_node({"qos.reliable": True, "qos.depth": 1000})
    probe.wait_for_node()
    t = time.time()
    for k in range(100):
        sample = Sample(t + 0.01 * k)
        imu = sample.imu()
        imu.header.frame_id = "imu_wrong"
        imu.linear_acceleration.z = 9.81
        probe.odom.publish(sample.odometry())
        probe.imu.publish(imu)
        probe.joint_states.publish(sample.joint_state())
        time.sleep(0.005)
    status = probe.wait_status(
        "imu frame",
        lambda s: s.level == "WARN" and int(s.values.get("unknown frame: imu_wrong", "0")) >= 50,
        10.0,
        "the unknown frame in /diagnostics",
    )
    assert "'imu_wrong' unknown" in status.message and status.values["frame_id"] == "imu_wrong"
    wait_until(lambda: probe.has_force_at(t + 0.99), 5.0, "the forces go on (the samples used unrotated)")
    log = node.log()
    assert "frame_id 'imu_wrong' is neither 'base_link'" in log
    if importlib.util.find_spec("tf2_msgs") is None:
        assert status.values["tf_static"].startswith("not read: tf2_msgs is not importable")
        assert log.count("tf2_msgs is not importable") == 1
