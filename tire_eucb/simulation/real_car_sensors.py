"""A real car's sensors and what its files get wrong: ``tire-eucb simulate --sensors realistic``.

The ideal sensors (:mod:`.sensors`) are those of a test vehicle with exact timing and a
tyre file made from the tyre itself. A production car differs in ways a friction estimator
must survive; :data:`REALISTIC_SENSORS` sets each to a level measured on real cars or given
by the literature (its fields say which; doc/simulation_realism.md gathers them):

- **rolling radii**: each wheel's true effective radius is its vehicle file's times
  ``1 + e``, ``e`` = an axle's N(0, 1 %) (wear, load, tyre make) plus the wheel's N(0, 0.3 %)
  (pressure); the plant rolls on the true radii (:class:`.vehicle_dynamics.Plant`), the
  estimator's file keeps the nominal ones;
- **tyre stiffness**: the true tyre's slip stiffnesses are the file's times
  :attr:`RealCarSensors.truth_stiffness_scale` (LKX, LKY, :mod:`.truth_tire`); the estimator's
  EUCB tyre is identified from the unscaled file, as a user would identify it from the tyre's
  published ``.tir``;
- **wheel speeds on CAN** (:func:`can_wheel_messages`): measured every ``wheel_period`` by the
  ABS unit, stamped on reception (latency plus jitter, now and then a late frame, some frames
  lost), white noise, then quantised to the bus resolution; the road-wheel angle in the same
  message, with a constant offset;
- **IMU** (:mod:`.imu_model`): specific force with gravity in ``imu_link``, turned by a mount
  rotation and by the body's pitch and roll, with biases, white noise and band-limited
  vibration; a three-axis gyro;
- **odometry** (GNSS/INS) at 20 Hz (:func:`ins_odometry_messages`): a slow Gauss-Markov wander
  plus white noise, stamps jittered.

All draws come from the run's seeded generator: first the constant errors
(:func:`draw_errors`), then the noise of each sensor in turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput, PipelineInput
from tire_eucb.simulation.imu_model import (
    IMU_FRAME,
    AttitudeRecord,
    euler_rotation,
    gyro_rates,
    imu_in_level,
    specific_force_in_imu,
    vibration,
)
from tire_eucb.simulation.sensors import (
    ORDER,
    STEER_JOINTS,
    WHEEL_JOINTS,
    MotionRecord,
    gauss_markov,
    period_mean,
    tick_indices,
)
from tire_eucb.vehicle.wheels import N_WHEELS

FloatArray = NDArray[np.float64]

DEG = math.pi / 180.0
"""One degree [rad]."""

CAN_SPEED_RESOLUTION = 0.03125 / 3.6
"""1/32 km/h in m/s: the wheel-speed signal resolution of production ABS units on CAN (the
``WHL_SPD11`` signals of Hyundai/Kia, scale 0.03125 km/h, in the openpilot DBC files; other makes
use 0.01-0.05 km/h)."""

CAN_FRAME_TIME = 0.25e-3
"""Transmission time of one 8-byte CAN frame at 500 kbit/s [s]: frames of one ID arrive in order, at
least this far apart."""

NOMINAL_RADIUS = 0.31
"""Rolling radius that turns :data:`CAN_SPEED_RESOLUTION` into spin speed [m] (the shipped car's)."""


@dataclass(frozen=True)
class RealCarSensors:
    """Levels of the real-car model (module docstring); every field has its source."""

    radius_axle_std: float = 0.01
    """Per-axle rolling-radius error [-]: CAN wheel speeds of real cars are off by about 1 %
    (issue 18; the effective radius moves 1-2 % with wear, load and make, Gillespie 1992 ch. 2)."""
    radius_wheel_std: float = 0.003
    """Per-wheel rolling-radius error on top of the axle's [-]: 0.2-0.3 bar of pressure difference
    moves a car tyre's effective radius by about 0.3 %."""
    truth_stiffness_scale: float = 1.0 / 1.3
    """True slip stiffnesses over the file's (LKX, LKY) [-]: the filter's tyre is 1.3 times as stiff
    as the truth (issue 18: "slip stiffness 30 % away"); the softer truth is the direction in which a
    filter's force over-prediction reads as low friction, the false alarm."""
    wheel_period: float = 0.012
    """Measurement period of the wheel speeds [s]: 83.3 Hz, within the 80-100 Hz of ABS units on CAN."""
    wheel_latency: float = 0.003
    """Mean delay from measurement to the logger's stamp [s] (bus, gateway)."""
    wheel_jitter_std: float = 0.001
    """Standard deviation of that delay [s] (the stamp is never before the measurement)."""
    wheel_late_probability: float = 0.02
    """Share of frames delayed further, by up to :attr:`wheel_late_delay` (bus arbitration) [-]."""
    wheel_late_delay: float = 0.008
    """Largest extra delay of a late frame [s], uniform."""
    wheel_drop_probability: float = 0.01
    """Share of frames lost [-]."""
    wheel_speed_std: float = 0.12
    """White noise of the spin speeds [rad/s]: 2.4 times the ideal 0.05 (real wheel speeds carry 2-3
    times it, issue 18)."""
    wheel_speed_resolution: float = CAN_SPEED_RESOLUTION / NOMINAL_RADIUS
    """Quantum of the spin speeds [rad/s]: 1/32 km/h at 0.31 m, 0.028 rad/s."""
    steer_offset: float = 0.4 * DEG
    """Constant error of the measured road-wheel angle [rad]: 0.4 deg, a steering-angle sensor's
    zero or a wheel alignment off by 0.3-0.5 deg."""
    steer_std: float = 5e-4
    """White noise of the road-wheel angle [rad] (as the ideal sensor)."""
    imu_rate: float = 100.0
    """IMU rate [Hz]; its stamps are its own clock's, regular."""
    mount_rpy: tuple[float, float, float] = (1.5 * DEG, 3.0 * DEG, 2.0 * DEG)
    """Mount rotation base_link -> imu_link, roll, pitch, yaw [rad]: a dashcam- or aftermarket-grade
    IMU is fixed within a few degrees of the body axes."""
    accel_std: float = 0.05
    """White noise of the accelerometer [m/s^2] (as the ideal sensor)."""
    vibration_std: float = 0.9
    """Band-limited vibration of the accelerometer, each axis [m/s^2]: issue 18 measured 0.56-0.9."""
    vibration_band: tuple[float, float] = (8.0, 20.0)
    """Band of the vibration [Hz]: around the wheel-hop mode, 10-15 Hz (Gillespie 1992 ch. 5)."""
    accel_bias_std: float = 0.1
    """Accelerometer bias, each axis [m/s^2]: about 10 mg, automotive-grade MEMS (Groves 2013 table 4.1)."""
    gyro_std: float = 0.005
    """White noise of the gyro, each axis [rad/s] (MEMS at 100 Hz with vibration)."""
    gyro_bias_std: float = 0.003
    """Gyro bias, each axis [rad/s]: 0.17 deg/s, automotive-grade MEMS (Groves 2013 table 4.1: > 100 deg/h)."""
    imu_orientation: bool = False
    """Whether the IMU gives its orientation (an INS does, a plain IMU does not: REP-145 ``-1``)."""
    odom_rate: float = 20.0
    """Rate of the GNSS/INS velocity [Hz]."""
    odom_jitter_std: float = 0.001
    """Standard deviation of the odometry's stamp error [s]."""
    velocity_std: float = 0.05
    """Stationary standard deviation of the Gauss-Markov velocity wander, v_x and v_y [m/s]
    (a GNSS-aided INS's velocity error between fixes, Groves 2013 ch. 14)."""
    velocity_correlation: float = 7.0
    """Its correlation time [s] (Groves 2013 ch. 14: seconds to tens of seconds)."""
    velocity_white_std: float = 0.01
    """White part of the velocity error [m/s]."""
    odom_yaw_rate_std: float = 0.003
    """White noise of the odometry's yaw rate [rad/s]."""
    tf_static: bool = True
    """Whether the bag carries /tf_static base_link -> imu_link (False: the "mount unknown" case)."""


REALISTIC_SENSORS = RealCarSensors()
"""The real-car preset of ``tire-eucb simulate --sensors realistic``."""


@dataclass(frozen=True)
class RealCarErrors:
    """The constant errors of one run (:func:`draw_errors`): what a calibration should find."""

    radius_scale: FloatArray
    """True rolling radius over the vehicle file's, FL, FR, RL, RR [-]."""
    stiffness_scale: float
    """True slip stiffness over the file's, both directions [-]."""
    mount_rpy: tuple[float, float, float]
    """Mount rotation base_link -> imu_link, roll, pitch, yaw [rad]."""
    accel_bias: FloatArray
    """Accelerometer bias in imu_link, x, y, z [m/s^2]."""
    gyro_bias: FloatArray
    """Gyro bias in imu_link, x, y, z [rad/s]."""
    steer_offset: float
    """Constant error of the measured road-wheel angle [rad]."""

    @property
    def mount(self) -> Rotation:
        """The mount rotation, ``v_base = R v_imu``."""
        return euler_rotation(*self.mount_rpy)


def draw_errors(settings: RealCarSensors, rng: np.random.Generator) -> RealCarErrors:
    """The constant errors of a run, drawn from ``rng`` (module docstring)."""
    axle = rng.normal(0.0, settings.radius_axle_std, 2)
    wheel = rng.normal(0.0, settings.radius_wheel_std, N_WHEELS)
    return RealCarErrors(
        radius_scale=1.0 + axle[[0, 0, 1, 1]] + wheel,
        stiffness_scale=settings.truth_stiffness_scale,
        mount_rpy=settings.mount_rpy,
        accel_bias=rng.normal(0.0, settings.accel_bias_std, 3),
        gyro_bias=rng.normal(0.0, settings.gyro_bias_std, 3),
        steer_offset=settings.steer_offset,
    )


def quantise(values: FloatArray, quantum: float) -> FloatArray:
    """``values`` rounded to multiples of ``quantum`` (a bus signal's resolution)."""
    rounded: FloatArray = np.round(values / quantum) * quantum
    return rounded


def can_instants(
    record: MotionRecord, settings: RealCarSensors, rng: np.random.Generator
) -> tuple[NDArray[np.intp], FloatArray]:
    """Fine-step indices of the wheel-speed measurements kept, and their stamps since t = 0 [s].

    Measured every ``wheel_period`` (on the nearest fine step), a share ``wheel_drop_probability``
    lost, the rest stamped ``wheel_latency + N(0, wheel_jitter_std)`` later (never before the
    measurement) and a share ``wheel_late_probability`` up to ``wheel_late_delay`` later still; a
    frame never overtakes the one before it (one CAN ID is queued in order), it arrives at least
    :data:`CAN_FRAME_TIME` after it.
    """
    s = settings
    times = np.arange(s.wheel_period, (record.n - 1) * record.dt, s.wheel_period)
    index = np.round(times / record.dt).astype(np.intp)
    kept = rng.random(index.size) >= s.wheel_drop_probability
    delay = np.maximum(s.wheel_latency + rng.normal(0.0, s.wheel_jitter_std, index.size), 0.0)
    late = rng.random(index.size) < s.wheel_late_probability
    delay += np.where(late, rng.uniform(0.0, s.wheel_late_delay, index.size), 0.0)
    received = (index * record.dt + delay)[kept]
    queue = np.arange(received.size) * CAN_FRAME_TIME
    stamps = np.asarray(np.maximum.accumulate(received - queue) + queue, dtype=np.float64)
    return index[kept], stamps


def can_wheel_messages(
    record: MotionRecord, settings: RealCarSensors, errors: RealCarErrors, rng: np.random.Generator, epoch: float
) -> list[JointStateInput]:
    """Wheel spin speeds and road-wheel angles as a CAN logger gives them (module docstring)."""
    s = settings
    index, stamps = can_instants(record, s, rng)
    noisy = record.omega[index] + rng.normal(0.0, s.wheel_speed_std, (index.size, N_WHEELS))
    speed = quantise(noisy, s.wheel_speed_resolution)
    steer = record.steer[index, None] + errors.steer_offset + rng.normal(0.0, s.steer_std, (index.size, 2))
    steer_rate = np.gradient(record.steer, record.dt)[index]
    names = (*WHEEL_JOINTS, *STEER_JOINTS)
    return [
        JointStateInput(
            epoch + float(t),
            names,
            tuple(map(float, (*record.wheel_angle[k], *delta))),
            tuple(map(float, (*omega, rate, rate))),
        )
        for k, t, omega, delta, rate in zip(index, stamps, speed, steer, steer_rate, strict=True)
    ]


def imu_messages(
    record: MotionRecord,
    attitude: AttitudeRecord,
    settings: RealCarSensors,
    errors: RealCarErrors,
    rng: np.random.Generator,
    epoch: float,
) -> list[ImuInput]:
    """The IMU's messages in ``imu_link`` (:mod:`.imu_model`), at ``imu_rate`` on its own clock."""
    s = settings
    every = round(1.0 / (s.imu_rate * record.dt))
    ticks = tick_indices(record, s.imu_rate)
    mount = errors.mount
    force = period_mean(specific_force_in_imu(record.ax, record.ay, attitude, mount), ticks, every)
    force += errors.accel_bias + rng.normal(0.0, s.accel_std, force.shape)
    force += np.column_stack([vibration(rng, ticks.size, s.vibration_std, s.vibration_band, s.imu_rate)
                              for _ in range(3)])  # fmt: skip
    rotation = imu_in_level(attitude, mount)
    rates = gyro_rates(rotation, ticks, every, record.dt) + errors.gyro_bias + rng.normal(0.0, s.gyro_std, force.shape)
    quaternions = rotation[ticks].as_quat() if s.imu_orientation else [None] * ticks.size
    return [
        ImuInput(
            stamp=epoch + float(k * record.dt),
            ax=float(f[0]),
            ay=float(f[1]),
            yaw_rate=float(w[2]),
            az=float(f[2]),
            roll_rate=float(w[0]),
            pitch_rate=float(w[1]),
            frame_id=IMU_FRAME,
            orientation=None if q is None else (float(q[0]), float(q[1]), float(q[2]), float(q[3])),
        )
        for k, f, w, q in zip(ticks, force, rates, quaternions, strict=True)
    ]


def ins_odometry_messages(
    record: MotionRecord, settings: RealCarSensors, rng: np.random.Generator, epoch: float
) -> list[OdometryInput]:
    """Body-frame velocity and yaw rate of a GNSS/INS at ``odom_rate`` with wander, stamps jittered."""
    s = settings
    ticks = tick_indices(record, s.odom_rate)
    correlation = s.velocity_correlation * s.odom_rate
    vx = record.vx[ticks] + gauss_markov(rng, ticks.size, s.velocity_std, correlation)
    vy = record.vy[ticks] + gauss_markov(rng, ticks.size, s.velocity_std, correlation)
    vx += rng.normal(0.0, s.velocity_white_std, ticks.size)
    vy += rng.normal(0.0, s.velocity_white_std, ticks.size)
    yaw_rate = record.yaw_rate[ticks] + rng.normal(0.0, s.odom_yaw_rate_std, ticks.size)
    stamps = ticks * record.dt + rng.normal(0.0, s.odom_jitter_std, ticks.size)
    return [
        OdometryInput(epoch + float(t), float(a), float(b), float(r))
        for t, a, b, r in zip(stamps, vx, vy, yaw_rate, strict=True)
    ]


def sample_real_car(
    record: MotionRecord,
    attitude: AttitudeRecord,
    settings: RealCarSensors,
    errors: RealCarErrors,
    rng: np.random.Generator,
    epoch: float,
) -> list[PipelineInput]:
    """The sensor messages of a run with the real-car model, sorted by stamp (module docstring).

    Parameters
    ----------
    record : MotionRecord
        The fine-step record (specific force in the road plane).
    attitude : AttitudeRecord
        Grade, bank, body pitch and roll, heading and normal specific force at every fine step.
    settings : RealCarSensors
        The levels.
    errors : RealCarErrors
        The run's constant errors (drawn by :func:`draw_errors` from the same ``rng``).
    rng : numpy.random.Generator
        Source of the noise.
    epoch : float
        Stamp of t = 0 [s].

    Returns
    -------
    list of JointStateInput, OdometryInput, ImuInput
        Sorted by stamp, motion before wheels at equal stamps.
    """
    samples: list[PipelineInput] = [*can_wheel_messages(record, settings, errors, rng, epoch)]
    samples += imu_messages(record, attitude, settings, errors, rng, epoch)
    samples += ins_odometry_messages(record, settings, rng, epoch)
    samples.sort(key=lambda m: (m.stamp, ORDER[type(m)]))
    return samples
