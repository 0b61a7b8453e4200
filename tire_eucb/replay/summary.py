"""Running statistics of a replay and its text summary (``summary.txt``).

Everything here is a fixed-size accumulator, updated per message: per input
topic the messages, duplicated and out-of-order stamps and gaps (stamp steps
longer than the topic's staleness timeout, the same rule that stops the node's
outputs); per wheel the range of F_x, F_y, F_z and of the slips; per direction
the range of mu and its standard deviation, and how the filter steps went.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tire_eucb.estimation.report import EstimateReport
from tire_eucb.pipeline.config import PipelineConfig
from tire_eucb.pipeline.health import PipelineHealth
from tire_eucb.pipeline.input_table import ROLES
from tire_eucb.pipeline.pipeline import WheelForces
from tire_eucb.replay.scoring import TOLERANCE, Score
from tire_eucb.replay.series import BinnedSeries
from tire_eucb.vehicle.wheels import WHEEL_NAMES

TIMELINE_ROWS = 10
"""Rows of the mu-over-time table of the summary."""


@dataclass
class StampQuality:
    """Stamp problems of one input topic, in bag (log) order."""

    timeout: float
    """A stamp step longer than this is a gap [s]."""
    time_jump: float = math.inf
    """A stamp this much before the last is a jump back (a loop), not an out-of-order one [s]."""
    messages: int = 0
    duplicated: int = 0
    out_of_order: int = 0
    jumps_back: int = 0
    gaps: int = 0
    longest_gap: float = 0.0
    longest_gap_at: float = 0.0
    last: int | None = None

    def add(self, stamp_ns: int) -> None:
        """Count one message's stamp [ns]."""
        self.messages += 1
        last = self.last
        if last is not None:
            if stamp_ns == last:
                self.duplicated += 1
                return
            if stamp_ns < last - self.time_jump * 1e9:
                self.jumps_back += 1  # the stamps start again from here
                self.last = stamp_ns
                return
            if stamp_ns < last:
                self.out_of_order += 1
                return
            step = (stamp_ns - last) * 1e-9
            if step > self.timeout:
                self.gaps += 1
                if step > self.longest_gap:
                    self.longest_gap, self.longest_gap_at = step, last * 1e-9
        self.last = stamp_ns


@dataclass
class Extremes:
    """Running minimum and maximum per channel."""

    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def empty(cls, n: int) -> Extremes:
        """``n`` channels, nothing seen yet."""
        return cls(np.full(n, np.inf), np.full(n, -np.inf))

    def add(self, values: np.ndarray) -> None:
        """One sample of every channel."""
        np.minimum(self.lo, values, out=self.lo)
        np.maximum(self.hi, values, out=self.hi)


@dataclass
class ReplayStatistics:
    """What the summary reports, accumulated per message (module docstring)."""

    timeouts: dict[str, float]
    time_jump: float = math.inf
    quality: dict[str, StampQuality] = field(default_factory=dict)
    forces: int = 0
    force_range: Extremes = field(default_factory=lambda: Extremes.empty(12))
    slip_range: Extremes = field(default_factory=lambda: Extremes.empty(8))
    steps: int = 0
    updated: int = 0
    frozen: int = 0
    gated: int = 0
    standstill: int = 0
    mu_range: Extremes = field(default_factory=lambda: Extremes.empty(2))
    excitation_total: np.ndarray = field(default_factory=lambda: np.zeros(2))
    excitation_max: np.ndarray = field(default_factory=lambda: np.zeros(2))
    last_estimate: EstimateReport | None = None
    last_std: tuple[float, float] = (math.nan, math.nan)

    def __post_init__(self) -> None:
        self.quality = {role: StampQuality(self.timeouts[role], self.time_jump) for role in ROLES}

    def add_forces(self, forces: WheelForces) -> None:
        """One force output."""
        self.forces += 1
        self.force_range.add(np.concatenate((forces.fx, forces.fy, forces.fz)))
        self.slip_range.add(np.concatenate((np.abs(forces.kappa), np.abs(forces.alpha))))

    def add_estimate(self, report: EstimateReport, std: tuple[float, float], excitation: tuple[float, float]) -> None:
        """One filter step, with its published-direction std and excitation (:func:`.outputs.split_estimate`)."""
        self.steps += 1
        self.updated += report.updated
        self.frozen += report.frozen
        self.gated += report.gated
        self.standstill += report.standstill
        self.mu_range.add(np.array([report.mu_x, report.mu_y]))
        self.excitation_total += excitation
        np.maximum(self.excitation_max, excitation, out=self.excitation_max)
        self.last_estimate = report
        self.last_std = std


