"""The real-car sensor model: the statistics of its messages against its settings."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput
from tire_eucb.simulation.driver import speed_hold
from tire_eucb.simulation.imu_model import AttitudeRecord
from tire_eucb.simulation.real_car_sensors import (
    REALISTIC_SENSORS,
    can_wheel_messages,
    draw_errors,
    imu_messages,
    ins_odometry_messages,
    sample_real_car,
)
from tire_eucb.simulation.run import default_tire, simulate
from tire_eucb.simulation.scenarios import Scenario
from tire_eucb.simulation.sensors import MotionRecord, SensorSettings
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.vehicle.parameters import GRAVITY

DT = 1e-3
QUIET = replace(REALISTIC_SENSORS, accel_bias_std=0.0, gyro_bias_std=0.0)


def _record(n: int, vx: float = 0.0, yaw_rate: float = 0.0) -> tuple[MotionRecord, AttitudeRecord]:
    zeros = np.zeros(n)
    omega = np.full((n, 4), vx / 0.31)
    angle = omega * np.arange(n)[:, None] * DT
    record = MotionRecord(DT, np.full(n, vx), zeros, np.full(n, yaw_rate), zeros, zeros, zeros, omega, angle)
    attitude = AttitudeRecord(np.full(n, GRAVITY), zeros, zeros, zeros, zeros, yaw_rate * np.arange(n) * DT)
    return record, attitude


def _imu(settings, n=60_001, seed=0, **motion):
    record, attitude = _record(n, **motion)
    rng = np.random.default_rng(seed)
    errors = draw_errors(settings, rng)
    messages = imu_messages(record, attitude, settings, errors, rng, 0.0)
    return errors, np.array([(m.ax, m.ay, m.az) for m in messages]), messages


def test_imu_at_rest_reads_g_and_its_mean_gives_the_mount_roll_and_pitch():
    """REP-145: +g along the up axis at rest; in imu_link that is R_mount^T (0, 0, g), whose direction is the
    mount's roll and pitch (accelerometer levelling, Groves 2013 ch. 5; the yaw is not in gravity)."""
    _, force, messages = _imu(QUIET)
    mean = force.mean(axis=0)
    assert np.linalg.norm(mean) == pytest.approx(GRAVITY, abs=0.01)
    roll = math.atan2(mean[1], mean[2])
    pitch = math.atan2(-mean[0], math.hypot(mean[1], mean[2]))
    assert math.degrees(roll) == pytest.approx(1.5, abs=0.05)
    assert math.degrees(pitch) == pytest.approx(3.0, abs=0.05)
    assert {m.frame_id for m in messages} == {"imu_link"}
    assert all(m.orientation is None for m in messages)


def test_imu_vibration_has_the_set_level_and_is_band_limited():
    _, force, _ = _imu(QUIET)
    residual = force - force.mean(axis=0)
    level = math.hypot(QUIET.vibration_std, QUIET.accel_std)
    np.testing.assert_allclose(residual.std(axis=0), level, rtol=0.05)
    power = np.abs(np.fft.rfft(residual[:, 0])) ** 2
    frequency = np.fft.rfftfreq(residual.shape[0], 1.0 / QUIET.imu_rate)
    band = (frequency >= 5.0) & (frequency <= 25.0)
    assert power[band].sum() / power.sum() > 0.9  # white noise would put 40 % there


def test_imu_biases_are_drawn_at_the_set_level():
    draws = np.array([draw_errors(REALISTIC_SENSORS, np.random.default_rng(s)).accel_bias for s in range(400)])
    assert draws.std() == pytest.approx(REALISTIC_SENSORS.accel_bias_std, rel=0.1)


def test_gyro_reads_the_yaw_rate_through_the_mount():
    settings = replace(QUIET, gyro_std=0.0)
    record, attitude = _record(20_001, vx=20.0, yaw_rate=0.3)
    rng = np.random.default_rng(1)
    errors = draw_errors(settings, rng)
    messages = imu_messages(record, attitude, settings, errors, rng, 0.0)
    rates = np.array([(m.roll_rate, m.pitch_rate, m.yaw_rate) for m in messages])
    expected = Rotation.from_euler("ZYX", [2.0, 3.0, 1.5], degrees=True).inv().apply([0.0, 0.0, 0.3])
    np.testing.assert_allclose(rates, np.tile(expected, (rates.shape[0], 1)), atol=1e-9)


def test_rolling_radius_errors_are_per_axle_and_per_wheel():
    draws = np.array([draw_errors(REALISTIC_SENSORS, np.random.default_rng(s)).radius_scale for s in range(400)])
    error = draws - 1.0
    total = math.hypot(REALISTIC_SENSORS.radius_axle_std, REALISTIC_SENSORS.radius_wheel_std)
    assert error.std() == pytest.approx(total, rel=0.1)
    assert np.corrcoef(error[:, 0], error[:, 1])[0, 1] > 0.8  # the front pair shares its axle's error
    assert abs(np.corrcoef(error[:, 0], error[:, 2])[0, 1]) < 0.2


