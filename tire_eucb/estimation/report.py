"""What the estimator says after each step, and the regime each friction state is in."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class Regime(Enum):
    """What a step did to one friction state (:attr:`EstimateReport.regimes`), in the order that names it.

    The first that applies names the state's regime: a step that rejected its input is
    ``rejected`` for every state, and so on down to ``updated``.
    """

    REJECTED = "rejected"
    """The input was not finite (or the model's prediction was not): ignored."""
    RESET = "reset"
    """Time went backwards: the filter started again from the prior."""
    STANDSTILL = "standstill"
    """Below the standstill speed: no update."""
    GATED = "gated"
    """The innovation failed the gate: no update."""
    AT_LOWER_BOUND = "at_lower_bound"
    """The estimate sits at the friction the car demonstrably uses (:mod:`.demonstrated_friction`):
    the measurement says at least this much, and the model would read less."""
    FROZEN = "frozen"
    """Not observed: the measurement does not excite the state enough, so its gain is zero; it is held
    (its variance growing back towards the prior's) or, when a friction state of its road was updated
    in the same step, scaled with that road's relative change (:mod:`.ukf`, rule 5), so a frozen
    mu_y follows a braking mu_x down."""
    UPDATED = "updated"
    """The measurement updated the state."""


STEP_REGIMES = (Regime.REJECTED, Regime.RESET, Regime.STANDSTILL, Regime.GATED)
"""The regimes of a whole step: every state is in them alike."""


@dataclass(frozen=True)
class EstimateReport:
    """The estimate after one step and what the step did.

    At most one of ``rejected_input``, ``standstill``, ``frozen`` and ``gated``
    explains a step without update; ``reset`` may come with any of them.
    """

    t: float
    """Time of the step [s]."""
    state_names: tuple[str, ...]
    """Names of the friction states (:mod:`tire_eucb.estimation.state`), in the order of ``mu``."""
    mu_x_states: tuple[int, ...]
    """Indices into ``mu``, ``std``, ``excitation`` and ``observed`` of the mu_x states."""
    mu_y_states: tuple[int, ...]
    """Indices of the mu_y states, as ``mu_x_states``."""
    mu: FloatArray
    """Friction estimate per state [-]."""
    std: FloatArray
    """Standard deviation per state [-]."""
    mu_x: float
    """Longitudinal friction of the vehicle [-]: the state, or the lower axle's (the limit the car can rely on)."""
    mu_y: float
    """Lateral friction of the vehicle [-], as ``mu_x``."""
    excitation: FloatArray
    """Noise-normalised sensitivity per state [1 per unit mu], zeros when no update was tried."""
    observed: NDArray[np.bool_]
    """Per state: excited above the threshold and so updated by this step's measurement."""
    updated: bool
    """The measurement updated the estimate."""
    frozen: bool
    """No state was excited enough to be observable: no update."""
    gated: bool
    """The innovation failed the Mahalanobis gate: no update (an outlier, unless it persists)."""
    change_accepted: bool
    """The gate had rejected ``gate_accept_after`` steps in a row: taken as a real friction change,
    the covariance re-opened and the update made."""
    standstill: bool
    """Below the standstill speed: no update."""
    reset: bool
    """Time went backwards: the filter was re-initialised before this step."""
    rejected_input: str | None
    """Why the input was ignored (a non-finite value), or None."""
    innovation: FloatArray
    """Measured minus predicted (a_x, a_y[, yaw acceleration]); empty when no update was tried."""
    mahalanobis: float
    """Mahalanobis distance of the innovation [-] (its square is gated); NaN when no update was tried."""
    resets: int
    """Re-initialisations so far."""
    lower_bound: FloatArray
    """Per state: the friction the car demonstrably uses (:mod:`.demonstrated_friction`), the floor of
    the estimate [-]; zeros when that bound is off."""
    regimes: tuple[Regime, ...]
    """Per state, what this step did to it (:class:`Regime`)."""

    @property
    def regime(self) -> Regime:
        """The step's regime.

        What the step did (rejected, reset, standstill, gated), or else, of its states'
        regimes, ``updated`` if any was updated, ``at_lower_bound`` if any sits at its bound,
        else ``frozen``.
        """
        for regime in (*STEP_REGIMES, Regime.UPDATED, Regime.AT_LOWER_BOUND):
            if regime in self.regimes:
                return regime
        return Regime.FROZEN
