"""Bad input messages are dropped and counted, the node keeps running; a stale input stops the forces."""

from __future__ import annotations

import math
import time

from .harness import STEER_JOINTS, WHEEL_JOINTS, WHEELS, Sample, Streamer, wait_until


def _bad_joint_states(t: float) -> dict[str, object]:
    """Bad joint_states messages stamped ``t``, by the kind of reason their drop is counted under."""
    nan = Sample(t).joint_state()
    nan.velocity[0] = math.nan
    inf = Sample(t).joint_state()
    inf.velocity[1] = math.inf
    missing = Sample(t).joint_state()
    missing.name = [*WHEEL_JOINTS[:3], *STEER_JOINTS]
    missing.velocity = [*list(missing.velocity)[:3], 0.0, 0.0]
    missing.position = [0.0, 0.0, 0.0, *list(missing.position)[4:]]
    short = Sample(t).joint_state()
    short.velocity = list(short.velocity)[:5]
    absurd = Sample(t).joint_state()
    absurd.velocity[2] = 1.0e4
    negative_absurd = Sample(t).joint_state()
    negative_absurd.position[4] = -3.0
    return {
        "non-finite wheel speed": nan,
        "non-finite wheel speed inf": inf,
        "wheel joints missing": missing,
        "velocity and name of different lengths": short,
        "implausible wheel speed": absurd,
        "implausible steer angle": negative_absurd,
    }


def _bad_motion(t: float) -> list[tuple[str, object]]:
    nan_odom = Sample(t, vx=math.nan).odometry()
    absurd_odom = Sample(t, vx=-1.0e4).odometry()
    inf_imu = Sample(t, ax=math.inf).imu()
    absurd_imu = Sample(t, ay=1.0e3).imu()
    return [("odom", nan_odom), ("odom", absurd_odom), ("imu", inf_imu), ("imu", absurd_imu)]


def _dropped(probe, topic: str) -> int:
    status = probe.status(f"input {topic}")
    return -1 if status is None else int(status.values["dropped"])


def test_bad_messages_are_dropped_counted_and_the_node_goes_on(start_node, probe):
    node = start_node({"qos.reliable": True, "qos.depth": 1000, "diagnostics.warn_throttle": 0.0})
    probe.wait_for_node()
    t = time.time()
    publishers = {"joint_states": probe.joint_states, "odom": probe.odom, "imu": probe.imu}
    bad_stamps = []
    probe.send(Sample(t))
    for kind in _bad_joint_states(t):
        t += 0.01
        probe.send(Sample(t), joint_states=False)
        time.sleep(0.02)
        bad = _bad_joint_states(t + 0.005)[kind]  # newer than the last good: dropped for its content alone
        bad_stamps.append(bad.header.stamp)
        probe.joint_states.publish(bad)
        time.sleep(0.02)
        probe.send(Sample(t + 0.007), odom=False, imu=False)  # the next good message
        wait_until(lambda t=t: probe.has_force_at(t + 0.007), 5.0, f"the force of the good message after {kind!r}")
    # out of order: older than the last accepted wheel speeds (by less than time_jump)
    late = Sample(t - 0.05).joint_state()
    bad_stamps.append(late.header.stamp)
    probe.joint_states.publish(late)
    for topic, msg in _bad_motion(t + 0.008):
        publishers[topic].publish(msg)
    time.sleep(0.02)
    probe.send(Sample(t + 0.01), odom=False, imu=False)  # odom and imu from t still fresh: forces
    wait_until(lambda: probe.has_force_at(t + 0.01), 5.0, "the force after bad odom and imu")
    assert node.alive
    for bad in bad_stamps:
        assert not any(m.header.stamp == bad for w in WHEELS for m in probe.forces[w])
    assert all(
        math.isfinite(v)
        for w in WHEELS
        for m in probe.forces[w]
        for v in (m.wrench.force.x, m.wrench.force.y, m.wrench.force.z)
    )
    js = probe.wait_status("input joint_states", lambda s: s.values["dropped"] == "7", 5.0, "7 joint_states drops")
    for kind in (
        "non-finite wheel speed",
        "wheel joints missing",
        "velocity and name of different lengths",
        "implausible wheel speed",
    ):
        assert any(key.startswith(f"dropped: {kind}") for key in js.values), (kind, js.values)
    assert any(key.startswith("dropped: out-of-order stamp") for key in js.values), js.values
    assert any(key.startswith("dropped: implausible steer angle") for key in js.values), js.values
    probe.wait_status("input odom", lambda s: s.values["dropped"] == "2", 5.0, "2 odom drops")
    probe.wait_status("input imu", lambda s: s.values["dropped"] == "2", 5.0, "2 imu drops")
    assert "dropped: non-finite wheel speed" in node.log()


def test_a_stale_input_stops_the_forces_and_they_recover(start_node, probe):
    node = start_node()  # default sensor-data QoS (best effort), odom timeout 0.2 s
    probe.wait_for_node()
    with Streamer(probe) as stream:
        probe.wait_status("input odom", lambda s: s.level == "OK", 5.0, "odom OK")
        probe.wait_status("tire forces", lambda s: s.level == "OK", 5.0, "forces OK")
        stream.odom = False
        stopped = time.time()
        odom = probe.wait_status("input odom", lambda s: s.level == "STALE", 5.0, "odom STALE")
        assert float(odom.values["age [s]"]) > 0.2
        forces = probe.wait_status("tire forces", lambda s: s.level == "ERROR", 5.0, "forces ERROR")
        assert "odom" in forces.message
        time.sleep(0.3)
        late = [t for t in probe.force_stamps("rr") if t > stopped + 0.25]
        assert late == [], f"{len(late)} forces published with odom stale"
        assert probe.status("input imu").level == "OK"
        stream.odom = True
        resumed = time.time()
        wait_until(lambda: any(t > resumed for t in probe.force_stamps("rr")), 5.0, "forces after odom resumed")
        probe.wait_status("input odom", lambda s: s.level == "OK", 5.0, "odom OK again")
        probe.wait_status("tire forces", lambda s: s.level == "OK", 5.0, "forces OK again")
        withheld = probe.status("tire forces").values
        assert int(withheld.get("withheld: odom stale", "0")) > 10, withheld
    assert node.alive