def test_can_wheel_speeds_are_irregular_at_80_to_100_hz_quantised_and_offset_in_steer():
    record, _ = _record(60_001, vx=25.0)
    settings = REALISTIC_SENSORS
    rng = np.random.default_rng(2)
    errors = draw_errors(settings, rng)
    messages = can_wheel_messages(record, settings, errors, rng, 0.0)
    stamps = np.array([m.stamp for m in messages])
    intervals = np.diff(stamps)
    assert 80.0 <= 1.0 / intervals.mean() <= 100.0
    assert 80.0 <= 1.0 / np.median(intervals) <= 100.0
    assert intervals.std() > 0.001  # jittered, not a clock
    assert intervals.min() >= 0.25e-3 - 1e-12  # in order, one frame time apart at least
    lost = np.sum(intervals > 1.5 * settings.wheel_period) / len(messages)
    assert lost == pytest.approx(settings.wheel_drop_probability, abs=0.005)
    speeds = np.array([m.velocities[:4] for m in messages])
    quanta = speeds / settings.wheel_speed_resolution
    np.testing.assert_allclose(quanta, np.round(quanta), atol=1e-6)
    assert speeds.std(axis=0) == pytest.approx([settings.wheel_speed_std] * 4, rel=0.1)
    steer = np.array([m.positions[4:] for m in messages])
    assert steer.mean() == pytest.approx(math.radians(0.4), abs=2e-5)
    assert errors.steer_offset == pytest.approx(math.radians(0.4))


def test_odometry_comes_at_20_hz_with_jittered_stamps_and_a_slow_wander():
    """Ten runs of 300 s (430 correlation times): the wander's std within 10 %, its lag-tau correlation e^-1."""
    record, _ = _record(300_001, vx=25.0)
    settings = REALISTIC_SENSORS
    runs = [ins_odometry_messages(record, settings, np.random.default_rng(seed), 0.0) for seed in range(10)]
    intervals = np.diff([m.stamp for m in runs[0]])
    assert intervals.mean() == pytest.approx(0.05, abs=1e-4)
    assert intervals.std() == pytest.approx(math.sqrt(2.0) * settings.odom_jitter_std, rel=0.15)
    error = np.array([[m.vx for m in messages] for messages in runs]) - 25.0
    lag = round(settings.velocity_correlation * settings.odom_rate)
    expected = math.hypot(settings.velocity_std, settings.velocity_white_std)
    assert error.std() == pytest.approx(expected, rel=0.1)
    correlation = np.sum(error[:, :-lag] * error[:, lag:]) / np.sum(error[:, :-lag] ** 2)  # zero-mean process
    white_share = settings.velocity_std**2 / expected**2
    assert correlation == pytest.approx(white_share * math.exp(-1.0), abs=0.1)


def test_the_same_seed_gives_the_same_messages():
    record, attitude = _record(5_001, vx=20.0)

    def run(seed):
        rng = np.random.default_rng(seed)
        return sample_real_car(record, attitude, REALISTIC_SENSORS, draw_errors(REALISTIC_SENSORS, rng), rng, 0.0)

    a, b, c = run(4), run(4), run(5)
    assert a == b and a != c
    kinds = {type(m) for m in a}
    assert kinds == {ImuInput, JointStateInput, OdometryInput}
    assert [m.stamp for m in a] == sorted(m.stamp for m in a)


def test_the_true_tyre_is_softer_by_the_set_scale_with_the_same_peak():
    mf = default_tire()
    soft = TruthTire(mf, REALISTIC_SENSORS.truth_stiffness_scale)
    stiff = TruthTire(mf)
    fz, one = np.full(4, 4000.0), np.ones(4)
    kappa = np.array([0.001, 0.002, 0.1, 0.12])
    f_soft, _ = soft.forces(kappa, np.zeros(4), fz, np.full(4, 20.0), one, one)
    f_stiff, _ = stiff.forces(kappa, np.zeros(4), fz, np.full(4, 20.0), one, one)
    slopes = (f_soft[1] - f_soft[0]) / (f_stiff[1] - f_stiff[0])
    assert slopes == pytest.approx(1.0 / 1.3, rel=0.02)
    assert max(f_soft[2:]) == pytest.approx(max(f_stiff[2:]), rel=0.03)  # the peak (friction) stays


def _straight_run(sensors):
    scenario = Scenario(
        name="straight",
        description="",
        duration=5.0,
        initial_speed=20.0,
        path=lambda x: 0.0,
        acceleration=speed_hold(lambda t: 20.0),
        friction=lambda t: np.full(4, 0.9),
    )
    result = simulate(scenario, 3, sensors=sensors)  # seed 3: radius errors of -2.7 .. +2.2 %
    wheels = [m for m in result.samples if isinstance(m, JointStateInput) and m.stamp - result.epoch > 2.0]
    speed = np.mean(result.truth.vx[result.truth.t > 2.0])
    return result, np.mean([m.velocities[:4] for m in wheels], axis=0) / speed


def test_in_free_rolling_the_wheel_speeds_differ_by_the_drawn_radius_errors():
    """Same straight run, ideal and realistic: the ratio of the mean spin speeds per speed is 1 / radius scale,
    up to the slip difference of the softer true tyre: its free-rolling slip (the Magic Formula's shifts over
    a 1.3 times smaller stiffness) moves by 0.06 %, and the front wheels' drive slip by 0.1 % more."""
    _, ideal_speed = _straight_run(SensorSettings())
    real, real_speed = _straight_run(REALISTIC_SENSORS)
    ratio = real_speed / ideal_speed  # spin speed per speed
    scale = real.errors.radius_scale
    assert np.abs(scale - 1.0).min() > 0.015  # the seed draws errors far larger than the tolerance
    np.testing.assert_allclose(ratio[2:], 1.0 / scale[2:], atol=1e-3)
    np.testing.assert_allclose(ratio[:2], 1.0 / scale[:2], atol=2e-3)
