"""Replay of one bag: its inputs through the node's pipeline in bag time, outputs written as it goes.

The messages are fed to :class:`~tire_eucb.pipeline.pipeline.Pipeline` in log-time
order, the order a live node receives them, with their header stamps as the
pipeline's time; so the filter steps exactly where the node's would. Each output
goes straight to the files (:mod:`.outputs`); only bounded series for the report
(:mod:`.series`) and running statistics (:mod:`.summary`, :mod:`.scoring`) stay in
memory, so a bag of any length replays in the same memory.

Parameters: ``--params FILE``; without it the bag folder's ``params.yaml`` (what
``tire-eucb simulate`` writes beside its bag); without that the shipped defaults.

Ctrl-C or SIGTERM (or ``stop()`` returning True) ends the loop after the message at hand;
what was processed is written completely and the summary says "interrupted". A bag that gives no
force output at all is an error (:class:`~tire_eucb.errors.BagError`) and leaves
no output files. The output folder follows :mod:`tire_eucb.output_rule`: locked for
the run, written through a staging folder of the run's own, never one of the inputs.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tire_eucb.bag.reader import BagReader, BagRecord, TruthForce, TruthFriction
from tire_eucb.errors import BagError
from tire_eucb.output_rule import OutputFolder
from tire_eucb.package_files import shipped_file
from tire_eucb.pipeline.config import PipelineConfig, pipeline_config
from tire_eucb.pipeline.diagnostics import diagnostic_statuses
from tire_eucb.pipeline.health import PipelineHealth, reason_kind
from tire_eucb.pipeline.input_table import ROLES
from tire_eucb.pipeline.parameters import as_number, read_params_file
from tire_eucb.pipeline.pipeline import Fed, Pipeline
from tire_eucb.progress import ProgressBar
from tire_eucb.replay.outputs import FORCES_CSV, FRICTION_CSV, PARTIAL, RESULTS_BAG, ReplayOutputs, split_estimate
from tire_eucb.replay.report_figure import REPORT_PNG, draw_report
from tire_eucb.replay.scoring import Score, TruthScorer, excited
from tire_eucb.replay.series import BinnedSeries
from tire_eucb.replay.summary import ReplayFacts, ReplayStatistics, calibration_note, summary_text
from tire_eucb.vehicle.wheels import WHEEL_NAMES

SUMMARY_TXT = "summary.txt"

OUTPUT_FILES = (RESULTS_BAG, FORCES_CSV, FRICTION_CSV, REPORT_PNG, SUMMARY_TXT)
"""The files a replay writes into its output folder."""

SHIPPED_PARAMS = "config/params.yaml"
"""The node's parameter file as shipped: the defaults."""

BAG_PARAMS = "params.yaml"
"""Parameter file looked for in the bag folder when ``--params`` is not given."""

FORCE_CHANNELS = tuple(f"{q}_{w}" for q in ("fx", "fy", "fz", "kappa", "alpha") for w in WHEEL_NAMES)
FRICTION_CHANNELS = ("mu_x", "mu_y", "std_x", "std_y", "excitation_x", "excitation_y")
TRUTH_CHANNELS = ("mu_x", "mu_y")

_CHECK_EVERY = 500
"""Messages between two progress redraws and stop checks."""


@dataclass(frozen=True)
class ReplayResult:
    """What one replay did."""

    bag: Path
    """The bag."""
    out: Path
    """Its output folder."""
    interrupted: bool
    """Stopped by Ctrl-C or a stop request."""
    summary: str
    """The text of ``summary.txt``."""
    row: dict[str, str] = field(default_factory=dict)
    """Its line of the several-bags summary table."""
    score: Score | None = None
    """The score against the bag's truth topics, None without them."""
    t0: float = 0.0
    """The first input stamp [s], the origin of the summary's times."""


def replay_config(bag: Path, params: Path | None) -> tuple[PipelineConfig, str]:
    """The pipeline configuration and a sentence saying where it came from (module docstring)."""
    if params is None:
        folder = bag if bag.is_dir() else bag.parent
        if (folder / BAG_PARAMS).is_file():
            params = folder / BAG_PARAMS
            source = f"{params} (found in the bag folder)"
        else:
            params = shipped_file(SHIPPED_PARAMS)
            source = f"{params} (the shipped defaults: no --params, no params.yaml in the bag folder)"
    else:
        source = str(params)
    return pipeline_config(read_params_file(params), str(params)), source


