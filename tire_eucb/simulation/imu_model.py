"""A real car's IMU: specific force with gravity (REP-145) in its own, rotated frame ``imu_link``.

Frames and rotations (REP-103, ISO 8855 z-y-x Euler angles, ``R = R_z(yaw) R_y(pitch) R_x(roll)``,
each mapping vectors of the turned frame into the frame it is turned from):

- ``level -> road``: heading psi, road pitch ``-theta`` (grade theta positive uphill), road
  roll phi (bank, :mod:`.road`);
- ``road -> base_link``: the body's pitch and roll on its suspension (:func:`tire_eucb.simulation.
  vehicle_dynamics.body_attitude`); ``base_link`` is the sprung body (ISO 8855 vehicle axis
  system), x forward, y left, z up;
- ``base_link -> imu_link``: the mount rotation, ``v_base = R_mount v_imu`` (the /tf_static
  transform base_link -> imu_link carries it).

The accelerometer reads the specific force (acceleration minus gravity: at rest on level
ground ``+g`` along z, REP-145). The plant gives it in the road frame, ``f_r = (a_x, a_y,
g cos theta cos phi)`` (:mod:`.vehicle_dynamics`); in the IMU frame it is
``f_imu = R_mount^T R_body^T f_r`` (:func:`specific_force_in_imu`). The IMU is at the CG
(no lever arm). Output per sample: the mean over the sample period of the fine-step values
(a delta-velocity output), plus a constant bias per axis, white noise and vibration.

The gyro reads the angular velocity of ``imu_link`` in itself: over a sample period from
``t_0`` to ``t_1`` the delta angle ``rotvec(R(t_0)^T R(t_1))`` of the IMU's attitude
``R = R_level_road R_body R_mount`` divided by the period (:func:`gyro_rates`): the yaw rate
mostly on z, the rates of grade, bank, pitch and roll on x and y, all three axes mixed by
the mount. Plus bias and white noise.

Vibration (:func:`vibration`): white noise through a second-order Butterworth band-pass
around the wheel-hop mode (10-15 Hz on cars, Gillespie 1992 ch. 5), scaled to its stationary
standard deviation: the part of a real IMU's 0.5-1 m/s^2 of road noise that a filter cannot
average away within a few samples (issue 18 measured 0.56-0.9 m/s^2 on a dashcam-grade IMU).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.signal import butter, lfilter
from scipy.spatial.transform import Rotation

FloatArray = NDArray[np.float64]

IMU_FRAME = "imu_link"
"""``header.frame_id`` of the simulated real-car IMU."""

BASE_FRAME = "base_link"
"""The vehicle's body frame (REP-103)."""

IMPULSE_SAMPLES = 4096
"""Length of the impulse response that sets the vibration filter's gain [-]."""


@dataclass(frozen=True)
class AttitudeRecord:
    """The plant's attitude and normal specific force at every fine step; arrays (n,)."""

    az: FloatArray
    """Specific force normal to the road [m/s^2]."""
    grade: FloatArray
    """Road grade angle theta, positive uphill [rad]."""
    bank: FloatArray
    """Road bank angle phi, REP-103 roll [rad]."""
    pitch: FloatArray
    """Body pitch on the suspension, REP-103 (nose down positive) [rad]."""
    roll: FloatArray
    """Body roll on the suspension, REP-103 (right side down positive) [rad]."""
    yaw: FloatArray
    """Heading psi [rad]."""


def euler_rotation(roll: FloatArray | float, pitch: FloatArray | float, yaw: FloatArray | float) -> Rotation:
    """``R_z(yaw) R_y(pitch) R_x(roll)`` (module docstring), vectorised."""
    angles = np.stack(np.broadcast_arrays(np.asarray(yaw), np.asarray(pitch), np.asarray(roll)), axis=-1)
    return Rotation.from_euler("ZYX", angles)


def body_in_road(attitude: AttitudeRecord) -> Rotation:
    """Rotation road -> base_link of every fine step (the suspension's pitch and roll)."""
    return euler_rotation(attitude.roll, attitude.pitch, 0.0)


def imu_in_level(attitude: AttitudeRecord, mount: Rotation) -> Rotation:
    """Rotation level -> imu_link of every fine step: ``R_level_road R_body R_mount``."""
    road = euler_rotation(attitude.bank, -attitude.grade, attitude.yaw)
    return road * body_in_road(attitude) * mount


def specific_force_in_imu(ax: FloatArray, ay: FloatArray, attitude: AttitudeRecord, mount: Rotation) -> FloatArray:
    """``f_imu = R_mount^T R_body^T f_road`` at every fine step [m/s^2], shape (n, 3)."""
    road = np.column_stack([ax, ay, attitude.az])
    turned: FloatArray = (body_in_road(attitude) * mount).inv().apply(road)
    return turned


def gyro_rates(attitude: Rotation, ticks: NDArray[np.intp], every: int, dt: float) -> FloatArray:
    """Mean angular velocity of the IMU frame in itself over each sample period [rad/s], shape (k, 3).

    ``rotvec(R[k - every]^T R[k]) / (every dt)``; the first period starts at ``max(k - every, 0)``.
    """
    start = np.maximum(ticks - every, 0)
    delta: FloatArray = (attitude[start].inv() * attitude[ticks]).as_rotvec()
    rates: FloatArray = delta / ((ticks - start)[:, None] * dt)
    return rates


def vibration(rng: np.random.Generator, n: int, std: float, band: tuple[float, float], rate: float) -> FloatArray:
    """N samples at ``rate`` [Hz] of band-limited noise of standard deviation ``std`` (module docstring).

    Butterworth band-pass of order 2 over ``band`` [Hz], driven by unit white noise, scaled by the
    root sum of squares of its impulse response (the stationary gain), run in for
    :data:`IMPULSE_SAMPLES` samples so that the output is stationary from the first sample.
    """
    b, a = butter(2, band, btype="bandpass", fs=rate)
    impulse = np.zeros(IMPULSE_SAMPLES)
    impulse[0] = 1.0
    gain = float(np.sqrt(np.sum(lfilter(b, a, impulse) ** 2)))
    drive = rng.normal(0.0, 1.0, n + IMPULSE_SAMPLES)
    noise: FloatArray = lfilter(b, a, drive)[IMPULSE_SAMPLES:] * (std / gain)
    return noise
