"""The goals of issue 18 scored on a simulated drive: false alarms, tracking, honesty, calibration.

Every figure is taken at the estimator's samples (its reports, what the ``friction`` topic
carries), from the second on (the first is the prior, before any measurement), with the
truth held from its last sample at or before each report (:func:`truth_at`).

- **dry minimum**: the lowest reported ``mu_x`` and ``mu_y`` over the samples where every
  wheel's true friction is at least :data:`DRY_FRICTION`. Goal: never below
  :data:`DRY_REPORT_MINIMUM` (a report of low friction on a dry road is a false alarm).
- **tracking after a change** (:func:`track_segment`), per direction: a *segment* runs from a
  change of the true friction (a jump of more than :data:`CHANGE_STEP` between two truth
  samples; the start of the run is the first segment's start, a change from the prior) to the
  next change or the end. Its *onset* is the first sample at which the true tyres use
  :data:`USED_GRIP` of the segment's grip in that direction (utilisation, ``|F| / (mu F_z)``
  averaged over the wheels, :attr:`~tire_eucb.simulation.run.TruthSeries.utilisation_x`). The
  *tracking time* is the time from the onset after which ``|error| <= TRACK_BAND`` holds at
  every sample up to the segment's end (infinite if the last sample is outside); goal at most
  :data:`TRACK_TIME`. The tyres *keep using* the grip at the samples from ``onset +
  TRACK_TIME`` to the segment's end whose utilisation is at least :data:`USED_GRIP`; the RMSE
  over them has the goal :data:`TRACK_RMSE`.
- **per side** (split friction), when the filter has states named ``mu_x_left``, ``mu_x_right``,
  ``mu_y_left``, ``mu_y_right``: each against the mean true friction of that side's wheels,
  scored as a segment over the whole run with that side's utilisation; goal RMSE at most
  :data:`SIDE_RMSE`.
- **coverage**: per direction, the share of samples whose truth lies within the reported
  ``+- 3 sigma`` (the standard deviation of the state the published value comes from); goal at
  least :data:`COVERAGE`.
- **calibration**: each calibration state the filter has (:data:`CALIBRATION_TRUTH` names
  them and says where their truth is) minus its truth, at :data:`CALIBRATION_TIME` (at the
  end of a shorter run); None where the state or its truth does not exist.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tire_eucb.simulation.evaluation import EstimateSeries, rms
from tire_eucb.simulation.run import SimulationResult, TruthSeries
from tire_eucb.vehicle.wheels import FRONT_WHEELS, REAR_WHEELS, Wheel

FloatArray = NDArray[np.float64]

DRY_FRICTION = 0.8
"""True friction from which the road counts as dry [-]."""

DRY_REPORT_MINIMUM = 0.6
"""Lowest report the dry-road goal allows [-]."""

CHANGE_STEP = 0.05
"""Jump of a wheel's true friction between two truth samples that counts as a change [-]."""

USED_GRIP = 0.5
"""Utilisation of the grip from which the tyres count as using it [-]."""

TRACK_BAND = 0.1
"""Error allowed once tracked [-]."""

TRACK_TIME = 1.0
"""Time from the onset within which the estimate must be tracking [s]."""

TRACK_RMSE = 0.05
"""RMSE goal while the tyres keep using the grip [-]."""

SIDE_RMSE = 0.1
"""RMSE goal of each side's friction on split friction [-]."""

COVERAGE = 0.95
"""Share of the samples whose truth must lie within +-3 sigma [-]."""

CALIBRATION_TIME = 60.0
"""Time at which the calibration states are scored [s]."""

LEFT_WHEELS = (Wheel.FL, Wheel.RL)
"""The wheels of the left side."""

RIGHT_WHEELS = (Wheel.FR, Wheel.RR)
"""The wheels of the right side."""


def _radius_truth(wheels: tuple[Wheel, ...]) -> Callable[[SimulationResult], float | None]:
    """The axle's mean true rolling radius over the estimator's (the vehicle file's), None without real-car errors."""

    def value(result: SimulationResult) -> float | None:
        return None if result.errors is None else float(np.mean(result.errors.radius_scale[list(wheels)]))

    return value


def _stiffness_truth(result: SimulationResult) -> float | None:
    """The true slip stiffness over the estimator's tyre file's (the truth's LKX, LKY scale), None without errors."""
    return None if result.errors is None else result.errors.stiffness_scale


def _bias_truth(axis: int) -> Callable[[SimulationResult], float | None]:
    """The accelerometer's bias along ``axis`` (0 x, 1 y), None without real-car errors."""

    def value(result: SimulationResult) -> float | None:
        return None if result.errors is None else float(result.errors.accel_bias[axis])

    return value