class ProcessedSpan:
    """The input time processed: the span of the accepted stamps, stretch by stretch.

    A stamp more than ``time_jump`` from the last one (a bag loop, a pause in the
    recording that the pipeline took as a jump) starts a new stretch; the jump
    between two stretches is not input time. A dropped or held stamp (one wild
    stamp, say) is not added, so it cannot make the span.
    """

    def __init__(self, time_jump: float) -> None:
        self.time_jump = time_jump
        self.stretches = 0
        """Stretches so far: 1 for a bag without a time jump."""
        self.last = 0.0
        """The latest accepted stamp of the current stretch [s]."""
        self._start = 0.0
        self._closed = 0.0

    def add(self, stamp: float) -> None:
        """Count an accepted stamp."""
        if self.stretches and abs(stamp - self.last) <= self.time_jump:
            self.last = max(self.last, stamp)
            return
        self._closed += self.last - self._start
        self.stretches += 1
        self._start = self.last = stamp

    @property
    def seconds(self) -> float:
        """The processed input time [s]: the stretches' spans summed."""
        return self._closed + self.last - self._start


class _Replay:
    """The loop's state: pipeline, outputs, statistics, series."""

    def __init__(self, config: PipelineConfig, outputs: ReplayOutputs, span: float) -> None:
        self.config = config
        self.pipeline = Pipeline(config)
        self.outputs = outputs
        self.span = span
        self.stats = ReplayStatistics(dict(config.timeouts), config.time_jump)
        self.scorer = TruthScorer()
        self.t0: float | None = None
        self.processed = ProcessedSpan(config.time_jump)
        self.period = as_number(config.values["diagnostics.period"])
        self.next_diagnostics: float | None = None
        self.previous_health: PipelineHealth | None = None
        self.series: dict[str, BinnedSeries] = {}
        self.imu_notes: dict[str, tuple[str, int]] = {}
        """What the IMU's messages showed (:attr:`StepResult.warnings`) by kind: the first text and how often."""

    def _start(self, t: float) -> None:
        self.t0 = t
        self.series = {
            "forces": BinnedSeries(FORCE_CHANNELS, t, self.span),
            "friction": BinnedSeries(FRICTION_CHANNELS, t, self.span),
            "truth": BinnedSeries(TRUTH_CHANNELS, t, self.span),
        }
        self.next_diagnostics = t + self.period

    def input(self, record: BagRecord) -> None:
        """Feed the next input record of the bag to the pipeline and write what it lets through."""
        for fed in self.pipeline.feed(record.value, record, record.child_frame_id):  # type: ignore[arg-type]
            self._write(fed)

    def finish(self) -> None:
        """Write what the pipeline still held (the bag's end)."""
        for fed in self.pipeline.flush():
            self._write(fed)
        self.pipeline.end_of_input()

    def _write(self, fed: Fed[BagRecord]) -> None:
        record, result = fed.source, fed.result
        value, stamp_ns, log_time = record.value, record.stamp_ns, record.log_time
        stamp = value.stamp
        if self.t0 is None:
            self._start(stamp)
        self.stats.quality[fed.role].add(stamp_ns)
        for warning in result.warnings:
            kind = reason_kind(warning)
            first, count = self.imu_notes.get(kind, (warning, 0))
            self.imu_notes[kind] = (first, count + 1)
        forces = result.forces
        if forces is not None:
            self.outputs.write_forces(forces, stamp_ns, log_time)
            self.stats.add_forces(forces)
            self.scorer.add_forces(forces, stamp_ns)
            self.series["forces"].add(stamp, [*forces.fx, *forces.fy, *forces.fz, *forces.kappa, *forces.alpha])
        report = self.pipeline.run_filter()
        if report is not None:
            split = split_estimate(report)
            self.outputs.write_estimate(report, split, stamp_ns, log_time, self.pipeline.body_frame)
            std_x, std_y, exc_x, exc_y = split
            self.stats.add_estimate(report, (std_x, std_y), (exc_x, exc_y))
            self.scorer.add_estimate(
                stamp, report.mu_x, report.mu_y, excited(report.observed, report.mu_x_states),
                excited(report.observed, report.mu_y_states),
            )  # fmt: skip
            self.series["friction"].add(stamp, [report.mu_x, report.mu_y, std_x, std_y, exc_x, exc_y])
        if result.dropped is None and not result.held:
            self.processed.add(stamp)
        self._diagnostics(stamp, stamp_ns, log_time)

    def _diagnostics(self, now: float, stamp_ns: int, log_time: int) -> None:
        due = self.next_diagnostics
        assert due is not None
        if now < due - 2 * self.period:
            self.next_diagnostics = now + self.period
            return
        if now < due:
            return
        self.next_diagnostics = due + self.period * (math.floor((now - due) / self.period) + 1.0)  # O(1) on a jump
        health = self.pipeline.health(now)
        self.outputs.write_diagnostics(diagnostic_statuses(health, self.config, self.previous_health), stamp_ns,
                                       log_time)  # fmt: skip
        self.previous_health = health

    def truth(self, value: object, stamp_ns: int) -> None:
        if isinstance(value, TruthFriction):
            self.scorer.add_truth(value)
            if self.t0 is not None:
                self.series["truth"].add(value.stamp, [value.mu_x, value.mu_y])
        elif isinstance(value, TruthForce):
            self.scorer.add_truth_force(value, stamp_ns)


