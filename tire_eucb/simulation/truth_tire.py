"""The simulator's true tyre: the Magic Formula of a ``.tir`` file, friction scaled per wheel.

The road's friction enters by the *similarity method* (Pacejka 2012, ch. 4: the
characteristic of a surface of friction ``lambda mu_0`` is that of ``mu_0`` stretched,
``F(s; lambda) = lambda F(s / lambda; 1)``): the slip stiffness stays, the peak and
everything along the force axis scale by lambda, and the curve contracts along the
slip axis by lambda. In the Magic Formula this is, exactly for pure slip:

- LMUX, LMUY times lambda: the peak D (4.E12), (4.E22) and with it the vertical shifts
  S_Vx (4.E18), S_Vy (4.E29), which carry LMUX, LMUY (MFeval's ``A_mu = 1``); B = K/(C D)
  (4.E16), (4.E26) grows by 1/lambda since K_xk (4.E15), K_ya (4.E25) stay;
- LHX, LHY times lambda: the horizontal shifts S_Hx (4.E17), S_Hy (4.E27), so that
  ``B (kappa + S_Hx)`` becomes ``B (kappa/lambda + S_Hx)``.

Scaling only LMUX would not do for files whose S_Hx and S_Vx nearly cancel (the shipped
MF 6.1 file: S_Vx ~ 0.07 F_z against S_Hx ~ -0.002): at low friction the cancellation
fails and the braking peak falls 15 % below the driving one. A brush model scales the
same way with its friction coefficient, so a friction level mu of the road is the scale
``lambda = mu / mu_ref``, with ``mu_ref`` the EUCB friction identified from the unscaled
tyre (:mod:`tire_eucb.simulation.estimator_files`): the value an estimator with the
matching tyre file should read.

Combined slip is stretched the same way: the weights G_xa (4.E51)-(4.E57), G_yk
(4.E59)-(4.E65) and the kappa-induced S_Vyk (4.E66)-(4.E67) are evaluated at
``kappa / lambda_x``, ``alpha / lambda_y``, so that ``F(kappa, alpha; lambda) =
lambda F(kappa / lambda, alpha / lambda; 1)`` holds for the combined forces too. The
file's coefficients describe the interaction on its test road, where a tyre reaches its
peaks at slips 1 / lambda times larger; left at the unscaled slips, they hardly weaken
either force at the small slips of a wet road, and the shipped MF 6.1 tyre at lambda =
0.35 then pushes its resultant 27 % beyond the ellipse of its own pure-slip peaks
(3 % on the test road): a tyre with more grip in combined slip than the road has. The
scaling is per wheel, so split friction needs no second tyre; lambda > 0.

A real tyre's slip stiffnesses are not those of its file (pressure, wear and temperature move
them by tens of percent), so the true tyre may be made stiffer or softer than the file the
estimator's tyre is identified from: ``stiffness_scale`` multiplies the file's LKX and LKY, the
scaling factors of K_xk (4.E15) and K_ya (4.E25). The peaks D stay (and with them the friction),
B = K / (C D) follows, so the curve keeps its peak and changes its slope.

Each wheel's tyre is the file's on the side of the car its TYRESIDE names and the mirror image
on the other (:mod:`tire_eucb.models.tyre_side`): ``F_y(alpha) -> -F_y(-alpha)``.

The equations are those of :mod:`tire_eucb.models.magic_formula` (MFeval 4.3,
useMode 111), evaluated through its stage functions with the scales as arrays,
one entry per wheel, so that one call serves four wheels on different surfaces.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.models.magic_formula import MagicFormulaTire
from tire_eucb.models.magic_formula.combined import kappa_induced_fy, weighting_gxa, weighting_gyk
from tire_eucb.models.magic_formula.limits import condition_inputs
from tire_eucb.models.magic_formula.pure import load_terms, pure_lateral, pure_longitudinal
from tire_eucb.models.tyre_side import mirror_factor
from tire_eucb.vehicle.wheels import WHEEL_SIDES

FloatArray = NDArray[np.float64]


class TruthTire:
    """Combined-slip Magic Formula forces with per-wheel friction scales (module docstring).

    Parameters
    ----------
    tire : MagicFormulaTire
        The unscaled tyre (its own LMUX, LMUY are multiplied by the scales).
    stiffness_scale : float
        Multiplies the file's LKX and LKY (module docstring); default 1, the file's tyre.
    wheel_side : array_like or None
        +1 (left) or -1 (right) along the inputs' last axis: default the four wheels'
        (:data:`~tire_eucb.vehicle.wheels.WHEEL_SIDES`); None: every point on the file's own side.
    """

    def __init__(
        self, tire: MagicFormulaTire, stiffness_scale: float = 1.0, wheel_side: ArrayLike | None = WHEEL_SIDES
    ) -> None:
        self.tire = tire
        self.stiffness_scale = stiffness_scale
        self.mirror: FloatArray | float = 1.0 if wheel_side is None else mirror_factor(tire.side, wheel_side)
        """+1 on the side the file describes, -1 mirrored (module docstring)."""
        coefficients = dict(tire.resolved)
        coefficients["LKX"] *= stiffness_scale
        coefficients["LKY"] *= stiffness_scale
        self._coefficients: Mapping[str, float] = coefficients
        self._mf52 = tire.is_mf52

    def forces(
        self, kappa: ArrayLike, alpha: ArrayLike, fz: ArrayLike, vx: ArrayLike, scale_x: ArrayLike, scale_y: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Steady-state forces of the wheels, ISO-W, (4.E50) and (4.E58).

        Parameters
        ----------
        kappa : array_like
            Practical slip ratio [-], shape (4,).
        alpha : array_like
            Slip angle [rad], shape (4,), in the order of :class:`~tire_eucb.vehicle.wheels.Wheel` (each
            wheel's side decides its mirror).
        fz : array_like
            Vertical load [N], shape (4,); <= 0 gives zero force.
        vx : array_like
            Wheel-centre longitudinal speed [m/s], shape (4,).
        scale_x, scale_y : array_like
            Friction scales lambda [-] (module docstring), shape (4,).

        Returns
        -------
        fx, fy : ndarray
            Forces in the wheel frames [N], shape (4,).
        """
        # Any: four coefficients become per-wheel arrays; the MF functions are elementwise in them,
        # though typed Mapping[str, float] for the scalar coefficients of a .tir file
        c: dict[str, Any] = dict(self._coefficients)
        base = self._coefficients
        lx, ly = np.asarray(scale_x, dtype=np.float64), np.asarray(scale_y, dtype=np.float64)
        c["LMUX"], c["LMUY"] = base["LMUX"] * lx, base["LMUY"] * ly
        c["LHX"], c["LHY"] = base["LHX"] * lx, base["LHY"] * ly  # S_Hx (4.E17), S_Hy (4.E27): similarity
        mirror = self.mirror
        with np.errstate(all="ignore"):
            op = condition_inputs(c, kappa, mirror * np.asarray(alpha, dtype=np.float64), fz, 0.0, vx, None)
            load = load_terms(c, op)
            similar = replace(op, kappa=op.kappa / lx, alpha=op.alpha / ly)  # the weights' slips (docstring)
            fx = weighting_gxa(c, similar, load) * pure_longitudinal(c, op, load).fx0  # (4.E50)
            lateral = pure_lateral(c, op, load, mf52=self._mf52)
            s_vyk = kappa_induced_fy(c, similar, load, lateral.mu_y)  # (4.E66)
            fy = weighting_gyk(c, similar, load) * lateral.fy0 + s_vyk  # (4.E58)
        lifted = np.asarray(fz) <= 0.0
        return np.where(lifted, 0.0, fx), np.where(lifted, 0.0, mirror * fy)
