"""The rolling radius from free rolling: a kinematic measurement of the radius scales.

With one a_x channel the two axles' radius offsets appear almost only as
``k_x,f d_f + k_x,r d_r`` (:mod:`.measurement_model`), and that sum trades with the
accelerometer's bias b_x and the stiffness scales (doc/calibration_states.md). What
separates them is kinematics: a wheel that rolls freely (the car cruising, ``|a_x|``
small) has a slip of a few tenths of a per cent at most, so its measured slip ratio,
computed from the spin speed and the odometry's wheel-centre speed with the file's
radius ``R``, is the radius offset itself. For the axle ``a`` (the mean of its two
wheels), with ``s`` its radius scale (true radius ``s R``) and ``kappa_n`` the slip its
share of the force needs:

``kappa_meas = (1 + kappa_n) / s - 1`` (eq 2 with ``Omega s R`` for ``Omega R``),

linearised at the estimate, ``H = -(1 + kappa_n) / s^2``, an ordinary Kalman update of
the filter's whole state (x, P) after the unscented one (sequential processing of
independent measurements, Simon 2006, sec. 6.1; Joseph form). The force the axle
needs is not known either: the total ``m a_x - F_drag`` is, its split between the
axles is not (which axle drives, rolling resistance), so the share is taken as half
and its uncertainty, ``|F| / 2`` over the axle's stiffness, goes into the noise, with
the spin-speed and odometry noise and a floor (:data:`SLIP_FLOOR`). Applied only while
the car rolls freely (:func:`free_rolling`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import StepContext
from tire_eucb.estimation.state import AXLE_OF_WHEEL, StateLayout

FloatArray = NDArray[np.float64]

FREE_ROLLING_ACCELERATION = 0.5
"""Largest |a_x| of free rolling [m/s^2]: 750 N on the shipped car, 0.15 % of slip on one axle."""

FREE_ROLLING_LATERAL = 2.0
"""Largest |a_y| of free rolling [m/s^2]: the combined slip of a curve stays small."""

FREE_ROLLING_SPEED = 5.0
"""Least speed of free rolling [m/s]: below it the spin speed's quantisation is a large slip."""

SLIP_FLOOR = 1e-3
"""Floor of the kinematic measurement's standard deviation [-]: tyre slip of rolling resistance,
road unevenness and the odometry's slow error, which do not average out over one step."""

CRUISE_SLIP_WARNING = 0.03
"""Mean free-rolling slip of an axle above which the wheel speeds and the odometry disagree [-]
(:attr:`RadiusMeasurement.slip`): a rolling radius wrong by more than this."""


class RadiusMeasurement(NamedTuple):
    """One step's kinematic measurement of the radius scales (module docstring)."""

    slip: FloatArray
    """Measured slip ratio of each axle (front, rear), from the file's radius [-]."""
    needed: FloatArray
    """Slip each axle's half of the force needs [-]."""
    std: FloatArray
    """Standard deviation of each axle's measurement [-]."""


def free_rolling(measurement: VehicleMeasurement) -> bool:
    """Whether the car rolls freely: speed above :data:`FREE_ROLLING_SPEED`, small accelerations."""
    m = measurement
    return abs(m.vx) > FREE_ROLLING_SPEED and abs(m.ax) < FREE_ROLLING_ACCELERATION and abs(m.ay) < FREE_ROLLING_LATERAL


def radius_measurement(
    measurement: VehicleMeasurement,
    context: StepContext,
    mass: float,
    kx_scale: FloatArray,
    input_stds: tuple[float, ...],
    radii: FloatArray,
) -> RadiusMeasurement:
    """The kinematic measurement of this step (module docstring).

    Parameters
    ----------
    measurement : VehicleMeasurement
        The step's measurement (free rolling, :func:`free_rolling`).
    context : StepContext
        Its kinematic (not relaxed) slips, loads and stiffnesses.
    mass : float
        The vehicle's mass [kg].
    kx_scale : ndarray
        The estimate's longitudinal stiffness scale of each axle (ones without them), shape (2,).
    input_stds : tuple of float
        White noise of (v_x, v_y, yaw rate, spin speed) (:meth:`.settings.EstimatorSettings.input_stds`).
    radii : ndarray
        Rolling radius of each wheel [m], shape (4,).
    """
    c = context
    axle_kx = np.bincount(AXLE_OF_WHEEL, weights=c.kx, minlength=2) * kx_scale
    share = 0.5 * (mass * measurement.ax - c.drag)  # each axle's half of the force [N]
    needed = share / axle_kx
    slip = np.bincount(AXLE_OF_WHEEL, weights=c.slips.kappa, minlength=2) / 2.0
    speed = max(abs(measurement.vx), FREE_ROLLING_SPEED)
    spin = input_stds[3] * radii[[0, 2]] / speed / np.sqrt(2.0)  # the mean of two wheels
    std = np.sqrt(needed**2 + spin**2 + (input_stds[0] / speed) ** 2 + SLIP_FLOOR**2)
    return RadiusMeasurement(slip, needed, std)


def radius_update(
    x: FloatArray, p: FloatArray, layout: StateLayout, z: RadiusMeasurement
) -> tuple[FloatArray, FloatArray]:
    """The Kalman update of (x, P) by the kinematic measurement (module docstring).

    Returns
    -------
    x, p : ndarray
        Updated state (the radius scales clipped to their bounds) and covariance.
    """
    idx = layout.radius_scales
    scale = x[idx]
    h = np.zeros((idx.size, x.size))
    h[np.arange(idx.size), idx] = -(1.0 + z.needed) / scale**2
    y = z.slip - ((1.0 + z.needed) / scale - 1.0)
    r = np.diag(z.std**2)
    s = h @ p @ h.T + r
    gain = p @ h.T @ np.linalg.inv(s)
    x = x + gain @ y
    x[idx] = np.clip(x[idx], layout.lower[idx], layout.upper[idx])
    a = np.eye(x.size) - gain @ h
    p = a @ p @ a.T + gain @ r @ gain.T  # Joseph form
    return x, p
