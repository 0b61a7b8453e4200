"""The IMU's frame, gravity and timing: a turned or tilted IMU gives what an aligned one does; a wrong frame is seen."""

import math
from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.pipeline.diagnostics import diagnostic_statuses
from tire_eucb.pipeline.gravity import ABSENT, NO_Z, PRESENT, TURNED, Gravity, GravitySettings
from tire_eucb.pipeline.imu_frame import ImuFrames, ImuMount, StaticTransform
from tire_eucb.pipeline.inputs import ImuInput, OdometryInput

from .test_pipeline import T0, make_pipeline, messages

G = 9.80665
YAW_90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""The rotation base_link -> imu_link of an IMU turned 90 degrees left about z: v_base = R v_imu."""


def pitch_matrix(theta):
    """R_y(theta) written out (v_base = R v_imu)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def seen_by(imu, rotation, frame_id, az=G):
    """What an IMU mounted at ``rotation`` (v_base = R v_imu) reports of a base-frame sample: R^T f, R^T w."""
    f = rotation.T @ np.array([imu.ax, imu.ay, az])
    w = rotation.T @ np.array([0.0, 0.0, imu.yaw_rate])
    return ImuInput(imu.stamp, f[0], f[1], w[2], f[2], w[0], w[1], frame_id)


def run(pipeline, imu_of, seconds=2.0):
    """The weaving manoeuvre through ``pipeline``, its IMU samples changed by ``imu_of``: forces and estimates."""
    forces, estimates = [], []
    for k in range(round(seconds / 0.01)):
        odom, imu, js = messages(T0 + 0.01 * k)
        for msg in (odom, imu_of(imu), js):
            result = pipeline.process(msg)
            if result.forces is not None:
                forces.append(np.concatenate([result.forces.fx, result.forces.fy, result.forces.fz]))
            if result.estimate is not None:
                estimates.append(np.concatenate([result.estimate.mu, result.estimate.std]))
    return np.array(forces), np.array(estimates)