def _steer_offset_truth(result: SimulationResult) -> float | None:
    """The offset to add to the measured road-wheel angle: minus the sensor's error, None without errors."""
    return None if result.errors is None else -result.errors.steer_offset


CALIBRATION_TRUTH: Mapping[str, Callable[[SimulationResult], float | None]] = {
    "radius_scale_front": _radius_truth(FRONT_WHEELS),
    "radius_scale_rear": _radius_truth(REAR_WHEELS),
    "kx_scale_front": _stiffness_truth,
    "kx_scale_rear": _stiffness_truth,
    "ky_scale_front": _stiffness_truth,
    "ky_scale_rear": _stiffness_truth,
    "accel_bias_x": _bias_truth(0),
    "accel_bias_y": _bias_truth(1),
    "steer_offset": _steer_offset_truth,
}
"""Calibration state name (:mod:`tire_eucb.estimation.state`) -> its truth from a run's real-car errors
(:class:`~tire_eucb.simulation.real_car_sensors.RealCarErrors`; None: ideal sensors). The accelerometer
bias is the sensor's own, in the IMU's frame; what the mount residue, body pitch and roll add is not in it."""


@dataclass(frozen=True)
class SegmentScore:
    """Tracking of one direction over one segment (module docstring); NaN where the grip was never used."""

    start: float
    """Start of the segment [s]."""
    onset: float
    """First time the tyres use :data:`USED_GRIP` of the grip [s]."""
    track_time: float
    """Time from the onset until ``|error| <= TRACK_BAND`` holds to the segment's end [s]."""
    max_error: float
    """Largest ``|error|`` from ``onset + TRACK_TIME`` to the end [-]."""
    rmse: float
    """RMSE over the samples where the tyres keep using the grip [-]."""
    samples: int
    """Number of those samples."""

    @property
    def met(self) -> bool:
        """Tracked within :data:`TRACK_TIME` and RMSE at most :data:`TRACK_RMSE` (False if never used)."""
        return self.track_time <= TRACK_TIME and self.rmse <= TRACK_RMSE


@dataclass(frozen=True)
class GoalScore:
    """The goals of one run (module docstring)."""

    dry_min_x: float
    """Lowest reported mu_x on the dry road; NaN without a dry sample [-]."""
    dry_min_y: float
    """Lowest reported mu_y on the dry road [-]."""
    changes_x: tuple[SegmentScore, ...]
    """Tracking of mu_x after each change of friction (the run's start excluded)."""
    changes_y: tuple[SegmentScore, ...]
    """Tracking of mu_y after each change."""
    start_x: SegmentScore
    """Tracking of mu_x from the prior, the run's first segment."""
    start_y: SegmentScore
    """Tracking of mu_y from the prior."""
    sides: Mapping[str, SegmentScore]
    """Per-side friction states (``mu_x_left`` ...) scored over the run; empty without them."""
    coverage_x: float
    """Share of samples whose true mu_x is within +-3 sigma; NaN if the series has no std [-]."""
    coverage_y: float
    """The same for mu_y [-]."""
    calibration: Mapping[str, float | None]
    """Calibration state -> error at :data:`CALIBRATION_TIME`; None: no truth; absent: no such state."""


def truth_at(truth_t: FloatArray, values: FloatArray, t: FloatArray) -> FloatArray:
    """``values`` (first axis along ``truth_t``) held from the last truth sample at or before each ``t``."""
    index = np.clip(np.searchsorted(truth_t, t, side="right") - 1, 0, truth_t.size - 1)
    held: FloatArray = values[index]
    return held


def dry_minimum(estimate: FloatArray, wheel_mu: FloatArray) -> float:
    """The lowest ``estimate`` where every wheel's friction (``wheel_mu``, (n, 4)) is dry, the first sample excluded."""
    dry = np.min(wheel_mu, axis=1) >= DRY_FRICTION
    dry[:1] = False
    return float(np.min(estimate[dry])) if dry.any() else math.nan


def coverage(estimate: FloatArray, std: FloatArray, true: FloatArray) -> float:
    """Share of the samples (the first excluded) with ``|estimate - true| <= 3 std``; NaN without samples."""
    inside = np.abs(estimate - true)[1:] <= 3.0 * std[1:]
    return float(inside.mean()) if inside.size else math.nan


def change_starts(t: FloatArray, wheel_mu: FloatArray) -> list[float]:
    """Times at which some wheel's friction (``wheel_mu``, (n, 4)) jumps by more than :data:`CHANGE_STEP`."""
    jumps = np.any(np.abs(np.diff(wheel_mu, axis=0)) > CHANGE_STEP, axis=1)
    return [float(t[k + 1]) for k in np.flatnonzero(jumps)]


