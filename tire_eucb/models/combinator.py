"""COMBINATOR, the slip-circle combined-slip model.

Schuring, Pelz and Pottinger (1996); the paper's appendix A.1, eqs (45)-(47),
ERRATA item 8.

The resultant force points against the slip velocity and its magnitude blends
the pure-slip curves by the slip direction::

    F   = 0.5 (F_x0 + F_y0) + 0.5 (F_x0 - F_y0) cos(2 beta_s)     eq (46)
    F_x = F cos(beta_s),  F_y = F sin(beta_s)                      eq (45), ERRATA 8
    beta_s = arctan(V_sy / V_sx)                                   eq (47)

The appendix does not say at which slip the pure curves are read; as in the
slip-circle model, both are read at the resultant slip
``s = |V_s| / |V_cx| = sqrt(kappa^2 + tan(alpha)^2)``: ``F_x0`` at ``kappa = +-s``
(the sign of kappa, so the braking/driving asymmetry stays) and ``F_y0`` at
``alpha = +-arctan(s)``. Magnitudes of the pure forces are used; an offset of the
pure lateral curve at zero slip (ply-steer, conicity) is therefore not carried over.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.kinematics import theoretical_from_practical
from tire_eucb.models.brush import brush_pure_force
from tire_eucb.models.brush_tire import BrushTire

FloatArray = NDArray[np.float64]
PureCurve = Callable[[FloatArray], FloatArray]

_TINY = np.finfo(np.float64).tiny


def combinator_forces(
    kappa: ArrayLike, alpha: ArrayLike, pure_fx: PureCurve, pure_fy: PureCurve
) -> tuple[FloatArray, FloatArray]:
    """COMBINATOR forces from two pure-slip curves, eqs (45)-(47).

    Parameters
    ----------
    kappa : array_like
        Practical slip ratio [-].
    alpha : array_like
        Slip angle [rad], ISO-W.
    pure_fx : callable
        ``F_x0(kappa)`` [N] at the operating point (load, camber...), vectorised.
    pure_fy : callable
        ``F_y0(alpha)`` [N] at the operating point, vectorised.

    Returns
    -------
    fx, fy : ndarray
        Forces [N], ISO-W: ``F_x`` has the sign of kappa, ``F_y`` the opposite
        sign of alpha.
    """
    kappa_a = np.asarray(kappa, dtype=np.float64)
    tan_alpha = np.tan(np.asarray(alpha, dtype=np.float64))
    with np.errstate(all="ignore"):
        slip = np.sqrt(kappa_a * kappa_a + tan_alpha * tan_alpha)  # |V_s|/|V_cx|
        fx0 = np.abs(pure_fx(np.where(kappa_a < 0, -slip, slip)))
        fy0 = np.abs(pure_fy(np.where(tan_alpha < 0, -1.0, 1.0) * np.arctan(slip)))
        cos_beta = kappa_a / (slip + _TINY)  # against V_sx = -kappa |V_cx|, eq (47)
        sin_beta = -tan_alpha / (slip + _TINY)  # against V_sy = |V_cx| tan(alpha)
        resultant = fx0 * cos_beta**2 + fy0 * sin_beta**2  # eq (46): 0.5(a+b) + 0.5(a-b)cos 2beta
        return resultant * cos_beta, resultant * sin_beta  # eq (45)


def combinator(
    tire: BrushTire, kappa: ArrayLike, alpha: ArrayLike, fz: ArrayLike, vx: ArrayLike | None = None
) -> tuple[FloatArray, FloatArray]:
    """COMBINATOR with the brush model's pure-slip curves (eqs 10-11, or 34/36).

    Parameters
    ----------
    tire : BrushTire
        Tyre parameters; with speed-dependent friction the pure curves are
        eqs (34) and (36) at the sliding speed of each pure-slip point.
    kappa, alpha, fz : array_like
        Slip ratio [-], slip angle [rad], vertical load [N].
    vx : array_like, optional
        Wheel-centre speed [m/s], default ``tire.v_nominal``.

    Returns
    -------
    fx, fy : ndarray
        Forces [N], ISO-W.
    """
    speed = np.abs(np.asarray(tire.v_nominal if vx is None else vx, dtype=np.float64))
    reverse = np.asarray(tire.v_nominal if vx is None else vx) < 0

    def pure_fx(k: FloatArray) -> FloatArray:
        sx = theoretical_from_practical(k, 0.0, reverse).sx
        c = tire.coefficients(fz, -k * speed, 0.0, sx=sx)  # V_sx = -kappa |V_cx|
        return brush_pure_force(sx, fz, c.kx, c.mu_x, c.mu_sx if tire.is_dynamic else None)

    def pure_fy(a: FloatArray) -> FloatArray:
        c = tire.coefficients(fz, 0.0, speed * np.tan(a))  # V_sy = |V_cx| tan(alpha)
        sy = theoretical_from_practical(0.0, a, reverse).sy
        return brush_pure_force(sy, fz, c.ky, c.mu_y, c.mu_sy if tire.is_dynamic else None)

    fx, fy = combinator_forces(kappa, tire.shifted_alpha(alpha), pure_fx, pure_fy)
    return fx, fy + tire.fy_shift(fz)
