"""The node writes what its calibration states learned to ``calibration_file`` on a clean stop (real DDS)."""

from __future__ import annotations

import signal

import pytest

from tire_eucb.estimation.calibration_file import read_calibration
from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.parameters import read_params_file

from .harness import Sample, Streamer, wait_until

TRUE_RADIUS = 0.30
"""The radius the streamed wheels roll at; the parameters say 0.31."""


def cruising(t: float) -> Sample:
    """Straight at 20 m/s, no acceleration: free rolling."""
    omega = 20.0 / TRUE_RADIUS
    return Sample(t, vy=0.0, yaw_rate=0.0, ax=0.0, ay=0.0, steer=(0.0, 0.0), wheel_speeds=(omega,) * 4)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_clean_stop_writes_the_calibration_and_the_next_start_reads_it(start_node, probe, sig):
    overrides = {"estimator.calibrate_radius": True, "calibration_file": "calibration.yaml"}
    node = start_node(overrides)
    path = node.params.parent / "calibration.yaml"
    probe.wait_for_node()
    with Streamer(probe, cruising):
        wait_until(lambda: len(probe.friction) > 50, 10.0, "filter steps")
        assert node.stop(sig, timeout=10.0) == 0, node.log()
    assert "Traceback" not in node.log() and "calibration saved to" in node.log()
    config = pipeline_config(read_params_file(node.params))
    calibration = read_calibration(path, config.vehicle, config.tire)
    value, _ = calibration.states["radius_scale_front"]
    assert value == pytest.approx(TRUE_RADIUS / 0.31, rel=0.003)
    assert config.calibration is not None and config.calibration.states == calibration.states  # read at start


def test_no_calibration_file_is_written_without_the_parameter(start_node, probe):
    node = start_node({"estimator.calibrate_radius": True})
    probe.wait_for_node()
    with Streamer(probe, cruising):
        wait_until(lambda: len(probe.friction) > 20, 10.0, "filter steps")
        assert node.stop(signal.SIGINT, timeout=10.0) == 0, node.log()
    assert "calibration" not in node.log()
    assert sorted(p.name for p in node.params.parent.iterdir()) == ["node.log", "params.yaml"]