def missing_inputs(reader: BagReader) -> str | None:
    """Why the bag cannot give forces (an input role without a usable topic), None if it can."""
    missing = [role for role in ROLES if not reader.present(role)]
    if not missing:
        return None
    names = ", ".join(reader.topics[role] for role in missing)
    present = ", ".join(f"{t} ({m})" for t, m in sorted(reader.bag_topics.items())) or "none"
    skipped = "".join(f"; {w}" for w in reader.warnings if "expected" in w)
    return (
        f"{reader.path}: no usable {names}: the forces need {', '.join(ROLES[:-1])} and {ROLES[-1]} "
        f"(remap with --topic ROLE=NAME); topics in the bag: {present}{skipped}"
    )


def replay_bag(
    bag: str | Path,
    out: str | Path,
    params: str | Path | None = None,
    topics: Mapping[str, str] | None = None,
    *,
    progress: bool = False,
    stop: Callable[[], bool] | None = None,
) -> ReplayResult:
    """Replay one bag into ``out`` (module docstring).

    Parameters
    ----------
    bag : str or Path
        Bag folder, ``.mcap`` or ``.db3`` file.
    out : str or Path
        Output folder; made if missing; the five output files replace their namesakes, nothing else is touched.
    params : str or Path, optional
        Node parameter file.
    topics : mapping, optional
        Role to bag topic (:func:`~tire_eucb.bag.reader.parse_topic_remaps`).
    progress : bool
        Draw a progress bar on standard error (when it is a terminal).
    stop : callable, optional
        Polled every few hundred messages; True ends the replay as Ctrl-C does.

    Returns
    -------
    ReplayResult

    Raises
    ------
    BagError
        If the bag cannot be read, lacks an input topic, or gives no force output.
    ParameterError
        On a bad parameter file.
    """
    bag, out = Path(bag), Path(out)
    params_path = None if params is None else Path(params)
    config, params_source = replay_config(bag, params_path)
    folder = bag if bag.is_dir() else bag.parent
    inputs = [("bag", bag), ("--params", params_path), ("the bag's parameter file", folder / BAG_PARAMS)]
    with BagReader(bag, topics) as reader:
        problem = missing_inputs(reader)
        if problem is not None:
            raise BagError(problem)
        span = reader.duration * 1e-9 or 60.0
        with (
            _DeferredInterrupt() as ctrl_c,
            OutputFolder(out, inputs=inputs, label=PARTIAL, files=OUTPUT_FILES) as staged,
        ):
            outputs = ReplayOutputs(staged.staging, config.wheel_frames)
            state = _Replay(config, outputs, span)
            transforms = reader.static_transforms()
            for transform in transforms:
                state.pipeline.add_static_transform(transform)
            state.pipeline.tf_static = "read from the bag" if transforms else "none in the bag"
            bar = ProgressBar(f"replay {bag.name}") if progress else None
            start, last_draw = reader.start_time, 0.0
            try:
                for i, record in enumerate(reader.records()):
                    if record.role in ROLES:
                        state.input(record)
                    else:
                        state.truth(record.value, record.stamp_ns)
                    if ctrl_c.requested:
                        break
                    if i % _CHECK_EVERY == 0:
                        if stop is not None and stop():
                            ctrl_c.requested = True
                            break
                        if bar is not None and i and time.monotonic() - last_draw > 0.2:
                            last_draw = time.monotonic()
                            bar.update((record.log_time - start) * 1e-9 / span)
                state.finish()
            except BaseException:
                outputs.close()
                raise
            finally:
                if bar is not None:
                    bar.close()
            if state.stats.forces == 0:
                outputs.close()
                raise BagError(_nothing_processed(reader, state, ctrl_c.requested))
            return _finish(bag, out, reader, state, params_source, ctrl_c.requested)


