"""Offline calibration: bags through the node's pipeline, the learned calibration written to a file.

:func:`calibrate_bags` reads each bag's input messages in log-time order and feeds
them to the :class:`~tire_eucb.pipeline.pipeline.Pipeline` the node and the replay
use, configured from ``--params`` as the replay is (:func:`.run.replay_config`); the
calibration states the parameters switch on (``estimator.calibrate_*``,
doc/calibration_states.md) learn as they would live. Several bags are driven one
after the other, each starting from what the ones before it learned (the first from
the parameters' ``calibration_file``, if it names one). The result is written as a
calibration file (:func:`tire_eucb.estimation.calibration_file.write_calibration`,
atomically), never over an input (:func:`tire_eucb.output_rule.refuse_overwriting`).
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from tire_eucb.bag.reader import BagReader
from tire_eucb.errors import BagError, OutputError, UsageError
from tire_eucb.estimation.calibration_file import Calibration, digest, write_calibration
from tire_eucb.estimation.settings import CALIBRATION_FLAGS
from tire_eucb.output_rule import refuse_overwriting
from tire_eucb.pipeline.input_table import ROLES
from tire_eucb.pipeline.pipeline import Pipeline
from tire_eucb.replay.run import BAG_PARAMS, missing_inputs, replay_config


@dataclass(frozen=True)
class CalibrationResult:
    """What :func:`calibrate_bags` learned and wrote."""

    calibration: Calibration
    """The file's content."""
    filter_steps: int
    """Filter steps over all bags."""


def calibrate_bags(
    bags: Sequence[Path], out: Path, params: Path | None = None, topics: Mapping[str, str] | None = None
) -> CalibrationResult:
    """Learn the calibration from ``bags`` and write it to ``out`` (module docstring).

    Raises
    ------
    UsageError
        If the parameters switch no calibration state on.
    BagError
        If a bag cannot be read, lacks an input topic, or gives no filter step.
    ParameterError
        On a bad parameter file or calibration file.
    OutputError
        If ``out`` is an input or cannot be written.
    """
    config, source = replay_config(bags[0], params)
    if not any(getattr(config.settings, flag) for flag in CALIBRATION_FLAGS):
        flags = ", ".join(f"estimator.{flag}" for flag in CALIBRATION_FLAGS)
        raise UsageError(f"{source}: no calibration state is on: set one of {flags} to true")
    inputs = [("bag", bag) for bag in bags] + [("--params", params), ("calibration_file", config.calibration_file)]
    inputs += [("the bag's parameter file", (bag if bag.is_dir() else bag.parent) / BAG_PARAMS) for bag in bags]
    inputs += [("tire_file", config.tire_file)]
    refuse_overwriting([("--out", out)], inputs)
    refuse_inside_a_bag(out, bags)
    calibration, steps = config.calibration, 0
    for bag in bags:
        pipeline = Pipeline(replace(config, calibration=calibration))
        with BagReader(bag, topics) as reader:
            problem = missing_inputs(reader)
            if problem is not None:
                raise BagError(problem)
            for record in reader.records():
                if record.role in ROLES:
                    for _ in pipeline.feed(record.value, record, record.child_frame_id):  # type: ignore[arg-type]
                        pass  # the pipeline steps the filter as it takes each message
            for _ in pipeline.flush():
                pass
        if pipeline.filter_steps == 0:
            raise BagError(f"{bag}: no filter step (no usable inputs); nothing learned, nothing written")
        steps += pipeline.filter_steps
        states = pipeline.estimator.calibration()
        calibration = Calibration(digest(config.vehicle), digest(config.tire), dt.datetime.now(dt.UTC), states)
    assert calibration is not None
    written = write_calibration(out, calibration.states, config.vehicle, config.tire)
    return CalibrationResult(written, steps)


def refuse_inside_a_bag(out: Path, bags: Sequence[Path]) -> None:
    """Refuse an ``out`` inside a bag folder (after links): a bag's files are its recording, never an output.

    Raises
    ------
    OutputError
        If ``out``, its links followed, lies in one of the ``bags`` that is a folder.
    """
    target = out.resolve()
    for bag in bags:
        if bag.is_dir() and target.is_relative_to(bag.resolve()):
            raise OutputError(f"--out {out} is inside the bag {bag}; not writing into a recording")
