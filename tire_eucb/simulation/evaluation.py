"""Scoring a friction estimator on a simulated drive.

:func:`run_pipeline` feeds a run's sensor messages, in stamp order, to the
:class:`~tire_eucb.pipeline.pipeline.Pipeline` the node and the replay use (with the
run's matching vehicle and identified tyre) and collects the friction it reports
at each filter step. The metrics compare that with the truth (:mod:`.run`):

- **excited**: a sample is excited in a direction when the true tyres' utilisation
  in that direction (:attr:`TruthSeries.utilisation_x`, ``_y``) is at least
  :data:`EXCITED_UTILISATION`, where a brush tyre's force starts to depend on friction
  (the estimator's own threshold, :mod:`tire_eucb.estimation.excitation`, is at about
  the same utilisation). The *excited window* of a direction is from its first excited
  sample to the end of the run, or to a friction step and again from the first excited
  sample after it.
- **RMSE**: of ``mu_est - mu_true`` over the excited samples, per direction, and pooled
  over both directions' excited samples.
- **settling time**: from the start of an excited window to the first time after which
  ``|mu_est - mu_true| <= SETTLE_BAND`` holds at every later excited sample of the
  window; infinite if it never does.
- **false move**: the largest ``|mu_est(t) - mu_est(t_0)|`` over the run, t_0 its
  first filter step: what the estimate did without cause (for ``cruise``).
- **published RMSE**: of ``mu_est - mu_true`` in both directions over every sample from
  the first excited one (either direction) to the end: what the estimate on the topic is
  worth to its user, the direction that is not excited included (mu_y in a straight stop).
  Not a goal of issue 4; it shows what the excited-only RMSE does not.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from tire_eucb.models.brush_tire import write_brush_tire
from tire_eucb.pipeline.config import pipeline_config, vehicle_parameters
from tire_eucb.pipeline.imu_frame import StaticTransform
from tire_eucb.pipeline.pipeline import Pipeline
from tire_eucb.simulation.estimator_files import estimator_vehicle
from tire_eucb.simulation.imu_model import BASE_FRAME, IMU_FRAME
from tire_eucb.simulation.run import SimulationResult
from tire_eucb.simulation.truth_force_model import truth_force_model
from tire_eucb.simulation.truth_tire import TruthTire

FloatArray = NDArray[np.float64]

EXCITED_UTILISATION = 0.3
"""Utilisation of the true tyres from which a direction counts as excited [-]."""

SETTLE_BAND = 0.05
"""Band of the settling time [-]."""

TRUTH_TYRE = "truth"
"""The ``force_model`` of :func:`run_pipeline` that gives the filter the simulator's own tyre."""


@dataclass(frozen=True)
class EstimateSeries:
    """The estimator's friction at each filter step."""

    t: FloatArray
    """Time since the run's start [s]."""
    mu_x: FloatArray
    """Longitudinal friction estimate [-]."""
    mu_y: FloatArray
    """Lateral friction estimate [-]."""
    std_x: FloatArray | None = None
    """Standard deviation of the state ``mu_x`` comes from (the least of the mu_x states) [-]; None: not kept."""
    std_y: FloatArray | None = None
    """Standard deviation of the state ``mu_y`` comes from [-]; None: not kept."""
    states: Mapping[str, FloatArray] = field(default_factory=dict)
    """Every state of the filter by its name (friction and any other), after each step."""
    state_stds: Mapping[str, FloatArray] = field(default_factory=dict)
    """Their standard deviations, by name."""


def run_pipeline(
    result: SimulationResult,
    force_model: str = "eucb",
    overrides: dict[str, object] | None = None,
    tf_static: bool = True,
) -> EstimateSeries:
    """Feed a run's messages to the pipeline and collect its estimates (module docstring).

    Parameters
    ----------
    result : SimulationResult
        The run.
    force_model : str
        ``eucb``, ``daucb`` or ``dugoff``: the filter's measurement model; or
        :data:`TRUTH_TYRE`, the simulator's own tyre (:mod:`.truth_force_model`, a diagnostic).
    overrides : dict, optional
        Further node parameters (``estimator.*``).
    tf_static : bool
        With the real-car sensors, give the pipeline the IMU's mount as the bag's /tf_static does
        (False: the mount unknown, as ``simulate --no-tf-static``).

    Returns
    -------
    EstimateSeries
        With the standard deviations and every state of the filter by name.
    """
    with tempfile.TemporaryDirectory() as folder:
        tire_file = Path(folder) / "tire.yaml"
        write_brush_tire(result.reference, tire_file)
        values = {
            "tire_file": str(tire_file),
            "force_model": "eucb" if force_model == TRUTH_TYRE else force_model,
            **vehicle_parameters(estimator_vehicle(result.vehicle, result.tire)),
        }
        pipeline = Pipeline(pipeline_config({**values, **(overrides or {})}))
    if result.errors is not None and tf_static:
        x, y, z, w = (float(v) for v in result.errors.mount.as_quat())
        pipeline.add_static_transform(StaticTransform(BASE_FRAME, IMU_FRAME, (x, y, z, w)))
    if force_model == TRUTH_TYRE:
        stiffness = 1.0 if result.errors is None else result.errors.stiffness_scale
        pipeline.estimator.model.force_model = truth_force_model(TruthTire(result.tire, stiffness), result.reference)
    estimator = pipeline.estimator
    names = estimator.layout.names
    t, mu_x, mu_y, std_x, std_y, states, stds = [], [], [], [], [], [], []
    for message in result.samples:
        estimate = pipeline.process(message).estimate
        if estimate is not None:
            t.append(estimate.t - result.epoch)
            mu_x.append(estimate.mu_x)
            mu_y.append(estimate.mu_y)
            std_x.append(_published_std(estimate.mu, estimate.std, estimate.mu_x_states))
            std_y.append(_published_std(estimate.mu, estimate.std, estimate.mu_y_states))
            states.append(estimator.x.copy())
            stds.append(np.sqrt(estimator.P.diagonal()))
    state_values = np.array(states).reshape(len(t), len(names))
    spreads = np.array(stds).reshape(len(t), len(names))
    return EstimateSeries(
        np.array(t), np.array(mu_x), np.array(mu_y), np.array(std_x), np.array(std_y),
        {name: state_values[:, i] for i, name in enumerate(names)},
        {name: spreads[:, i] for i, name in enumerate(names)},
    )  # fmt: skip


