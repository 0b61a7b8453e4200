"""Wheel order, wheel-centre velocities and per-wheel slips from the body motion.

Every per-wheel array has the wheels on its last axis, in the order of
:class:`Wheel`; leading axes broadcast (the estimator evaluates several sigma
points, or a simulator several time steps, in one call).

A wheel at position ``(x_i, y_i)`` from the CG of a rigid body moving at
``(v_x, v_y)`` with yaw rate ``r`` has the velocity ``(v_x - r y_i, v_y + r x_i)``
in the body frame; turned into the wheel frame by the steer angle ``delta_i``
(left positive, rear wheels 0):
``V_cx = cos(delta) v_bx + sin(delta) v_by``, ``V_cy = -sin(delta) v_bx + cos(delta) v_by``.
The slips then follow from :mod:`tire_eucb.kinematics`, with its low-speed floor
``v_low`` and its sign conventions, which hold in reverse.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.kinematics import V_LOW_DEFAULT, practical_slips, theoretical_from_practical, theoretical_slips
from tire_eucb.vehicle.parameters import VehicleParameters

FloatArray = NDArray[np.float64]


class Wheel(IntEnum):
    """Wheel order of every per-wheel array: index 0..3."""

    FL = 0
    """Front left."""
    FR = 1
    """Front right."""
    RL = 2
    """Rear left."""
    RR = 3
    """Rear right."""


N_WHEELS = len(Wheel)
"""Number of wheels."""

WHEEL_NAMES = tuple(w.name.lower() for w in Wheel)
"""``fl, fr, rl, rr``: the wheels in names (topics ``tire_forces/<name>``, joints ``wheel_<name>_joint``)."""

FRONT_WHEELS = (Wheel.FL, Wheel.FR)
"""The steered front wheels."""

REAR_WHEELS = (Wheel.RL, Wheel.RR)
"""The rear wheels."""

WHEEL_SIDES = np.array([1.0, -1.0, 1.0, -1.0])
"""Side of each wheel, in the order of :class:`Wheel`: +1 left (``y > 0``, REP-103), -1 right; a tyre is
evaluated mirrored on the side its file does not describe (:mod:`tire_eucb.models.tyre_side`)."""


class WheelKinematics(NamedTuple):
    """Per-wheel velocities and slips, each of shape (..., 4)."""

    vcx: FloatArray
    """Wheel-centre velocity along the wheel heading [m/s]."""
    vcy: FloatArray
    """Wheel-centre velocity to the wheel's left [m/s]."""
    kappa: FloatArray
    """Practical slip ratio [-] (eq 2), positive when driving."""
    alpha: FloatArray
    """Slip angle [rad], positive when the wheel slides to its left."""
    sx: FloatArray
    """Theoretical longitudinal slip S_x [-] (eq 1)."""
    sy: FloatArray
    """Theoretical lateral slip S_y [-] (eq 1)."""
    reverse: NDArray[np.bool_]
    """True where the wheel centre moves backwards (``V_cx < 0``)."""


def steer_angles(steer_fl: ArrayLike, steer_fr: ArrayLike) -> FloatArray:
    """Per-wheel steer angles, shape (..., 4) [rad], left positive; the rear wheels are not steered.

    Parameters
    ----------
    steer_fl, steer_fr : array_like
        Road-wheel steer angles of the front wheels [rad], left positive.
    """
    fl, fr = np.asarray(steer_fl, dtype=np.float64), np.asarray(steer_fr, dtype=np.float64)
    out = np.zeros((*np.broadcast_shapes(fl.shape, fr.shape), N_WHEELS))
    out[..., Wheel.FL] = fl
    out[..., Wheel.FR] = fr
    return out


def wheel_centre_velocities(
    vehicle: VehicleParameters, vx: ArrayLike, vy: ArrayLike, yaw_rate: ArrayLike, steer: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Wheel-centre velocities in each wheel's frame (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        Wheel positions.
    vx, vy : array_like
        Body velocity at the CG, body frame [m/s], shape (...).
    yaw_rate : array_like
        Yaw rate r [rad/s], counter-clockwise seen from above positive, shape (...).
    steer : array_like
        Per-wheel steer angles [rad], shape (..., 4) (:func:`steer_angles`).

    Returns
    -------
    vcx, vcy : ndarray
        Shape (..., 4) [m/s].
    """
    position = vehicle.wheel_positions()
    vx_a = np.asarray(vx, dtype=np.float64)[..., None]
    vy_a = np.asarray(vy, dtype=np.float64)[..., None]
    r = np.asarray(yaw_rate, dtype=np.float64)[..., None]
    vbx = vx_a - r * position[:, 1]
    vby = vy_a + r * position[:, 0]
    steer_a = np.asarray(steer, dtype=np.float64)
    cos_d, sin_d = np.cos(steer_a), np.sin(steer_a)
    return cos_d * vbx + sin_d * vby, cos_d * vby - sin_d * vbx


def wheel_kinematics(
    vehicle: VehicleParameters,
    vx: ArrayLike,
    vy: ArrayLike,
    yaw_rate: ArrayLike,
    steer: ArrayLike,
    wheel_speeds: ArrayLike,
    v_low: float = V_LOW_DEFAULT,
    alpha_offset: ArrayLike = 0.0,
) -> WheelKinematics:
    """Per-wheel velocities and practical and theoretical slips.

    Parameters
    ----------
    vehicle : VehicleParameters
        Wheel positions and rolling radii.
    vx, vy : array_like
        Body velocity at the CG [m/s], shape (...).
    yaw_rate : array_like
        Yaw rate [rad/s], shape (...).
    steer : array_like
        Per-wheel steer angles [rad], shape (..., 4).
    wheel_speeds : array_like
        Spin speeds Omega [rad/s], positive rolling forward, shape (..., 4).
    v_low : float
        Low-speed floor of the slip divisors [m/s] (:mod:`tire_eucb.kinematics`).
    alpha_offset : array_like
        The tyres' slip-angle offsets [rad], a number or one per wheel (``BrushTire.alpha_offsets``,
        mirrored per side), added to alpha; when one is not 0 the theoretical slips are those of the
        shifted practical slips (eqs 1-2).

    Returns
    -------
    WheelKinematics
        Arrays of shape (..., 4).
    """
    vcx, vcy = wheel_centre_velocities(vehicle, vx, vy, yaw_rate, steer)
    radius = vehicle.wheel_radii()
    practical = practical_slips(vcx, vcy, wheel_speeds, radius, v_low)
    reverse = np.asarray(vcx < 0.0)
    if not np.any(alpha_offset):
        alpha = practical.alpha
        theoretical = theoretical_slips(vcx, vcy, wheel_speeds, radius, v_low)
    else:
        alpha = practical.alpha + np.asarray(alpha_offset, dtype=np.float64)
        theoretical = theoretical_from_practical(practical.kappa, alpha, reverse)
    return WheelKinematics(vcx, vcy, practical.kappa, alpha, theoretical.sx, theoretical.sy, reverse)
