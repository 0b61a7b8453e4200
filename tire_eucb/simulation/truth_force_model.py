"""The simulator's true tyre as the filter's force model: a diagnostic, not a product.

The estimator's error on a simulated drive has two parts: what the tyre model's
mismatch costs (EUCB identified from the Magic Formula is not the Magic Formula), and
everything else: the quasi-static vehicle model (loads, relaxation, the IMU's averaging),
the sensors, the observability of friction at the drive's utilisation and the filter's
own rules. Running the same filter with the true tyre in place of EUCB removes the first
part and measures the second (``bench/estimation.py``).

The filter sees the true tyre through its own conventions (:class:`ForceModel`): each
wheel's friction arrives as ``mu = state * mu(F_z)/mu(F_z0) * (1 +- a)`` of the
estimator's tyre file (:mod:`tire_eucb.estimation.measurement_model`), so the road scale
of the truth is that over the file's own friction at the same load and slip direction,
``lambda = mu / mu_file(F_z, S_x)``, which is ``state / mu_x`` of the file: the
simulator's ``lambda = mu / mu_ref`` (:mod:`.truth_tire`). The measurement model shifts
the slip angle by the file's ``alpha_offset`` and adds its ``fy_offset F_z`` around the
force model (each mirrored on its wheel's side); the Magic Formula carries its own shifts, so those two
are undone here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.force_models import ForceModel
from tire_eucb.models.brush_tire import BrushCoefficients, BrushTire
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.vehicle.wheels import WHEEL_SIDES, WheelKinematics

FloatArray = NDArray[np.float64]


def truth_force_model(truth: TruthTire, reference: BrushTire) -> ForceModel:
    """A :class:`ForceModel` that evaluates ``truth`` at the road scale of the filter's friction (module docstring).

    Parameters
    ----------
    truth : TruthTire
        The simulator's tyre.
    reference : BrushTire
        The estimator's tyre file, whose friction the states are expressed in.

    Returns
    -------
    ForceModel
    """

    def forces(slips: WheelKinematics, fz: FloatArray, c: BrushCoefficients) -> tuple[FloatArray, FloatArray]:
        file = reference.coefficients(fz, sx=slips.sx)
        alpha = slips.alpha - reference.alpha_offsets(WHEEL_SIDES)  # the measurement model's shift, undone
        fx, fy = truth.forces(slips.kappa, alpha, fz, np.abs(slips.vcx), c.mu_x / file.mu_x, c.mu_y / file.mu_y)
        return fx, fy - reference.fy_shift(fz, WHEEL_SIDES)  # the measurement model adds the file's offset back

    return forces
