"""The filter before issue 18's rules: the estimator's settings to test one mechanism alone.

Issue 18 turned on, by default, rules a test of another mechanism (the measurement model's
prediction, filterpy equality, the gate, relaxation, road-following, state layouts) is not
about: honest friction (the demonstrated-friction bound, excitation judged at the prior,
the correlated model error, R matched to the innovations), the rolling-radius and
steering-offset calibration states, the yaw-acceleration channel, and the CAN wheel-speed
noise of 0.15 rad/s (0.05 before). :data:`ISSUE_18_RULES_OFF` are the settings that turn
them off again; everything else keeps its default.

One definition for every test:

- in ``test/estimation``: ``from .plain_settings import ISSUE_18_RULES_OFF, plain``;
- elsewhere under ``test`` (``test/`` is on ``sys.path``, as for ``estimation.driving``):
  ``from estimation.plain_settings import ISSUE_18_RULES_OFF, PLAIN_PARAMETERS, plain``.

:func:`plain` builds :class:`EstimatorSettings` with the rules off and the given changes;
:data:`PLAIN_PARAMETERS` are the same values as node parameters ``estimator.<name>``, for
tests that go through parameter files or dicts (node, pipeline, replay).
"""

from dataclasses import replace
from typing import Any

from tire_eucb.estimation.settings import EstimatorSettings

ISSUE_18_RULES_OFF: dict[str, Any] = {
    "demonstrated_friction_memory": 0.0,
    "excitation_at_prior": False,
    "model_error_correlation": 0.0,
    "innovation_window": 0.0,
    "calibrate_radius": False,
    "calibrate_steer_offset": False,
    "yaw_acceleration_channel": False,
    "wheel_speed_std": 0.05,
}
"""Setting name -> its value before issue 18 (module docstring); also the node parameters' names."""

PLAIN_PARAMETERS: dict[str, Any] = {f"estimator.{name}": value for name, value in ISSUE_18_RULES_OFF.items()}
""":data:`ISSUE_18_RULES_OFF` as node parameters, ``estimator.<name>`` -> value."""


def plain(base: EstimatorSettings | None = None, **changes: Any) -> EstimatorSettings:
    """``base`` (default: the defaults) with issue 18's rules off, then ``changes`` applied."""
    return replace(base if base is not None else EstimatorSettings(), **{**ISSUE_18_RULES_OFF, **changes})
