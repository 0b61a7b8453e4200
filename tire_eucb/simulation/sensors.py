"""Sensors of the simulated car: rates, noise and constant biases, seeded.

Each sensor samples the simulator's fine-step record (:class:`MotionRecord`) at its
own rate, stamps ``epoch + t``, and adds its errors; constant biases are drawn once
per run from ``N(0, bias_std^2)``. The default levels are those of production
automotive sensors and of a good INS:

- wheel speeds (ABS), 100 Hz: the spin speed over the last tooth period (~2 ms at
  speed, so instantaneous), white noise 0.05 rad/s;
- steer angles, in the same 100 Hz message: road-wheel angle, 0.5 mrad white, 0.5 mrad bias;
- IMU at the CG, 100 Hz: mean specific force and yaw rate over the sample period
  (delta-velocity output: no aliasing of the ~40 Hz wheel-spin oscillations),
  0.05 m/s^2 white and 0.03 m/s^2 bias; gyro 0.002 rad/s white, 0.001 rad/s bias;
- odometry (a GNSS-aided INS, RT3000 class: 0.05 km/h = 0.014 m/s RMS velocity,
  0.15 deg slip angle at 50 km/h), 100 Hz at the wheel-speed instants: body-frame
  v_x, v_y with 0.02 m/s correlated over 1 s plus 0.005 m/s white; yaw rate 0.002 rad/s.

An INS's velocity error is mostly time-correlated (it integrates the accelerometers
between GNSS fixes; Groves 2013, ch. 14), so it is a first-order Gauss-Markov process,
``e+ = phi e + sqrt(1 - phi^2) std w``, of stationary standard deviation
``velocity_std`` and correlation time ``velocity_correlation``, plus a white part
``velocity_white_std`` (the output's resolution). Without a measured v_y the slip
angles, and with them the lateral friction, are not observable. The odometry runs at
the wheel-speed rate and instants because the slip ratio is the small difference
``Omega R_e - v_x``: a v_x held for 20 ms while braking at 0.25 g is off by 0.05 m/s,
a quarter of the slip (a slower odometry needs a pipeline that propagates it with the
measured acceleration).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter

from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput, PipelineInput

FloatArray = NDArray[np.float64]

WHEEL_JOINTS = ("wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint")
"""Spin joints in ``joint_states``, FL, FR, RL, RR (the node's default names)."""
STEER_JOINTS = ("steer_fl_joint", "steer_fr_joint")
"""Road-wheel steer joints in ``joint_states``, FL, FR."""

ORDER = {OdometryInput: 0, ImuInput: 1, JointStateInput: 2}
"""Order of samples with equal stamps: motion first, so a wheel-speed step sees fresh values."""


@dataclass(frozen=True)
class SensorSettings:
    """Rates [Hz], noise standard deviations and bias standard deviations (module docstring)."""

    wheel_rate: float = 100.0
    wheel_speed_std: float = 0.05
    steer_std: float = 5e-4
    steer_bias_std: float = 5e-4
    imu_rate: float = 100.0
    accel_std: float = 0.05
    accel_bias_std: float = 0.03
    gyro_std: float = 0.002
    gyro_bias_std: float = 0.001
    odom_rate: float = 100.0
    velocity_std: float = 0.02
    velocity_correlation: float = 1.0
    velocity_white_std: float = 0.005
    odom_yaw_rate_std: float = 0.002


@dataclass(frozen=True)
class MotionRecord:
    """The simulator's state at every fine step ``t = k dt``; per-wheel arrays (n, 4)."""

    dt: float
    """Step [s]."""
    vx: FloatArray
    vy: FloatArray
    yaw_rate: FloatArray
    ax: FloatArray
    """Specific force over step k [m/s^2]."""
    ay: FloatArray
    steer: FloatArray
    """Road-wheel steer angle of both front wheels [rad]."""
    omega: FloatArray
    """Spin speed [rad/s], (n, 4)."""
    wheel_angle: FloatArray
    """Integrated spin angle [rad], (n, 4)."""

    @property
    def n(self) -> int:
        """Number of steps."""
        return len(self.vx)


def tick_indices(record: MotionRecord, rate: float) -> NDArray[np.intp]:
    """Indices of the samples at ``rate``: every ``1/(rate dt)``-th step, the first one period in."""
    every = round(1.0 / (rate * record.dt))
    return np.arange(every, record.n, every)


def period_mean(values: FloatArray, ticks: NDArray[np.intp], every: int) -> FloatArray:
    """Mean of ``values[k - every + 1 .. k]`` for each tick k (integrate-and-dump)."""
    cumulative = np.concatenate([np.zeros((1, *values.shape[1:])), np.cumsum(values, axis=0)])
    means: FloatArray = (cumulative[ticks + 1] - cumulative[ticks + 1 - every]) / every
    return means


def gauss_markov(rng: np.random.Generator, n: int, std: float, correlation_samples: float) -> FloatArray:
    """N samples of a stationary first-order Gauss-Markov process of standard deviation ``std``.

    ``e[k+1] = phi e[k] + sqrt(1 - phi^2) std N(0, 1)``, ``phi = exp(-1/correlation_samples)``,
    started from its stationary distribution.
    """
    phi = math.exp(-1.0 / correlation_samples)
    drive = rng.normal(0.0, std * math.sqrt(1.0 - phi * phi), n)
    drive[0] = rng.normal(0.0, std)
    process: FloatArray = lfilter([1.0], [1.0, -phi], drive)  # scipy ships no types
    return process


def sample_sensors(
    record: MotionRecord, settings: SensorSettings, rng: np.random.Generator, epoch: float
) -> list[PipelineInput]:
    """The sensor messages of a run, sorted by stamp (module docstring).

    Parameters
    ----------
    record : MotionRecord
        The fine-step record.
    settings : SensorSettings
        Rates and noise.
    rng : numpy.random.Generator
        Source of noise and biases (seeded by the caller).
    epoch : float
        Stamp of t = 0 [s].

    Returns
    -------
    list of JointStateInput, OdometryInput, ImuInput
        Sorted by stamp, motion before wheels at equal stamps.
    """
    s, dt = settings, record.dt
    steer_bias = rng.normal(0.0, s.steer_bias_std, 2)
    accel_bias = rng.normal(0.0, s.accel_bias_std, 2)
    gyro_bias = rng.normal(0.0, s.gyro_bias_std)
    samples: list[PipelineInput] = []

    ticks = tick_indices(record, s.wheel_rate)
    speed = record.omega[ticks] + rng.normal(0.0, s.wheel_speed_std, (ticks.size, record.omega.shape[1]))
    steer = record.steer[ticks, None] + steer_bias + rng.normal(0.0, s.steer_std, (ticks.size, 2))
    steer_rate = np.gradient(record.steer, dt)[ticks]
    names = (*WHEEL_JOINTS, *STEER_JOINTS)
    for k, omega, delta, rate in zip(ticks, speed, steer, steer_rate, strict=True):
        positions = (*record.wheel_angle[k], *delta)
        velocities = (*omega, rate, rate)
        samples.append(
            JointStateInput(epoch + k * dt, names, tuple(map(float, positions)), tuple(map(float, velocities)))
        )

    ticks = tick_indices(record, s.imu_rate)
    every = round(1.0 / (s.imu_rate * dt))
    ax = period_mean(record.ax, ticks, every) + accel_bias[0] + rng.normal(0.0, s.accel_std, ticks.size)
    ay = period_mean(record.ay, ticks, every) + accel_bias[1] + rng.normal(0.0, s.accel_std, ticks.size)
    gyro = period_mean(record.yaw_rate, ticks, every) + gyro_bias + rng.normal(0.0, s.gyro_std, ticks.size)
    samples += [
        ImuInput(epoch + k * dt, float(a), float(b), float(g)) for k, a, b, g in zip(ticks, ax, ay, gyro, strict=True)
    ]

    ticks = tick_indices(record, s.odom_rate)
    vx = record.vx[ticks] + gauss_markov(rng, ticks.size, s.velocity_std, s.velocity_correlation * s.odom_rate)
    vy = record.vy[ticks] + gauss_markov(rng, ticks.size, s.velocity_std, s.velocity_correlation * s.odom_rate)
    vx = vx + rng.normal(0.0, s.velocity_white_std, ticks.size)
    vy = vy + rng.normal(0.0, s.velocity_white_std, ticks.size)
    yaw_rate = record.yaw_rate[ticks] + rng.normal(0.0, s.odom_yaw_rate_std, ticks.size)
    samples += [
        OdometryInput(epoch + k * dt, float(a), float(b), float(r))
        for k, a, b, r in zip(ticks, vx, vy, yaw_rate, strict=True)
    ]
    samples.sort(key=lambda m: (m.stamp, ORDER[type(m)]))
    return samples