def track_segment(
    t: FloatArray, estimate: FloatArray, true: FloatArray, utilisation: FloatArray, start: float, end: float
) -> SegmentScore:
    """Tracking over the samples with ``start <= t < end`` (module docstring), arrays at the same samples."""
    inside = (t >= start) & (t < end)
    inside[:1] = False
    used = inside & (utilisation >= USED_GRIP)
    if not used.any():
        return SegmentScore(start, math.nan, math.nan, math.nan, math.nan, 0)
    onset = float(t[np.argmax(used)])
    after = inside & (t >= onset)
    error = estimate - true
    outside = np.flatnonzero(after & (np.abs(error) > TRACK_BAND))
    last = np.flatnonzero(after)[-1]
    if outside.size == 0:
        track_time = 0.0
    elif outside[-1] == last:
        track_time = math.inf
    else:
        track_time = float(t[outside[-1] + 1] - onset)
    late = after & (t >= onset + TRACK_TIME)
    kept = late & (utilisation >= USED_GRIP)
    max_error = float(np.max(np.abs(error[late]))) if late.any() else math.nan
    return SegmentScore(start, onset, track_time, max_error, rms(error[kept]), int(kept.sum()))


def side_utilisation(truth: TruthSeries, wheels: tuple[Wheel, ...], axis: str) -> FloatArray:
    """Mean over ``wheels`` of ``|F| / (mu F_z)`` in direction ``axis`` (``x`` or ``y``) [-], shape (n,)."""
    force, mu = (truth.fx, truth.wheel_mu_x) if axis == "x" else (truth.fy, truth.wheel_mu_y)
    pick = list(wheels)
    share: FloatArray = np.mean(np.abs(force[:, pick]) / (mu[:, pick] * np.maximum(truth.fz[:, pick], 1.0)), axis=1)
    return share


def goal_score(result: SimulationResult, estimate: EstimateSeries) -> GoalScore:
    """Score an estimate of a run against the goals (module docstring)."""
    truth, t = result.truth, estimate.t
    held = {name: truth_at(truth.t, getattr(truth, name), t) for name in ("mu_x", "mu_y", "wheel_mu_x", "wheel_mu_y")}
    wheel_mu = np.minimum(held["wheel_mu_x"], held["wheel_mu_y"])
    starts = [0.0, *change_starts(truth.t, np.concatenate([truth.wheel_mu_x, truth.wheel_mu_y], axis=1))]
    ends = [*starts[1:], math.inf]
    segments = {}
    for axis, est in (("x", estimate.mu_x), ("y", estimate.mu_y)):
        utilisation = truth_at(truth.t, getattr(truth, f"utilisation_{axis}"), t)
        true = held[f"mu_{axis}"]
        segments[axis] = [track_segment(t, est, true, utilisation, s, e) for s, e in zip(starts, ends, strict=True)]
    sides = {}
    for side, wheels in (("left", LEFT_WHEELS), ("right", RIGHT_WHEELS)):
        for axis in ("x", "y"):
            name = f"mu_{axis}_{side}"
            if name in estimate.states:
                true = np.mean(held[f"wheel_mu_{axis}"][:, list(wheels)], axis=1)
                used = truth_at(truth.t, side_utilisation(truth, wheels, axis), t)
                sides[name] = track_segment(t, estimate.states[name], true, used, 0.0, math.inf)
    covered = [
        math.nan if std is None else coverage(est, std, held[f"mu_{axis}"])
        for axis, est, std in (("x", estimate.mu_x, estimate.std_x), ("y", estimate.mu_y, estimate.std_y))
    ]
    return GoalScore(
        dry_min_x=dry_minimum(estimate.mu_x, wheel_mu),
        dry_min_y=dry_minimum(estimate.mu_y, wheel_mu),
        changes_x=tuple(segments["x"][1:]),
        changes_y=tuple(segments["y"][1:]),
        start_x=segments["x"][0],
        start_y=segments["y"][0],
        sides=sides,
        coverage_x=covered[0],
        coverage_y=covered[1],
        calibration=calibration_errors(result, estimate),
    )


def calibration_errors(result: SimulationResult, estimate: EstimateSeries) -> dict[str, float | None]:
    """Each calibration state the filter has minus its truth at :data:`CALIBRATION_TIME` (module docstring)."""
    if estimate.t.size == 0:
        return {}
    k = min(int(np.searchsorted(estimate.t, CALIBRATION_TIME)), estimate.t.size - 1)
    out: dict[str, float | None] = {}
    for name, truth_of in CALIBRATION_TRUTH.items():
        if name in estimate.states:
            true = truth_of(result)
            out[name] = None if true is None else float(estimate.states[name][k] - true)
    return out
