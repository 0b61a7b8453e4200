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

linearised at the estimate, ``H = -(1 + kappa_n) / s^2``, a Kalman update of the
filter's (x, P) before the unscented one (sequential processing of independent
measurements, Simon 2006, sec. 6.1) that moves the radius scales alone: the other
states' gain is zero (Schmidt's consider update, the Joseph form valid for any gain),
so that friction never moves on a kinematic measurement through a cross-covariance the
unscented updates built. The force the axle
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
"""Floor of the kinematic measurement's standard deviation [-], and of the radius scales' after it:
tyre slip of rolling resistance, the force's split between the axles, the odometry's slow error,
errors that are biases and do not average out over steps (measured: the rear scale 0.1-0.2 % off
on the simulator, the front driving: true slips +0.11 % and -0.06 % in cruise)."""

STD_FLOOR = 1e-3
"""Floor of the radius scales' standard deviation after the update [-]: the measurement's error is mostly a
bias (:data:`SLIP_FLOOR`) that does not average out over steps, and a scale that claims more is too confident
for friction. Measured on the simulator's 82 s drive (doc/calibration_states.md), the dry-road minimum of
the friction report with the filter's radius exact / 1 % / 13 % off: no floor (std 0.02 %) 0.18 / 0.19 /
0.35; 5e-4: 0.15 / 0.16 / 0.27; 1e-3: 0.30 / 0.32 / 0.60."""

ITERATIONS = 3
"""Relinearisations of the update (:func:`radius_update`): 13 % converges to 1e-6 in three."""

SETTLED_STD = 0.002
"""Standard deviation of a radius scale below which it is settled [-] (the goal's 0.2 %): until both
are, friction is not updated (:mod:`.ukf`, rule 5), since a slip offset of more than that is a force
error friction would be blamed for (a 1 % offset is 2.6 m/s^2 of a_x on the shipped car)."""

CRUISE_SLIP_TIME = 2.0
"""Time constant of the free-rolling slip's mean, and the free rolling it needs before it warns [s]."""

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
    ax_bias: float = 0.0,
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
    ax_bias : float
        The estimate's accelerometer bias b_x [m/s^2], taken off the measured a_x.
    """
    c = context
    axle_kx = np.bincount(AXLE_OF_WHEEL, weights=c.kx, minlength=2) * kx_scale
    share = 0.5 * (mass * (measurement.ax - ax_bias) - c.drag)  # each axle's half of the force [N]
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

    Iterated (:data:`ITERATIONS` relinearisations about the updated estimate, the iterated
    extended Kalman filter, Bar-Shalom 2001, sec. 10.3.3), so that a radius 13 % off its
    prior is found in one step, not approached over several.

    Returns
    -------
    x, p : ndarray
        Updated state (the radius scales clipped to their bounds) and covariance.
    """
    idx = layout.radius_scales
    others = np.ones(x.size, dtype=bool)
    others[idx] = False
    r = np.diag(z.std**2)
    estimate = x
    for _ in range(ITERATIONS):
        scale = estimate[idx]
        h = np.zeros((idx.size, x.size))
        h[np.arange(idx.size), idx] = -(1.0 + z.needed) / scale**2
        y = z.slip - ((1.0 + z.needed) / scale - 1.0) - h @ (x - estimate)
        gain = p @ h.T @ np.linalg.inv(h @ p @ h.T + r)
        gain[others] = 0.0  # the radius scales alone: friction never trades with the kinematics (Schmidt)
        estimate = x + gain @ y
        estimate[idx] = np.clip(estimate[idx], layout.lower[idx], layout.upper[idx])
    a = np.eye(x.size) - gain @ h
    p = a @ p @ a.T + gain @ r @ gain.T  # Joseph form
    # the measurement's error is mostly a bias (the force split, rolling resistance), which does not
    # average out: the scales' standard deviation is kept at the floor or above (row and column scaled)
    std = np.sqrt(p.diagonal()[idx])
    scale = np.ones(x.size)
    scale[idx] = np.maximum(STD_FLOOR / std, 1.0)
    return estimate, p * (scale[:, None] * scale)


class CruiseSlip:
    """Each axle's mean slip ratio while the car rolls freely, from the file's radius: a wrong radius's signature.

    An exponential mean of time constant :data:`CRUISE_SLIP_TIME` over the free-rolling steps
    (:func:`free_rolling`); :meth:`warning` says so once an axle's passes
    :data:`CRUISE_SLIP_WARNING` after at least that long of free rolling. A freely rolling
    tyre slips by a few tenths of a per cent, so more is the wheel speeds and the odometry
    disagreeing: a rolling radius wrong (``vehicle.wheel_radius_*``), or a wheel-speed scale.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Forget the mean."""
        self.mean = np.zeros(2)
        self.seconds = 0.0

    def add(self, kappa: FloatArray, dt: float) -> None:
        """One free-rolling step of ``dt`` [s] with the wheels' slip ratios ``kappa`` (FL, FR, RL, RR)."""
        axle = np.bincount(AXLE_OF_WHEEL, weights=kappa, minlength=2) / 2.0
        weight = 1.0 - np.exp(-max(dt, 0.0) / CRUISE_SLIP_TIME) if self.seconds > 0.0 else 1.0
        self.mean = self.mean + weight * (axle - self.mean)
        self.seconds += max(dt, 0.0)

    def warning(self) -> str | None:
        """The diagnostic's sentence, None while the mean slip is plausible (class docstring)."""
        if self.seconds < CRUISE_SLIP_TIME or np.abs(self.mean).max() <= CRUISE_SLIP_WARNING:
            return None
        worst = self.mean[np.argmax(np.abs(self.mean))]
        return (
            f"wheel speeds imply {100.0 * worst:.1f} % slip while cruising (front {100.0 * self.mean[0]:.1f} %, "
            f"rear {100.0 * self.mean[1]:.1f} %): rolling radius wrong?"
        )
