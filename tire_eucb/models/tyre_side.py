"""The side of the car a tyre file describes, and its mirror image on the other side.

A tyre property file describes one tyre as it was measured, mounted on one side of a car:
a ``.tir`` file says which in ``TYRESIDE`` (``'LEFT'`` or ``'RIGHT'``; MFeval 4.3.1's
``readTIR`` takes ``'LEFT'`` when the key is absent, and its solver evaluates the file as given
whatever the key says), a tyre YAML in its optional ``side`` key (default ``left``, the same).
Multibody codes mount one file on both sides of a car and give each tyre its side (MotionSolve's
AutoTire panel has a *Tire Side*, left or right, per tyre, Altair HyperWorks 2021 help); MF-Tyre and
Adams evaluate a tyre on the other side than its file's as the file's mirror image (issue 18), so
that a car on four tyres of one file is symmetric.

The mirror is the reflection in the wheel plane, ``y -> -y`` of the wheel frame (ISO-W): the
slip angle and the camber change sign and so do the lateral force and the moments about x and
z, while the longitudinal force and the rolling resistance moment stay::

    F_x'(kappa, alpha, gamma) =  F_x(kappa, -alpha, -gamma)
    F_y'(kappa, alpha, gamma) = -F_y(kappa, -alpha, -gamma)
    M_z'(kappa, alpha, gamma) = -M_z(kappa, -alpha, -gamma)     (M_x' likewise, M_y' = M_y)

For a tyre whose F_y is odd in (alpha, gamma) the mirror is the tyre itself; what changes is
the part that is not: the Magic Formula's lateral shifts at zero camber (PHY1 in S_Hy (4.E27),
PVY1 in S_Vy (4.E29), and what they carry into M_z and the combined forces) and the brush
family's ``alpha_offset`` and ``fy_offset``, whose lateral sign flips (the brush kernels are odd
in alpha, so flipping the offsets is the whole mirror). Four unmirrored
tyres push the car sideways at zero slip: the shipped EUCB file's offsets give -0.12 m/s^2 of
lateral acceleration on the shipped car running straight; mirrored, the left and right tyres'
offsets cancel on each axle.

A physical tyre turned round on the rim (mounted on the other side with the same face out)
mirrors its conicity but not its ply-steer, which follows the belt's handedness; a file's
shifts lump both, and the tyre makers' left and right files are mirror images, which is what
this module applies.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

SIDES = {"left": 1.0, "right": -1.0}
"""Side name -> its sign: +1 left (``y > 0`` of the body frame, REP-103), -1 right."""

DEFAULT_SIDE = "left"
"""The side of a file that names none (MFeval's ``readTIR`` default ``TYRESIDE = 'LEFT'``)."""


def mirror_factor(file_side: str, wheel_side: ArrayLike) -> FloatArray:
    """+1 where a wheel sits on the side its tyre file describes, -1 where the tyre is mirrored.

    Parameters
    ----------
    file_side : str
        ``left`` or ``right``: the side the tyre file describes.
    wheel_side : array_like
        +1 (left) or -1 (right) per wheel (:data:`tire_eucb.vehicle.wheels.WHEEL_SIDES`).

    Returns
    -------
    ndarray
        The product of the two signs, shape of ``wheel_side``.
    """
    return np.asarray(wheel_side, dtype=np.float64) * SIDES[file_side]
