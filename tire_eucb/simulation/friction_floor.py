"""The friction a perfect filter would read: the floor of an estimator's error set by its model.

At each truth sample of a simulated drive, with exact inputs (the true motion, the
true specific force), the *explaining friction* of a direction is the value of that
state which makes the measurement model's acceleration equal the truth's, the other
direction held at its true value. Where it is off the truth, the accelerations themselves
point there: a filter that fits them is pulled to it whatever its tuning, and beats it
only where the offsets average out over the filter's memory (they are mostly systematic:
they follow the operating point). Its RMS over a scenario's excited samples
(:mod:`.evaluation`) is thus the model's floor of the RMSE in all but that averaging, and
its share outside ``+-SETTLE_BAND`` says how often a perfect filter would be outside the
settling band.

The model is the filter's own (:class:`~tire_eucb.estimation.measurement_model.MeasurementModel`
with the run's estimator vehicle and identified tyre, the default settings'
relaxation), so the floor includes its quasi-static loads, its tyre relaxation and the
truth's sampling; with :func:`~.truth_force_model.truth_force_model` as the force model
only those are left (``bench/estimation.py`` reports both).

The explaining friction is found on a grid (:data:`FRICTION_GRID`): ``|a|`` grows with
friction below the tyres' peaks, so the first grid point where the predicted
``|a|`` reaches the measured one, linearly interpolated. NaN where no friction on the
grid explains the sample (the truth's acceleration beyond what the model gives at the
largest friction, or below what it gives at the smallest).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.force_models import ForceModel
from tire_eucb.estimation.measurement_model import MeasurementModel, StepContext
from tire_eucb.estimation.relaxation import RelaxedSlips
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import state_layout
from tire_eucb.models.eucb import eucb_model
from tire_eucb.simulation.estimator_files import estimator_vehicle
from tire_eucb.simulation.evaluation import EXCITED_UTILISATION, SETTLE_BAND, rms
from tire_eucb.simulation.run import SimulationResult

FloatArray = NDArray[np.float64]

FRICTION_GRID = np.linspace(0.05, 2.0, 391)
"""Friction values searched [-]: 0.005 apart, up to beyond any road's."""


def explaining_friction(
    model: MeasurementModel, context: StepContext, state: FloatArray, index: int, grid: FloatArray = FRICTION_GRID
) -> float:
    """The value of ``state[index]`` at which the predicted channel ``index`` matches ``context.z`` (module docstring).

    Parameters
    ----------
    model : MeasurementModel
        Vehicle-wide layout: state ``(mu_x, mu_y)``, channel 0 a_x, 1 a_y.
    context : StepContext
        The sample, prepared for a filter step.
    state : ndarray
        The states, shape (2,): the one not searched is held at its value here.
    index : int
        0 for mu_x (matched on a_x), 1 for mu_y (on a_y).
    grid : ndarray
        Increasing friction values searched.

    Returns
    -------
    float
        The friction, or NaN if none on the grid explains the sample.
    """
    states = np.tile(np.asarray(state, dtype=np.float64), (grid.size, 1))
    states[:, index] = grid
    gap = np.abs(model.predict(states, context)[:, index]) - abs(float(context.z[index]))
    reached = np.flatnonzero(gap >= 0.0)
    if reached.size == 0 or reached[0] == 0:
        return float("nan")
    i = reached[0]
    return float(grid[i - 1] + (grid[i] - grid[i - 1]) * -gap[i - 1] / (gap[i] - gap[i - 1]))


def friction_floor(result: SimulationResult, force_model: ForceModel = eucb_model) -> FloatArray:
    """The explaining friction of both directions at every truth sample of ``result`` (module docstring).

    Parameters
    ----------
    result : SimulationResult
        The run; its identified tyre and estimator vehicle make the model.
    force_model : ForceModel
        The filter's tyre model (default EUCB).

    Returns
    -------
    ndarray
        Shape (n, 2): mu_x, mu_y per truth sample, NaN where none explains it.
    """
    settings = EstimatorSettings()
    vehicle = estimator_vehicle(result.vehicle, result.tire)
    friction_only = state_layout(
        replace(
            settings, velocity_correlation=0.0, calibrate_radius=False, calibrate_stiffness=False,
            calibrate_accel_bias=False, calibrate_steer_offset=False,
        )
    )  # fmt: skip  # the truth's velocities, radii and steering are exact: (mu_x, mu_y) alone
    model = MeasurementModel(vehicle, result.reference, friction_only, force_model, settings.v_low)
    relaxed = RelaxedSlips(settings.relaxation_longitudinal, settings.relaxation_lateral)
    truth = result.truth
    out = np.full((truth.t.size, 2), np.nan)
    for k in range(truth.t.size):
        context = model.prepare(truth.measurement(k))
        dt = float(truth.t[k] - truth.t[k - 1]) if k else 0.0
        context = context._replace(slips=relaxed.step(context.slips, dt))
        state = np.array([truth.mu_x[k], truth.mu_y[k]])
        out[k] = [explaining_friction(model, context, state, j) for j in (0, 1)]
    return out


@dataclass(frozen=True)
class FloorSummary:
    """The floor of one run over its excited samples, per direction (NaN where never excited)."""

    rms_x: float
    """RMS of explaining minus true mu_x over the explained excited samples [-]."""
    rms_y: float
    outside_x: float
    """Share of the explained excited samples outside ``+-SETTLE_BAND`` [-]."""
    outside_y: float
    unexplained_x: int
    """Excited samples that no friction on the grid explains."""
    unexplained_y: int


def floor_summary(result: SimulationResult, floor: FloatArray) -> FloorSummary:
    """Summarise :func:`friction_floor` of ``result`` over its excited samples (:mod:`.evaluation`)."""
    truth = result.truth
    rms_x, outside_x, unexplained_x = _direction_floor(floor[:, 0], truth.mu_x, truth.utilisation_x)
    rms_y, outside_y, unexplained_y = _direction_floor(floor[:, 1], truth.mu_y, truth.utilisation_y)
    return FloorSummary(rms_x, rms_y, outside_x, outside_y, unexplained_x, unexplained_y)


def _direction_floor(floor: FloatArray, true: FloatArray, utilisation: FloatArray) -> tuple[float, float, int]:
    """RMS, share outside the band and unexplained count of one direction's excited samples."""
    excited = utilisation >= EXCITED_UTILISATION
    error = floor[excited] - true[excited]
    explained = error[np.isfinite(error)]
    outside = float(np.mean(np.abs(explained) > SETTLE_BAND)) if explained.size else float("nan")
    return rms(explained), outside, int(error.size - explained.size)
