"""When the slip-stiffness scales are observable: the slip well above its noise.

A stiffness scale is a slope, the force per unit slip, and the slips the model sees are
computed from noisy inputs (spin speeds, odometry). A slope fitted to a regressor with
noise is biased towards zero by the share of the regressor's variance that is noise
(errors in variables, Fuller 1987, sec. 1.1): in cruise, where the true slip is a tenth
of a per cent and its noise as large, a filter that learned the stiffness there drove
every scale to its lower bound (measured, doc/calibration_states.md). So an axle's
longitudinal scale is observed only while the axle's slip ratio is at least
:data:`SLIP_TO_NOISE` times its noise, the lateral scale likewise with the slip angle's
tangent; below that they are held (:mod:`.ukf`, rule 5).

The noise of a wheel's slip ratio is ``sqrt((sigma_Omega R)^2 + sigma_vx^2) / |V_cx|``,
of its ``tan(alpha)`` ``sqrt(sigma_vy^2 + (sigma_r l)^2) / |V_cx|`` (l the distance of the
axle from the CG): the inputs' standard deviations of the settings.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.measurement_model import StepContext
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import AXLE_OF_WHEEL, StateLayout

SLIP_TO_NOISE = 5.0
"""Least ratio of slip to its noise for a stiffness scale to be observed [-]: the attenuation of the
slope is then below 1 / (1 + 25) = 4 %."""


def stiffness_excited(
    layout: StateLayout,
    context: StepContext,
    settings: EstimatorSettings,
    radii: NDArray[np.float64],
    arms: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """For each state, False where a stiffness scale's slip is too small to observe it (module docstring).

    Parameters
    ----------
    layout : StateLayout
        The states.
    context : StepContext
        The step's slips (relaxed, as the model sees them).
    settings : EstimatorSettings
        The inputs' noise.
    radii, arms : ndarray
        Each wheel's rolling radius and distance from the CG along x [m], shape (4,).

    Returns
    -------
    ndarray of bool
        Shape (n_states,): True for every state but the stiffness scales whose axle's slip is small.
    """
    out = np.ones(layout.size, dtype=bool)
    if not layout.kx_scales.size:
        return out
    s, slips = settings, context.slips
    inv_speed = 1.0 / np.maximum(np.abs(slips.vcx), s.v_low)
    kappa_noise = np.hypot(s.wheel_speed_std * radii, s.vx_std) * inv_speed
    alpha_noise = np.hypot(s.vy_std, s.yaw_rate_std * arms) * inv_speed
    pairs = ((layout.kx_scales, np.abs(slips.kappa), kappa_noise), (layout.ky_scales, np.abs(np.tan(slips.alpha)),
             alpha_noise))  # fmt: skip
    for states, slip, noise in pairs:
        axle_slip = np.bincount(AXLE_OF_WHEEL, weights=slip, minlength=2)
        axle_noise = np.bincount(AXLE_OF_WHEEL, weights=noise, minlength=2)
        out[states] = axle_slip >= SLIP_TO_NOISE * axle_noise  # noise-free inputs: any slip
    return out
