"""Slip kinematics of one wheel: the paper's eqs (1)-(2) in ISO-W signs.

Two slip definitions are in use:

- practical slips, as measured on a test rig and used by the Magic Formula:
  the slip ratio ``kappa = -V_sx / |V_cx|`` (eq 2, Pacejka 2012 (2.12)) and the
  slip angle ``alpha`` with ``tan(alpha) = V_cy / |V_cx|``;
- theoretical slips of the brush model (eq 1): ``S = -V_s / |V_r|``, the sliding
  velocity over the rolling speed ``V_r = Omega R_e``.

Here ``V_cx, V_cy`` is the wheel-centre velocity in the wheel frame (x along the
wheel heading, y left), ``Omega`` the spin speed and ``R_e`` the effective rolling
radius; the sliding velocity is ``V_sx = V_cx - Omega R_e`` and ``V_sy = V_cy``
(eq 1 with ``V cos(alpha) = V_cx``, ``V sin(alpha) = V_cy``). Signs are ISO-W: a
positive ``kappa`` is driving (positive F_x), a positive ``alpha`` means the wheel
slides to the left and gives a negative F_y.

Low-speed treatment
-------------------
Both slip definitions divide by a speed that vanishes at standstill (``|V_cx|``)
or for a locked wheel (``|V_r|``). As MF-Tyre does with VXLOW, each such divisor is
floored at ``v_low`` [m/s]: above ``v_low`` the slips are exact, below it they
fall smoothly to zero with the sliding velocity, so a wheel at rest gives zero
slip and a locked wheel a large but finite slip (full sliding, in the direction
of the sliding velocity). The absolute values make the definitions hold in
reverse (``V_cx < 0``): reverse braking gives a positive ``kappa`` and a forward
(positive) F_x, as it must. The practical-to-theoretical conversion floors
``|1 + kappa|`` at ``KAPPA_LOCK_FLOOR``, the same bound in slip terms.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

V_LOW_DEFAULT = 0.5
"""Default low-speed floor of the slip divisors [m/s] (MF-Tyre's VXLOW is ~1 m/s)."""

KAPPA_LOCK_FLOOR = 1e-3
"""Floor of ``|1 + kappa|`` in the practical-to-theoretical conversion [-]."""

FloatArray = NDArray[np.float64]


class PracticalSlips(NamedTuple):
    """Practical slips of a wheel (eq 2)."""

    kappa: FloatArray
    """Longitudinal slip ratio [-], positive when driving."""
    alpha: FloatArray
    """Slip angle [rad], positive when the wheel slides to the left."""


class TheoreticalSlips(NamedTuple):
    """Theoretical (brush) slips of a wheel (eq 1)."""

    sx: FloatArray
    """Longitudinal theoretical slip S_x [-]."""
    sy: FloatArray
    """Lateral theoretical slip S_y [-]."""


class SlipVelocities(NamedTuple):
    """Sliding velocity of the contact patch in the wheel frame (eq 1)."""

    vsx: FloatArray
    """Longitudinal sliding velocity V_sx = V_cx - Omega R_e [m/s]."""
    vsy: FloatArray
    """Lateral sliding velocity V_sy = V_cy [m/s]."""


def _as_float(x: ArrayLike) -> FloatArray:
    return np.asarray(x, dtype=np.float64)


def slip_velocities(vcx: ArrayLike, vcy: ArrayLike, omega: ArrayLike, r_e: ArrayLike) -> SlipVelocities:
    """Sliding velocity of the contact patch (eq 1).

    Parameters
    ----------
    vcx, vcy : array_like
        Wheel-centre velocity in the wheel frame [m/s].
    omega : array_like
        Wheel spin speed [rad/s], positive rolling forward.
    r_e : array_like
        Effective rolling radius [m].

    Returns
    -------
    SlipVelocities
        ``vsx = vcx - omega r_e`` and ``vsy = vcy`` [m/s].
    """
    return SlipVelocities(_as_float(vcx) - _as_float(omega) * _as_float(r_e), _as_float(vcy))


def practical_slips(
    vcx: ArrayLike, vcy: ArrayLike, omega: ArrayLike, r_e: ArrayLike, v_low: float = V_LOW_DEFAULT
) -> PracticalSlips:
    """Practical slip ratio and slip angle from wheel kinematics (eq 2).

    Parameters
    ----------
    vcx, vcy : array_like
        Wheel-centre velocity in the wheel frame [m/s].
    omega : array_like
        Wheel spin speed [rad/s].
    r_e : array_like
        Effective rolling radius [m].
    v_low : float
        Floor of ``|V_cx|`` in the divisors [m/s] (module docstring).

    Returns
    -------
    PracticalSlips
        ``kappa = -V_sx / max(|V_cx|, v_low)`` (eq 2) and
        ``alpha = arctan(V_cy / max(|V_cx|, v_low))``.
    """
    vs = slip_velocities(vcx, vcy, omega, r_e)
    v_ref = np.maximum(np.abs(_as_float(vcx)), v_low)
    return PracticalSlips(-vs.vsx / v_ref, np.arctan(vs.vsy / v_ref))  # eq (2)


def theoretical_slips(
    vcx: ArrayLike, vcy: ArrayLike, omega: ArrayLike, r_e: ArrayLike, v_low: float = V_LOW_DEFAULT
) -> TheoreticalSlips:
    """Theoretical slips of the brush model from wheel kinematics (eq 1).

    Parameters
    ----------
    vcx, vcy : array_like
        Wheel-centre velocity in the wheel frame [m/s].
    omega : array_like
        Wheel spin speed [rad/s].
    r_e : array_like
        Effective rolling radius [m].
    v_low : float
        Floor of the rolling speed ``|Omega R_e|`` in the divisor [m/s].

    Returns
    -------
    TheoreticalSlips
        ``S_x = -V_sx / max(|V_r|, v_low)``, ``S_y = -V_sy / max(|V_r|, v_low)`` (eq 1).
    """
    vs = slip_velocities(vcx, vcy, omega, r_e)
    v_r = np.maximum(np.abs(_as_float(omega) * _as_float(r_e)), v_low)
    return TheoreticalSlips(-vs.vsx / v_r, -vs.vsy / v_r)  # eq (1)


def theoretical_from_practical(kappa: ArrayLike, alpha: ArrayLike, reverse: ArrayLike = False) -> TheoreticalSlips:
    """Convert practical slips to theoretical slips.

    Forward (``V_cx > 0``): ``S_x = kappa / (1 + kappa)``, ``S_y = -tan(alpha) / (1 + kappa)``
    (eqs 1-2). In reverse ``|V_r| = |V_cx| |kappa - 1|``, so ``1 + kappa`` becomes
    ``1 - kappa``. The divisor's magnitude is floored at ``KAPPA_LOCK_FLOOR``.

    Parameters
    ----------
    kappa : array_like
        Practical slip ratio [-].
    alpha : array_like
        Slip angle [rad].
    reverse : array_like of bool
        True where the wheel centre moves backwards.

    Returns
    -------
    TheoreticalSlips
    """
    return theoretical_from_tangent(kappa, np.tan(_as_float(alpha)), reverse)


def theoretical_from_tangent(kappa: ArrayLike, tan_alpha: ArrayLike, reverse: ArrayLike = False) -> TheoreticalSlips:
    """:func:`theoretical_from_practical` from ``tan(alpha)`` instead of alpha (a caller that has the tangent)."""
    kappa_a = _as_float(kappa)
    direction = 1.0 - 2.0 * np.asarray(reverse)  # -1 in reverse, 1 forward
    rolling = np.maximum(np.abs(direction + kappa_a), KAPPA_LOCK_FLOOR)  # |V_r| / |V_cx|
    return TheoreticalSlips(kappa_a / rolling, -_as_float(tan_alpha) / rolling)  # eqs (1)-(2)


def practical_from_theoretical(sx: ArrayLike, sy: ArrayLike) -> PracticalSlips:
    """Convert theoretical slips to practical slips, forward rolling (inverse of eqs 1-2).

    ``kappa = S_x / (1 - S_x)`` and ``tan(alpha) = -S_y / (1 - S_x)``, valid for
    ``S_x < 1`` (a wheel rolling forward: ``V_r > 0``). At ``S_x >= 1`` the
    wheel-centre speed is zero or negative and the slip ratio is not defined;
    NaN is returned there.

    Parameters
    ----------
    sx, sy : array_like
        Theoretical slips [-].

    Returns
    -------
    PracticalSlips
    """
    sx_a = _as_float(sx)
    denom = 1.0 - sx_a  # = V_cx / V_r
    with np.errstate(divide="ignore", invalid="ignore"):
        valid = denom > 0
        safe = np.where(valid, denom, np.nan)
        return PracticalSlips(sx_a / safe, np.arctan(-_as_float(sy) / safe))


def slip_velocities_from_practical(kappa: ArrayLike, alpha: ArrayLike, vx: ArrayLike) -> SlipVelocities:
    """Sliding velocity from practical slips and the wheel-centre speed.

    ``V_sx = -kappa |V_cx|`` (eq 2) and ``V_sy = |V_cx| tan(alpha)``.

    Parameters
    ----------
    kappa : array_like
        Practical slip ratio [-].
    alpha : array_like
        Slip angle [rad].
    vx : array_like
        Wheel-centre longitudinal speed V_cx [m/s].

    Returns
    -------
    SlipVelocities
    """
    speed = np.abs(_as_float(vx))
    return SlipVelocities(-_as_float(kappa) * speed, speed * np.tan(_as_float(alpha)))
