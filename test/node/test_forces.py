"""The node publishes what the pipeline computes, stamped with the input's stamp (real DDS, two processes)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

from tire_eucb.estimation.settings import CALIBRATION_FLAGS
from tire_eucb.package_files import shipped_file
from tire_eucb.pipeline.config import DEFAULT_TIRE, pipeline_config
from tire_eucb.pipeline.parameters import read_params_file
from tire_eucb.pipeline.pipeline import Pipeline

from .harness import WHEELS, Sample, seconds, stamp, varied, wait_until


def segment_motion(sample: Sample, segment: int) -> Sample:
    """Odom and imu values of one segment (they change between segments)."""
    return replace(
        sample,
        vx=20.0 + 0.3 * segment,
        vy=0.2 * math.cos(segment),
        yaw_rate=0.1 + 0.01 * math.sin(segment),
        ax=0.4 * math.cos(0.5 * segment),
        ay=2.0 + 0.3 * math.sin(segment),
    )


def test_forces_and_friction_equal_the_pipelines(start_node, probe, tmp_path):
    tire = tmp_path / "tire.yaml"  # the default tyre with a half contact length: torque.z carries M_z
    tire.write_text(shipped_file(DEFAULT_TIRE).read_text() + "\na: 0.11\n")
    # no calibration states: a restart keeps the calibration learned before it as its prior, which a new
    # pipeline has not learned; the rest of the defaults (issue 18's friction rules, the yaw channel) act
    no_calibration = {f"estimator.{flag}": False for flag in CALIBRATION_FLAGS}
    node = start_node({"qos.reliable": True, "qos.depth": 1000, "tire_file": str(tire), **no_calibration})
    probe.wait_for_node(warm_up_stamp=5000.0)  # then the stamps jump back: the node resets, as a new pipeline
    pipeline = Pipeline(pipeline_config(read_params_file(node.params)))
    expected, estimates = {}, {}
    k = 0
    for segment in range(20):
        # odom and imu first, then a pause, and the next segment only once the node has answered the
        # last wheel speeds: the node has each input before the wheel speeds that use it, whatever
        # order its executor takes ready subscriptions in and however busy the machine is
        base = 1000.0 + 0.1 * segment
        first = segment_motion(varied(base, k), segment)
        odom, imu, _ = first.pipeline_inputs()
        pipeline.process(odom)
        pipeline.process(imu)
        probe.send(first, joint_states=False)
        time.sleep(0.03)
        for i in range(10):
            sample = segment_motion(varied(base + 0.01 * i, k), segment)
            result = pipeline.process(sample.pipeline_inputs()[2])
            key = stamp(sample.t)
            if result.forces is not None:
                expected[(key.sec, key.nanosec)] = result.forces
            if result.estimate is not None:
                estimates[(key.sec, key.nanosec)] = result.estimate
            probe.send(sample, odom=False, imu=False)
            k += 1
        wait_until(lambda t=sample.t: probe.has_force_at(t), 10.0, f"the forces of segment {segment}")
    assert len(expected) == 200
    wait_until(
        lambda: all(len(probe.forces[w]) >= len(expected) for w in WHEELS) and len(probe.friction) >= len(estimates),
        10.0,
        f"{len(expected)} forces and {len(estimates)} friction estimates",
        lambda: (
            f"got {[len(probe.forces[w]) for w in WHEELS]} forces, {len(probe.friction)} estimates; "
            f"node log:\n{node.log()}"
        ),
    )
    assert node.alive
    for i, wheel in enumerate(WHEELS):
        assert len(probe.forces[wheel]) == len(expected)
        for msg in probe.forces[wheel]:
            want = expected[(msg.header.stamp.sec, msg.header.stamp.nanosec)]
            assert msg.header.frame_id == f"wheel_{wheel}"
            got = (msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z)
            for g, w in zip(got, (want.fx[i], want.fy[i], want.fz[i]), strict=True):
                assert math.isclose(g, w, rel_tol=1e-9, abs_tol=1e-9), (wheel, seconds(msg.header.stamp), got)
            assert msg.wrench.torque.x == msg.wrench.torque.y == 0.0
            assert math.isclose(msg.wrench.torque.z, want.mz[i], rel_tol=1e-9, abs_tol=1e-9), (wheel, msg.wrench)
    assert max(abs(float(f.mz[i])) for f in expected.values() for i in range(4)) > 1.0  # side slip: a moment
    assert len(probe.friction) == len(estimates) > 10
    for msg in probe.friction:
        want = estimates[(msg.header.stamp.sec, msg.header.stamp.nanosec)]
        assert math.isclose(msg.vector.x, want.mu_x, rel_tol=1e-9)
        assert math.isclose(msg.vector.y, want.mu_y, rel_tol=1e-9)
        assert msg.header.frame_id == "base_link"