@dataclass(frozen=True)
class ReplayFacts:
    """What the summary says besides the statistics."""

    bag: str
    params: str
    calibration: str
    """What became of ``calibration_file`` (:func:`calibration_note`)."""
    status: str
    """``complete``, ``interrupted ...`` or ``stopped early: ...``."""
    bag_seconds: float
    """Input time processed [s]: the span of the accepted stamps, time jumps left out."""
    counts: dict[str, int]
    """Messages read per role."""
    warnings: list[str]
    health: PipelineHealth
    score: Score | None
    outputs: str
    stretches: int = 1
    """Stretches of input time between the time jumps the pipeline took."""


def _fmt(value: float | None, spec: str = ".3f") -> str:
    return "-" if value is None or not math.isfinite(value) else format(value, spec)


def _inputs_lines(stats: ReplayStatistics, health: PipelineHealth, t0: float) -> list[str]:
    lines = ["inputs (stamp problems in bag order, t since the first input stamp; drops by the pipeline, as the "
             "live node drops them):"]  # fmt: skip
    for role in ROLES:
        q = stats.quality[role]
        status = health.inputs.get(role)
        dropped = ", ".join(f"{k} {v}" for k, v in status.dropped.items()) if status and status.dropped else "none"
        gap = f", longest {q.longest_gap:.3f} s after t = {q.longest_gap_at - t0:.3f} s" if q.gaps else ""
        jumps = f", {q.jumps_back} jumps back" if q.jumps_back else ""
        lines.append(
            f"  {role:12s} {q.messages} messages, {q.duplicated} duplicated and {q.out_of_order} out-of-order stamps"
            f"{jumps}, {q.gaps} gaps > {q.timeout:g} s{gap}; dropped: {dropped}"
        )
    if health.resets:
        lines.append(
            f"  the stamps jumped back {health.resets} times (a loop or a restart): the filter started again each "
            "time; times below are stamps, so the passes overlap"
        )
    return lines


def _forces_lines(stats: ReplayStatistics, health: PipelineHealth) -> list[str]:
    withheld = ", ".join(f"{k} {v}" for k, v in health.forces_withheld.items()) or "none"
    lines = [f"forces: {stats.forces} outputs; withheld: {withheld}"]
    if stats.forces:
        lo, hi = stats.force_range.lo, stats.force_range.hi
        slip = stats.slip_range.hi
        lines.append(
            "  wheel   Fx min..max [N]       Fy min..max [N]       Fz min..max [N]    |kappa| max  |alpha| max"
        )
        for i, w in enumerate(WHEEL_NAMES):
            lines.append(
                f"  {w:5s} {lo[i]:9.0f} ..{hi[i]:8.0f}   {lo[4 + i]:9.0f} ..{hi[4 + i]:8.0f}   "
                f"{lo[8 + i]:8.0f} ..{hi[8 + i]:8.0f}   {slip[i]:10.4f}   {math.degrees(slip[4 + i]):8.2f} deg"
            )
    return lines