class _DeferredInterrupt:
    """Ctrl-C (SIGINT) and SIGTERM set :attr:`requested` instead of ending the process, in the main thread.

    The loop checks it after each message, so every message is processed and
    written whole, and the files are finished even if the signal comes again.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.requested = False
        self._previous: dict[int, Any] = {}

    def _handle(self, signum: int, frame: object) -> None:
        self.requested = True

    def __enter__(self) -> _DeferredInterrupt:
        if threading.current_thread() is threading.main_thread():
            self._previous = {s: signal.signal(s, self._handle) for s in self.SIGNALS}
        return self

    def __exit__(self, *exc: object) -> None:
        for signum, previous in self._previous.items():
            signal.signal(signum, previous)


def _nothing_processed(reader: BagReader, state: _Replay, interrupted: bool) -> str:
    if interrupted:
        return f"{reader.path}: interrupted before the first force output; nothing written"
    health = state.pipeline.health(state.processed.last)
    why = [f"withheld: {k} {n}" for k, n in health.forces_withheld.items()]
    why += [f"{t} dropped: {k} {n}" for t, s in health.inputs.items() for k, n in s.dropped.items()]
    if reader.stopped:
        why.append(reader.stopped)
    detail = "; ".join(why) or "no wheel-speed message with the configured joint names"
    return f"{reader.path}: no force output ({detail}); nothing written"


def _finish(
    bag: Path, out: Path, reader: BagReader, state: _Replay, params_source: str, interrupted: bool
) -> ReplayResult:
    t0 = state.t0 if state.t0 is not None else 0.0
    processed = state.processed.seconds
    if interrupted:
        status = f"interrupted after {processed:.1f} s of {state.span:.1f} s; the outputs hold what was processed"
    elif reader.stopped:
        status = f"stopped early: {reader.stopped}"
    else:
        status = "complete"
    score = state.scorer.result() if state.scorer.has_friction_truth or state.scorer.has_force_truth else None
    names = f"{RESULTS_BAG}, {FORCES_CSV}, {FRICTION_CSV}, {REPORT_PNG}, {SUMMARY_TXT} in {out}"
    facts = ReplayFacts(
        bag=str(bag),
        params=params_source,
        calibration=calibration_note(state.pipeline.config),
        status=status,
        bag_seconds=processed,
        stretches=state.processed.stretches,
        counts=dict(reader.counts),
        warnings=[
            *reader.warnings,
            *(f"{text}{f' ({n} messages)' if n > 1 else ''}" for text, n in state.imu_notes.values()),
        ],
        health=state.pipeline.health(state.processed.last),
        score=score,
        outputs=names,
    )
    text = summary_text(facts, state.stats, state.series["friction"])
    draw_report(state.outputs.path(REPORT_PNG), state.series, title=bag.name)
    state.outputs.path(SUMMARY_TXT).write_text(text, encoding="utf-8")
    state.outputs.finish()
    last = state.stats.last_estimate
    row = {
        "bag": str(bag),
        "status": "interrupted" if interrupted else "stopped early" if reader.stopped else "complete",
        "seconds": f"{processed:.2f}",
        "forces": str(state.stats.forces),
        "filter_steps": str(state.stats.steps),
        "mu_x": "" if last is None else f"{last.mu_x:.4f}",
        "mu_y": "" if last is None else f"{last.mu_y:.4f}",
        "rmse_mu_x": "" if score is None or score.rmse_mu_x is None else f"{score.rmse_mu_x:.4f}",
        "rmse_mu_y": "" if score is None or score.rmse_mu_y is None else f"{score.rmse_mu_y:.4f}",
        "out": str(out),
    }
    return ReplayResult(bag=bag, out=out, interrupted=interrupted, summary=text, row=row, score=score, t0=t0)
