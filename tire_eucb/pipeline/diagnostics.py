"""The pipeline's health as diagnostic statuses, free of ROS.

:func:`diagnostic_statuses` turns one :class:`~.health.PipelineHealth` snapshot
into a list of :class:`DiagnosticRecord`, the fields of
``diagnostic_msgs/DiagnosticStatus``: the node publishes them on ``/diagnostics``
(:mod:`tire_eucb.node.diagnostics`), the replay writes the same records into its
results bag, so both report alike. The statuses, in this order:

``<node>: input <topic>`` for ``joint_states``, ``steer`` (the steer angles, which
may come in their own joint_states messages), ``odom`` and ``imu``
    rate [Hz], age [s], timeout [s], accepted and dropped counts (one value per
    kind of reason). STALE when no message is fresh (none yet, or older than the
    timeout); WARN when messages were dropped since the previous snapshot; else OK.
``<node>: friction estimator``
    mu_x, mu_y, each state's estimate, standard deviation and excitation, what
    the last step did (updated, frozen, gated, standstill), filter steps, resets.
    STALE before the first step or when the last is older than the joint_states
    timeout plus one filter period; ERROR when the estimate is not finite or the
    tyre model gave a non-finite force since the previous snapshot; WARN when the
    wheel speeds imply a slip of more than 3 % while the car rolls freely (a rolling
    radius wrong, :class:`~tire_eucb.estimation.rolling_radius.CruiseSlip`), when
    the last step was frozen (friction not observable: too little excitation) or
    gated (an outlier); else OK.
``<node>: tire forces``
    published and withheld counts (one value per reason), and whether ``torque.z``
    carries the aligning moment (``aligning moment``). ERROR while the forces
    are stopped (an input they depend on is stale) or when the tyre model gave a
    non-finite force since the previous snapshot; WARN when forces were withheld
    since then for another reason; else OK.
``<node>: imu frame``
    the latest frame_id, how it was rotated into the base frame (base frame, /tf_static,
    the mount parameters, or unknown), where /tf_static comes from, the samples of each
    unknown frame_id, the verdict on gravity with the mean specific force, the grade
    estimate and the residual mount tilt (:mod:`.imu_frame`, :mod:`.gravity`). WARN when
    samples of an unknown frame_id came since the previous snapshot, or the mean specific
    force is not along +z (the IMU mounted turned); else OK.

"Since the previous snapshot" compares with ``previous``, the snapshot of the
last report; without one (the first report), with zero counts. Counts in the
values are always totals since the start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import IntEnum

import numpy as np

from tire_eucb.estimation.force_models import aligning_moment_unavailable
from tire_eucb.estimation.report import EstimateReport
from tire_eucb.pipeline.config import PipelineConfig
from tire_eucb.pipeline.gravity import TURNED
from tire_eucb.pipeline.health import NON_FINITE_FORCE, ImuHealth, InputStatus, PipelineHealth
from tire_eucb.pipeline.input_table import MONITORS, monitor_timeouts
from tire_eucb.pipeline.parameters import NODE_NAME


class Level(IntEnum):
    """``diagnostic_msgs/DiagnosticStatus`` levels."""

    OK = 0
    WARN = 1
    ERROR = 2
    STALE = 3


@dataclass(frozen=True)
class DiagnosticRecord:
    """One ``diagnostic_msgs/DiagnosticStatus``, as plain data."""

    name: str
    """Status name, ``"<node>: <part>"``."""
    level: Level
    """OK, WARN, ERROR or STALE (0-3, as the message's byte)."""
    message: str
    """One line: the state and, if not OK, why."""
    hardware_id: str
    """The node's name."""
    values: list[tuple[str, str]] = field(default_factory=list)
    """Key-value pairs (``diagnostic_msgs/KeyValue``), values as text."""


def diagnostic_statuses(
    health: PipelineHealth,
    config: PipelineConfig,
    previous: PipelineHealth | None = None,
    node_name: str = NODE_NAME,
) -> list[DiagnosticRecord]:
    """The statuses of one health snapshot (module docstring).

    Parameters
    ----------
    health : PipelineHealth
        The snapshot to report (``Pipeline.health(now)``).
    config : PipelineConfig
        The configuration the pipeline runs on (timeouts, filter period).
    previous : PipelineHealth, optional
        The snapshot of the previous report, to tell recent drops and withheld
        forces from old ones; None for the first report.
    node_name : str
        Prefix of the names and the hardware id.

    Returns
    -------
    list of DiagnosticRecord
        One per monitor of :data:`~.input_table.MONITORS`, then the estimator, the forces, the imu frame.
    """
    timeouts = monitor_timeouts(config.timeouts)
    records = [
        _input_status(
            f"{node_name}: input {topic}",
            node_name,
            health.inputs[topic],
            None if previous is None else previous.inputs.get(topic),
            timeouts[topic],
        )
        for topic in MONITORS
    ]
    new_non_finite = health.forces_withheld.get(NON_FINITE_FORCE, 0) - _withheld(previous).get(NON_FINITE_FORCE, 0)
    records.append(_estimator_status(health, config, new_non_finite > 0, node_name))
    records.append(_forces_status(health, previous, node_name, _aligning_moment(config)))
    records.append(_imu_status(health.imu, None if previous is None else previous.imu, node_name))
    return records


def _imu_status(imu: ImuHealth, previous: ImuHealth | None, node_name: str) -> DiagnosticRecord:
    name = f"{node_name}: imu frame"
    tilt = "not estimated" if imu.tilt is None else f"{imu.tilt[0]:.6g}, {imu.tilt[1]:.6g}"
    values = [
        ("frame_id", "none yet" if imu.frame_id is None else imu.frame_id or "(empty)"),
        ("rotation", imu.rotation),
        ("tf_static", imu.tf_static),
        ("unknown frame samples", str(sum(imu.unknown.values()))),
        *((f"unknown frame: {frame}", str(count)) for frame, count in sorted(imu.unknown.items())),
        ("gravity", imu.gravity),
        ("grade x, y [m/s^2]", f"{imu.grade[0]:.6g}, {imu.grade[1]:.6g}"),
        ("mount tilt roll, pitch [rad]", tilt),
    ]
    old = {} if previous is None else previous.unknown
    recent = [frame for frame, count in sorted(imu.unknown.items()) if count > old.get(frame, 0)]
    if recent:
        frames = ", ".join(repr(frame) for frame in recent)
        return DiagnosticRecord(name, Level.WARN, f"frame_id {frames} unknown: used unrotated", node_name, values)
    if imu.gravity == TURNED:
        return DiagnosticRecord(name, Level.WARN, imu.gravity_text, node_name, values)
    return DiagnosticRecord(name, Level.OK, f"{imu.rotation}; {imu.gravity_text}", node_name, values)


def _withheld(health: PipelineHealth | None) -> Mapping[str, int]:
    return {} if health is None else health.forces_withheld


def _number(value: float | None) -> str:
    return "none" if value is None else f"{value:.6g}"


def _input_status(
    name: str, node_name: str, status: InputStatus, previous: InputStatus | None, timeout: float
) -> DiagnosticRecord:
    values = [
        ("rate [Hz]", _number(status.rate)),
        ("age [s]", _number(status.age)),
        ("timeout [s]", _number(timeout)),
        ("accepted", str(status.accepted)),
        ("dropped", str(sum(status.dropped.values()))),
        *((f"dropped: {kind}", str(count)) for kind, count in sorted(status.dropped.items())),
        *([("ignored: none of the configured joints", str(status.ignored))] if status.ignored else []),
    ]
    old = {} if previous is None else previous.dropped
    recent = {kind: count - old.get(kind, 0) for kind, count in status.dropped.items() if count > old.get(kind, 0)}
    if status.age is None:
        others = f" ({status.ignored} without the configured joints ignored)" if status.ignored else ""
        return DiagnosticRecord(name, Level.STALE, f"no message yet{others}", node_name, values)
    if status.stale:
        return DiagnosticRecord(name, Level.STALE, f"stale: no message for {status.age:.3f} s", node_name, values)
    if recent:
        dropped = ", ".join(f"{count} {kind}" for kind, count in sorted(recent.items()))
        return DiagnosticRecord(name, Level.WARN, f"dropped {dropped}", node_name, values)
    return DiagnosticRecord(name, Level.OK, f"{status.rate:.1f} Hz", node_name, values)


def _estimate_values(estimate: EstimateReport) -> list[tuple[str, str]]:
    values = [("mu_x", _number(estimate.mu_x)), ("mu_y", _number(estimate.mu_y))]
    for i, state in enumerate(estimate.state_names):
        values += [
            (f"{state}", _number(float(estimate.mu[i]))),
            (f"{state} std", _number(float(estimate.std[i]))),
            (f"{state} excitation", _number(float(estimate.excitation[i]))),
        ]
    values += [
        ("last step [s]", _number(estimate.t)),
        ("updated", str(estimate.updated).lower()),
        ("frozen", str(estimate.frozen).lower()),
        ("gated", str(estimate.gated).lower()),
        ("standstill", str(estimate.standstill).lower()),
        ("mahalanobis", _number(estimate.mahalanobis)),
    ]
    return values


def _estimator_status(
    health: PipelineHealth, config: PipelineConfig, new_non_finite: bool, node_name: str
) -> DiagnosticRecord:
    name = f"{node_name}: friction estimator"
    estimate = health.estimate
    counts = [("filter steps", str(health.filter_steps)), ("resets", str(health.resets))]
    if estimate is None:
        return DiagnosticRecord(name, Level.STALE, "no filter step yet", node_name, counts)
    values = _estimate_values(estimate) + counts
    finite = math.isfinite(estimate.mu_x) and math.isfinite(estimate.mu_y)
    finite = finite and bool(np.all(np.isfinite(estimate.mu)) and np.all(np.isfinite(estimate.std)))
    age = health.now - estimate.t
    if not finite:
        return DiagnosticRecord(name, Level.ERROR, "the friction estimate is not finite", node_name, values)
    if new_non_finite:
        return DiagnosticRecord(name, Level.ERROR, "the tyre model gave a non-finite force", node_name, values)
    if age > config.timeouts["joint_states"] + config.estimator_period:
        return DiagnosticRecord(name, Level.STALE, f"no filter step for {age:.3f} s", node_name, values)
    summary = f"mu_x {estimate.mu_x:.3f}, mu_y {estimate.mu_y:.3f}"
    if health.radius_warning is not None:
        return DiagnosticRecord(name, Level.WARN, f"{summary}; {health.radius_warning}", node_name, values)
    if estimate.frozen:
        return DiagnosticRecord(
            name, Level.WARN, f"{summary}; frozen: too little excitation to observe friction", node_name, values
        )
    if estimate.gated:
        return DiagnosticRecord(name, Level.WARN, f"{summary}; measurement gated as an outlier", node_name, values)
    if estimate.standstill:
        return DiagnosticRecord(name, Level.OK, f"{summary}; standstill, not updating", node_name, values)
    return DiagnosticRecord(name, Level.OK, summary, node_name, values)


def _aligning_moment(config: PipelineConfig) -> str:
    """The ``aligning moment`` value: what ``torque.z`` carries."""
    unavailable = aligning_moment_unavailable(config.force_model_name, config.tire)
    if unavailable is None:
        return f"published in torque.z ({config.force_model_name}, a = {config.tire.a:g} m)"
    return f"not available: {unavailable}"


def _forces_status(
    health: PipelineHealth, previous: PipelineHealth | None, node_name: str, aligning_moment: str
) -> DiagnosticRecord:
    name = f"{node_name}: tire forces"
    withheld = health.forces_withheld
    values = [
        ("published", str(health.forces_published)),
        ("withheld", str(sum(withheld.values()))),
        *((f"withheld: {kind}", str(count)) for kind, count in sorted(withheld.items())),
        ("aligning moment", aligning_moment),
    ]
    old = _withheld(previous)
    recent = {kind: count - old.get(kind, 0) for kind, count in withheld.items() if count > old.get(kind, 0)}
    stale = [topic for topic in MONITORS if health.inputs[topic].stale]
    if stale:
        return DiagnosticRecord(name, Level.ERROR, f"stopped: {', '.join(stale)} stale", node_name, values)
    if NON_FINITE_FORCE in recent:
        return DiagnosticRecord(name, Level.ERROR, "the tyre model gave a non-finite force", node_name, values)
    if recent:
        reasons = ", ".join(f"{count} {kind}" for kind, count in sorted(recent.items()))
        return DiagnosticRecord(name, Level.WARN, f"withheld {reasons}", node_name, values)
    return DiagnosticRecord(name, Level.OK, f"{health.forces_published} published", node_name, values)
