"""The ROS-free diagnostic records of a pipeline's health: levels, messages and values (no DDS)."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.diagnostics import Level, diagnostic_statuses
from tire_eucb.pipeline.input_table import MONITORS
from tire_eucb.pipeline.pipeline import Pipeline

from .harness import TIRE, Sample


@pytest.fixture
def pipeline() -> Pipeline:
    pipeline = Pipeline(pipeline_config({"tire_file": str(TIRE)}))
    for k in range(50):
        for value in Sample(100.0 + 0.01 * k).pipeline_inputs():
            pipeline.process(value)
    return pipeline


def _by_part(records):
    return {record.name.split(": ", 1)[1]: record for record in records}


def test_fresh_inputs_and_a_running_filter_are_ok(pipeline):
    records = diagnostic_statuses(pipeline.health(100.5), pipeline.config)
    assert [r.name for r in records] == [f"tire_eucb_node: input {t}" for t in MONITORS] + [
        "tire_eucb_node: friction estimator",
        "tire_eucb_node: tire forces",
        "tire_eucb_node: imu frame",
    ]
    parts = _by_part(records)
    for topic in MONITORS:
        status = parts[f"input {topic}"]
        assert status.level == Level.OK, status
        values = dict(status.values)
        assert math.isclose(float(values["rate [Hz]"]), 100.0, rel_tol=1e-3)
        assert float(values["age [s]"]) == pytest.approx(0.01)
    estimator = dict(parts["friction estimator"].values)
    assert {"mu_x", "mu_y", "mu_x std", "mu_y std", "mu_x excitation", "filter steps", "resets"} <= set(estimator)
    assert parts["tire forces"].level == Level.OK
    assert dict(parts["tire forces"].values)["published"] == "50"
    imu = parts["imu frame"]
    assert imu.level == Level.OK and imu.message.startswith("empty frame_id: base frame assumed; no linear")
    assert dict(imu.values)["frame_id"] == "(empty)" and dict(imu.values)["unknown frame samples"] == "0"


def test_stale_inputs_stop_the_forces_and_drops_warn_once(pipeline):
    previous = pipeline.health(100.5)
    pipeline.process(replace(Sample(100.6).pipeline_inputs()[0], vx=math.nan))
    parts = _by_part(diagnostic_statuses(pipeline.health(100.55), pipeline.config, previous))
    assert parts["input odom"].level == Level.WARN and "non-finite odom velocity" in parts["input odom"].message
    assert dict(parts["input odom"].values)["dropped"] == "1"
    again = _by_part(diagnostic_statuses(pipeline.health(100.55), pipeline.config, pipeline.health(100.55)))
    assert again["input odom"].level == Level.OK  # nothing new dropped since the previous report
    late = _by_part(diagnostic_statuses(pipeline.health(102.0), pipeline.config, previous))
    assert all(late[f"input {t}"].level == Level.STALE for t in MONITORS)
    assert late["tire forces"].level == Level.ERROR and "odom" in late["tire forces"].message
    assert late["friction estimator"].level == Level.STALE


def test_a_frozen_filter_warns_and_a_non_finite_force_is_an_error(pipeline):
    health = pipeline.health(100.5)
    frozen = replace(health, estimate=replace(health.estimate, frozen=True))
    assert _by_part(diagnostic_statuses(frozen, pipeline.config))["friction estimator"].level == Level.WARN
    broken = replace(health, forces_withheld={"non-finite force": 1})
    parts = _by_part(diagnostic_statuses(broken, pipeline.config, health))
    assert parts["friction estimator"].level == Level.ERROR
    assert parts["tire forces"].level == Level.ERROR
    empty = Pipeline(pipeline.config).health(0.0)
    *inputs_and_filter, _forces, imu = diagnostic_statuses(empty, pipeline.config)
    assert all(r.level == Level.STALE for r in inputs_and_filter)
    assert imu.level == Level.OK and dict(imu.values)["frame_id"] == "none yet"