def test_an_imu_turned_90_degrees_with_its_mount_rotation_gives_the_aligned_estimates():
    aligned = run(make_pipeline(), lambda imu: seen_by(imu, np.eye(3), "base_link"))
    mounted = make_pipeline(**{"imu.mount_yaw": math.pi / 2})
    turned = run(mounted, lambda imu: seen_by(imu, YAW_90, "imu_link"))
    unrotated = run(make_pipeline(), lambda imu: seen_by(imu, YAW_90, "imu_link"))
    assert len(aligned[1]) == 200
    np.testing.assert_allclose(turned[0], aligned[0], rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(turned[1], aligned[1], rtol=1e-9, atol=1e-9)
    assert np.max(np.abs(unrotated[0] - aligned[0])) > 100.0  # the test can fail: unrotated, the loads are wrong
    assert mounted.imu_frames.unknown == {}


def test_a_static_transform_takes_precedence_over_the_mount_rotation_and_chains():
    p = make_pipeline(**{"imu.mount_yaw": 1.0})  # a wrong parameter: the transforms must win
    q_chassis = (0.0, 0.0, math.sin(math.pi / 8), math.cos(math.pi / 8))  # 45 degrees about z, twice
    p.add_static_transform(StaticTransform("base_link", "chassis", q_chassis))
    p.add_static_transform(StaticTransform("chassis", "imu_link", q_chassis))
    base = ImuInput(T0, 1.5, -0.5, 0.2, G)
    sample, _ = p.imu_frames.to_base(seen_by(base, YAW_90, "imu_link"))
    assert (sample.ax, sample.ay, sample.az, sample.yaw_rate) == pytest.approx((1.5, -0.5, G, 0.2), abs=1e-12)
    assert p.imu_frames.source == "/tf_static base_link -> chassis -> imu_link"


def test_a_4_degree_mount_pitch_with_gravity_rotated_back_gives_a_x():
    theta = math.radians(4.0)
    truth = ImuInput(T0, 1.2, 0.3, 0.05, G)
    reading = seen_by(truth, pitch_matrix(theta), "imu_link")
    assert abs(reading.ax - truth.ax) > 0.6  # what the tilt does: g sin(4 deg) = 0.68 m/s^2
    mount = ImuMount("base_link", "imu_link", roll=0.0, pitch=theta, yaw=0.0)
    sample, warning = ImuFrames(mount, {}).to_base(reading)
    assert warning is None
    assert abs(sample.ax - truth.ax) < 0.05 and abs(sample.ay - truth.ay) < 0.05
    assert sample.az == pytest.approx(G, abs=1e-9) and sample.frame_id == "base_link"


def _straight_drive(gravity, tilt, seconds, grade=0.0):
    """A straight drive at 20 m/s: IMU at 100 Hz (tilted by ``tilt``, gravity on a grade), odometry at 20 Hz."""
    rotation = pitch_matrix(tilt)
    for k in range(round(seconds * 100)):
        t = T0 + 0.01 * k
        f_road = np.array([G * math.sin(grade), 0.0, G * math.cos(grade)])  # steady: the tyres hold the grade
        f = rotation.T @ f_road
        gravity.take(ImuInput(t, f[0], f[1], 0.0, f[2], frame_id="base_link"))
        if k % 5 == 0:
            gravity.odometry(OdometryInput(t, 20.0, 0.0, 0.0))


def test_the_residual_mount_pitch_is_estimated_from_straight_steady_driving():
    theta = math.radians(4.0)
    gravity = Gravity(GravitySettings(grade_time=2.0, level_time=20.0))
    _straight_drive(gravity, theta, 25.0)
    assert gravity.verdict == PRESENT and gravity.tilt is not None
    assert gravity.tilt[1] == pytest.approx(theta, abs=1e-3)
    truth = ImuInput(T0 + 25.0, 1.2, 0.0, 0.0, G)
    levelled, _ = gravity.take(seen_by(truth, pitch_matrix(theta), "base_link"))
    assert abs(levelled.ax - truth.ax) < 0.05
    off = Gravity(GravitySettings(grade_time=2.0, level_time=0.0))  # the default: not estimated
    _straight_drive(off, theta, 25.0)
    assert off.tilt is None


def test_the_kinematic_acceleration_on_a_grade_takes_gravity_out():
    grade = math.atan(0.04)  # 4 %, uphill at constant speed: f_x = g sin(theta), a_x = 0
    gravity = Gravity(GravitySettings(grade_time=2.0, level_time=0.0))
    _straight_drive(gravity, 0.0, 10.0, grade)
    sample = ImuInput(T0 + 10.0, G * math.sin(grade), 0.0, 0.0, G * math.cos(grade), frame_id="base_link")
    assert sample.ax == pytest.approx(0.39, abs=0.01)  # the error the specific force would leave
    assert abs(gravity.kinematic(sample, np.eye(3))[0]) < 0.02
    # with the IMU's orientation: gravity rotated by it, at once
    q = (0.0, -math.sin(grade / 2), 0.0, math.cos(grade / 2))  # nose up: a negative rotation about y (REP-103)
    oriented = Gravity(GravitySettings(grade_time=0.0, level_time=0.0))
    _straight_drive(oriented, 0.0, 2.0, grade)
    assert abs(oriented.kinematic(replace(sample, orientation=q), np.eye(3))[0]) < 1e-9
    assert oriented.kinematic(sample, np.eye(3))[0] == sample.ax  # neither: the specific force as it is


@pytest.mark.parametrize(
    ("az", "ax", "verdict"),
    [(0.0, 0.5, ABSENT), (math.nan, 0.5, NO_Z), (G, 0.5, PRESENT), (0.0, G, TURNED), (-G, 0.0, TURNED)],
)
def test_gravity_is_judged_from_the_mean_specific_force(az, ax, verdict):
    gravity = Gravity(GravitySettings(grade_time=2.0, level_time=0.0))
    warnings = [gravity.take(ImuInput(T0 + 0.01 * k, ax, 0.0, 0.0, az))[1] for k in range(200)]
    assert gravity.verdict == verdict
    assert len([w for w in warnings if w is not None]) == 1  # said once


def test_without_gravity_the_kinematic_acceleration_is_the_specific_force_as_before():
    gravity = Gravity(GravitySettings(grade_time=2.0, level_time=0.0))
    for k in range(300):  # the old simulator: a_z = 0
        gravity.take(ImuInput(T0 + 0.01 * k, 0.7, -0.2, 0.0, 0.0))
        if k % 5 == 0:
            gravity.odometry(OdometryInput(T0 + 0.01 * k, 20.0, 0.0, 0.0))  # dv/dt = 0: a grade estimate would move
    assert gravity.verdict == ABSENT
    sample = ImuInput(T0 + 5.0, 0.7, -0.2, 0.0, 0.0)
    assert gravity.kinematic(sample, np.eye(3)) == (0.7, -0.2)


def test_a_wrong_frame_id_is_counted_named_and_warned_in_the_diagnostics():
    p = make_pipeline()
    warnings = []
    for k in range(50):
        odom, imu, js = messages(T0 + 0.01 * k)
        p.process(odom)
        warnings.append(p.process(replace(imu, frame_id="imu_wrong" if k >= 20 else "")).warnings)
        p.process(js)
    assert p.imu_frames.unknown == {"imu_wrong": 30}
    assert warnings[0] == (
        "imu: empty frame_id: base frame assumed",
        "imu: no linear_acceleration.z: the specific force taken as the kinematic acceleration",
    )
    assert warnings[1:20] == [()] * 19
    assert all(len(w) == 1 and "'imu_wrong'" in w[0] for w in warnings[20:])
    status = diagnostic_statuses(p.health(T0 + 0.5), p.config)[-1]
    assert status.name.endswith("imu frame") and status.level == 1 and "'imu_wrong'" in status.message
    assert ("unknown frame: imu_wrong", "30") in status.values
    assert p.forces_published == 50  # used unrotated, as before frames were read: no output lost


def test_irregular_can_timing_and_20_hz_odometry_withhold_nothing():
    rng = np.random.default_rng(4)
    stamps = []
    for role, rate, jitter in (("joint_states", 90.0, 0.002), ("odom", 20.0, 0.01), ("imu", 110.0, 0.001)):
        period = 1.0 / rate
        t = T0 + 0.05
        while t < T0 + 5.0:
            stamps.append((t + rng.uniform(-jitter, jitter), role))
            t += period * rng.uniform(0.8, 1.2)  # 75-112 Hz of wheel speeds, 17-25 Hz of odometry
    p = make_pipeline()
    for t, role in sorted(stamps):
        odom, imu, js = messages(t)
        p.process({"joint_states": js, "odom": odom, "imu": imu}[role])
    assert p.forces_published > 400 and not p.forces_withheld
    assert p.monitors["odom"].accepted > 90


def test_the_imu_value_at_the_wheel_stamp_is_the_latest_sample_at_or_before_it():
    def forces_at_second_stamp(late_sample):
        p = make_pipeline()
        odom, imu, js = messages(T0)
        for msg in (odom, imu, js):
            list(p.feed(msg, None))
        if late_sample is not None:  # stamped after the next wheel speeds, arriving before them
            assert list(p.feed(late_sample, None)) == []
        fed = list(p.feed(replace(js, stamp=T0 + 0.01), None))
        return next(f.result.forces for f in fed if f.role == "joint_states")

    without = forces_at_second_stamp(None)
    with_late = forces_at_second_stamp(ImuInput(T0 + 0.015, 5.0, 1.0, 0.3))
    np.testing.assert_array_equal(with_late.fx, without.fx)
    np.testing.assert_array_equal(with_late.fz, without.fz)
    moved = forces_at_second_stamp(ImuInput(T0 + 0.005, 5.0, 1.0, 0.3))  # the test can fail: one before counts
    assert not np.array_equal(moved.fz, without.fz)


def test_a_zero_filled_orientation_is_not_used_and_costs_no_message():
    p = make_pipeline()
    results = [
        p.process(ImuInput(T0 + 0.01 * k, 0.3, 0.1, 0.0, G, orientation=(0.0, 0.0, 0.0, 0.0))) for k in range(200)
    ]
    assert all(r.dropped is None for r in results) and p.gravity.verdict == PRESENT
    sample = ImuInput(T0 + 2.0, 0.3, 0.1, 0.0, G, orientation=(0.0, 0.0, 0.0, 0.0))
    assert p.gravity.kinematic(sample, np.eye(3)) == (0.3, 0.1)  # no rotation: the grade estimate (0 so far)