def _friction_lines(stats: ReplayStatistics, friction: BinnedSeries) -> list[str]:
    n = stats.steps
    if not n:
        return ["friction: no filter step"]
    pct = {k: 100.0 * getattr(stats, k) / n for k in ("updated", "frozen", "gated", "standstill")}
    last = stats.last_estimate
    assert last is not None
    mean_exc = stats.excitation_total / n
    lines = [
        f"friction: {n} filter steps: updated {pct['updated']:.1f} %, frozen (not excited) {pct['frozen']:.1f} %, "
        f"gated {pct['gated']:.1f} %, standstill {pct['standstill']:.1f} %",
        f"  final  mu_x {last.mu_x:.3f} +- {2 * stats.last_std[0]:.3f}, mu_y {last.mu_y:.3f} +- "
        f"{2 * stats.last_std[1]:.3f} (2 sigma); range mu_x {stats.mu_range.lo[0]:.3f}..{stats.mu_range.hi[0]:.3f}, "
        f"mu_y {stats.mu_range.lo[1]:.3f}..{stats.mu_range.hi[1]:.3f}",
        f"  excitation x mean {mean_exc[0]:.2f} max {stats.excitation_max[0]:.2f}, "
        f"y mean {mean_exc[1]:.2f} max {stats.excitation_max[1]:.2f}",
        "  time [s]   mu_x +- 2 sigma    mu_y +- 2 sigma    excitation x, y",
    ]
    t, _, _, mean = friction.arrays()
    rows = np.unique(np.linspace(0, len(t) - 1, min(TIMELINE_ROWS, len(t))).round().astype(int))
    c = friction.channel
    for k in rows:
        m = mean[k]
        lines.append(
            f"  {t[k] - friction.t0:8.2f}   {m[c('mu_x')]:.3f} +- {2 * m[c('std_x')]:.3f}     {m[c('mu_y')]:.3f} +- "
            f"{2 * m[c('std_y')]:.3f}     {m[c('excitation_x')]:.2f}, {m[c('excitation_y')]:.2f}"
        )
    return lines


def _settle_text(times: list[float | None], steps: list[float]) -> str:
    if not times:
        return "no step"
    return ", ".join(
        f"{'not settled' if s is None else f'{s:.2f} s'} (step at {t:.2f} s)" for s, t in zip(times, steps, strict=True)
    )


def score_lines(score: Score, t0: float) -> list[str]:
    """The truth-score part of the summary; stamps relative to ``t0`` [s]."""
    steps = [t - t0 for t in score.step_times]
    lines = [
        f"truth score ({score.steps_scored} filter steps with truth):",
        f"  RMSE mu_x {_fmt(score.rmse_mu_x)} (excited steps {_fmt(score.rmse_mu_x_excited)}), "
        f"mu_y {_fmt(score.rmse_mu_y)} (excited steps {_fmt(score.rmse_mu_y_excited)})",
        f"  settle time to +-{TOLERANCE:g}: mu_x {_settle_text(score.settle_x, steps)}; "
        f"mu_y {_settle_text(score.settle_y, steps)}",
    ]
    if score.forces_matched:
        f = score.rmse_force
        lines.append(
            f"  force RMSE over {score.forces_matched} matched stamps: Fx {_fmt(f['fx'], '.0f')} N, "
            f"Fy {_fmt(f['fy'], '.0f')} N, Fz {_fmt(f['fz'], '.0f')} N"
        )
    return lines


def summary_text(facts: ReplayFacts, stats: ReplayStatistics, friction: BinnedSeries) -> str:
    """The whole summary (module docstring), ending in a newline."""
    counts = ", ".join(f"{role} {n}" for role, n in facts.counts.items()) or "none"
    jumps = f" in {facts.stretches} stretches (the time jumps between them not counted)" if facts.stretches > 1 else ""
    lines = [
        f"tire-eucb replay of {facts.bag}",
        f"status: {facts.status}",
        f"parameters: {facts.params}",
        f"calibration: {facts.calibration}",
        f"processed {facts.bag_seconds:.2f} s of input time{jumps}; messages read: {counts}",
        *_inputs_lines(stats, facts.health, friction.t0),
        *_forces_lines(stats, facts.health),
        *_friction_lines(stats, friction),
    ]
    if facts.score is not None:
        lines += score_lines(facts.score, friction.t0)
    lines += [f"warning: {w}" for w in facts.warnings]
    lines.append(f"outputs: {facts.outputs}")
    return "\n".join(lines) + "\n"


def calibration_note(config: PipelineConfig) -> str:
    """One line on ``calibration_file``: none given, not there yet, or read (when learned, the values)."""
    path, calibration = config.calibration_file, config.calibration
    if path is None:
        return "none (calibration_file is empty)"
    if calibration is None:
        return f"{path} is not there yet: the calibration states start from their priors"
    values = ", ".join(f"{name} {value:.5g}" for name, (value, _) in calibration.states.items())
    return f"{path}, learned {calibration.learned.isoformat()}: {values or 'no state'}"