def _published_std(mu: FloatArray, std: FloatArray, states: tuple[int, ...]) -> float:
    """The standard deviation of the state whose value is published: the least of ``states`` (EstimateReport)."""
    own = min(states, key=lambda i: float(mu[i]))
    return float(std[own])


@dataclass(frozen=True)
class Score:
    """The metrics of one run (module docstring); NaN where a direction was never excited."""

    rmse: float
    """Pooled RMSE over the excited samples of both directions [-]."""
    rmse_x: float
    rmse_y: float
    settle: float
    """Largest settling time of the excited windows that start the run (either direction) [s]."""
    settle_after_step: float
    """Largest settling time of the windows after the friction step [s]; NaN without a step."""
    false_move: float
    """Largest move of the estimate from its first value, either direction [-]."""
    excited_fraction: float
    """Share of the samples excited in some direction [-]."""
    rmse_published: float
    """RMSE of both directions over every sample from the first excited one on [-]; NaN if none is."""


def score(
    result: SimulationResult, estimate: EstimateSeries, excited_utilisation: float = EXCITED_UTILISATION
) -> Score:
    """Compare an estimate with the truth of its run (module docstring).

    ``excited_utilisation`` is the utilisation from which a sample counts as excited; the
    goals of issue 4 are scored at the default, :data:`EXCITED_UTILISATION`, and a higher
    one shows what the score would be where friction is more readable (the benchmark's
    diagnostics).
    """
    truth = result.truth
    step = result.scenario.step_time
    errors: list[FloatArray] = []
    settles: list[float] = []
    settles_step: list[float] = []
    per_direction: list[float] = []
    published: list[FloatArray] = []
    excited_any = np.zeros(truth.t.size, dtype=bool)
    for est, true, utilisation in ((estimate.mu_x, truth.mu_x, truth.utilisation_x),
                                   (estimate.mu_y, truth.mu_y, truth.utilisation_y)):  # fmt: skip
        excited = utilisation >= excited_utilisation
        excited_any |= excited
        error = np.interp(truth.t, estimate.t, est) - true
        error[truth.t < estimate.t[0]] = np.nan
        published.append(error)
        mask = excited & np.isfinite(error)
        errors.append(error[mask])
        per_direction.append(rms(error[mask]))
        windows = [(0.0, math.inf)] if step is None else [(0.0, step), (step, math.inf)]
        for i, (start, end) in enumerate(windows):
            inside = mask & (truth.t >= start) & (truth.t < end)
            if inside.any():
                (settles if i == 0 else settles_step).append(_settling(truth.t[inside], error[inside]))
    moves = [np.max(np.abs(m - m[0])) for m in (estimate.mu_x, estimate.mu_y)]
    after = truth.t >= truth.t[np.argmax(excited_any)] if excited_any.any() else np.zeros(truth.t.size, dtype=bool)
    shown = np.concatenate([e[after] for e in published])
    return Score(
        rmse=rms(np.concatenate(errors)),
        rmse_x=per_direction[0],
        rmse_y=per_direction[1],
        settle=max(settles, default=math.nan),
        settle_after_step=max(settles_step, default=math.nan) if step is not None else math.nan,
        false_move=float(max(moves)),
        excited_fraction=float(excited_any.mean()),
        rmse_published=rms(shown[np.isfinite(shown)]),
    )


def rms(x: FloatArray) -> float:
    """Root mean square of ``x``; NaN if it is empty."""
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan


def _settling(t: FloatArray, error: FloatArray) -> float:
    """Time from ``t[0]`` after which ``|error| <= SETTLE_BAND`` at every later sample; inf if never."""
    outside = np.flatnonzero(np.abs(error) > SETTLE_BAND)
    if outside.size == 0:
        return 0.0
    last = outside[-1]
    if last == t.size - 1:
        return math.inf
    return float(t[last + 1] - t[0])
