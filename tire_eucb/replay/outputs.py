"""The replay's output files, written as the replay goes and made visible only when complete.

Everything is written into this run's own staging folder in ``DIR``
(``DIR/.replay-partial.<pid>.<random>/``, :class:`~tire_eucb.output_rule.OutputFolder`,
which also locks ``DIR`` against a second run) and moved into ``DIR`` when complete
(also after Ctrl-C or SIGTERM, for what was processed), so a file in ``DIR`` is always
complete and valid; when nothing could be processed the staging folder is removed and
``DIR`` keeps what it held.

``results.mcap``
    One MCAP file (openable in Foxglove, PlotJuggler, ``ros2 bag play``,
    ``rosbags``) with the topics the node publishes, stamped as it stamps them:
    ``/tire_forces/fl`` ... ``/rr`` (``geometry_msgs/WrenchStamped``, force.x, .y,
    .z = F_x, F_y, F_z in the wheel frame, torque.z = M_z where the force model gives
    it (else 0), ``frame_id`` the wheel's frame, stamp the joint_states stamp),
    ``/friction`` (``geometry_msgs/Vector3Stamped``, x mu_x, y mu_y, z 0, on each
    filter step, ``frame_id`` the latest accepted odometry's
    ``child_frame_id``) and ``/diagnostics``. The log time of each is the
    log time of the input message that produced it.
``forces.csv``
    One row per force output, wide: ``time`` [s, the stamp], then for each wheel
    ``fl, fr, rl, rr`` the columns ``fx_<w>, fy_<w>, fz_<w>`` [N], ``kappa_<w>`` [-],
    ``alpha_<w>`` [rad].
``friction.csv``
    One row per filter step: ``time, mu_x, mu_y, std_mu_x, std_mu_y, excitation_x,
    excitation_y, updated, frozen, regime_x, regime_y, lower_bound_x, lower_bound_y``.
    With per-axle states, ``mu_x`` is the lower axle's (as published), ``std_mu_x`` the
    standard deviation of that state and ``excitation_x`` the larger of the axles';
    ``updated`` and ``frozen`` are 0 or 1; ``regime_x`` is what the step did to the
    published state (:class:`~tire_eucb.estimation.report.Regime`: ``updated``, ``frozen``
    (held: not excited), ``at_lower_bound``, ``gated``, ``standstill``, ``reset``,
    ``rejected``) and ``lower_bound_x`` its demonstrated-friction bound (0 when
    ``estimator.demonstrated_friction_memory`` is 0).
"""

from __future__ import annotations

import struct
from pathlib import Path

from tire_eucb.bag.messages import (
    DIAGNOSTIC_ARRAY,
    TYPESTORE,
    VECTOR3_STAMPED,
    WRENCH_STAMPED,
    diagnostic_array,
    diagnostic_status,
)
from tire_eucb.bag.writer import McapFileWriter
from tire_eucb.estimation.report import EstimateReport
from tire_eucb.pipeline.diagnostics import DiagnosticRecord
from tire_eucb.pipeline.output_topics import DIAGNOSTICS_TOPIC, FORCE_TOPICS, FRICTION_TOPIC, bag_topic
from tire_eucb.pipeline.pipeline import WheelForces
from tire_eucb.vehicle.wheels import WHEEL_NAMES

PARTIAL = "replay-partial"
"""Label of the staging folder in the output folder that holds the files until they are complete."""

RESULTS_BAG = "results.mcap"
FORCES_CSV = "forces.csv"
FRICTION_CSV = "friction.csv"

FORCES_HEADER = ["time", *(f"{q}_{w}" for w in WHEEL_NAMES for q in ("fx", "fy", "fz", "kappa", "alpha"))]
FRICTION_HEADER = [
    "time", "mu_x", "mu_y", "std_mu_x", "std_mu_y", "excitation_x", "excitation_y", "updated", "frozen",
    "regime_x", "regime_y", "lower_bound_x", "lower_bound_y",
]  # fmt: skip

_CDR_LE = b"\x00\x01\x00\x00"
"""CDR encapsulation header: plain CDR, little endian."""

_FORCES_ROW = "%s" + ",%r" * (len(FORCES_HEADER) - 1) + "\n"
_FRICTION_ROW = "%s" + ",%r" * 6 + ",%d,%d,%s,%s,%r,%r\n"


def seconds_text(stamp_ns: int) -> str:
    """A stamp in seconds as text, exact to the nanosecond."""
    sign = "-" if stamp_ns < 0 else ""
    sec, nsec = divmod(abs(stamp_ns), 1_000_000_000)
    return f"{sign}{sec}.{nsec:09d}"


def cdr_stamped(stamp_ns: int, frame_id: bytes, values: tuple[float, ...]) -> bytes:
    """CDR of a ``std_msgs/Header`` followed by float64 fields: a ``WrenchStamped`` (6) or ``Vector3Stamped`` (3).

    Packed directly, byte for byte what ``rosbags``' ``serialize_cdr`` gives
    (a test checks it), at a tenth of the cost: the replay writes five of these
    per wheel-speed message. The doubles are aligned to 8 bytes from the end of
    the encapsulation header.
    """
    sec, nsec = divmod(stamp_ns, 1_000_000_000)
    head = struct.pack("<iII", sec, nsec, len(frame_id) + 1) + frame_id + b"\x00"
    return _CDR_LE + head + bytes(-len(head) % 8) + struct.pack(f"<{len(values)}d", *values)


def published_states(report: EstimateReport) -> tuple[int, int]:
    """Indices of the states whose values are the published ``mu_x`` and ``mu_y`` (the lower axle's)."""
    mu = report.mu.tolist()
    own_x = min(report.mu_x_states, key=lambda i: abs(mu[i] - report.mu_x))
    own_y = min(report.mu_y_states, key=lambda i: abs(mu[i] - report.mu_y))
    return own_x, own_y


def split_estimate(report: EstimateReport) -> tuple[float, float, float, float]:
    """``(std_mu_x, std_mu_y, excitation_x, excitation_y)`` of a report (module docstring, ``friction.csv``)."""
    std, exc = report.std.tolist(), report.excitation.tolist()
    own_x, own_y = published_states(report)
    exc_x, exc_y = (max(exc[i] for i in idx) for idx in (report.mu_x_states, report.mu_y_states))
    return std[own_x], std[own_y], exc_x, exc_y


class ReplayOutputs:
    """``results.mcap``, ``forces.csv`` and ``friction.csv`` of one replay (module docstring).

    Parameters
    ----------
    folder : Path
        The existing folder the files are written into: the run's staging folder.
    wheel_frames : sequence of str
        ``frame_id`` of the four force topics, FL, FR, RL, RR.
    """

    def __init__(self, folder: Path, wheel_frames: tuple[str, ...]) -> None:
        self.folder = folder
        self.wheel_frames = wheel_frames
        self.writer = McapFileWriter(self.folder / RESULTS_BAG)
        add = self.writer.add_connection
        self.force_conns = [add(bag_topic(t), WRENCH_STAMPED) for t in FORCE_TOPICS]
        self.friction_conn = add(bag_topic(FRICTION_TOPIC), VECTOR3_STAMPED)
        self.diag_conn = add(bag_topic(DIAGNOSTICS_TOPIC), DIAGNOSTIC_ARRAY)
        self._frames = [frame.encode() for frame in wheel_frames]
        self._files = {name: (self.folder / name).open("w", encoding="utf-8") for name in (FORCES_CSV, FRICTION_CSV)}
        self._files[FORCES_CSV].write(",".join(FORCES_HEADER) + "\n")
        self._files[FRICTION_CSV].write(",".join(FRICTION_HEADER) + "\n")

    def write_forces(self, forces: WheelForces, stamp_ns: int, log_time: int) -> None:
        """The four ``/tire_forces/*`` messages and a ``forces.csv`` row."""
        fx, fy, fz = forces.fx.tolist(), forces.fy.tolist(), forces.fz.tolist()
        kappa, alpha, mz = forces.kappa.tolist(), forces.alpha.tolist(), forces.mz.tolist()
        row: list[object] = [seconds_text(stamp_ns)]
        for i, conn in enumerate(self.force_conns):
            raw = cdr_stamped(stamp_ns, self._frames[i], (fx[i], fy[i], fz[i], 0.0, 0.0, mz[i]))
            self.writer.write(conn, log_time, raw)
            row += (fx[i], fy[i], fz[i], kappa[i], alpha[i])
        self._files[FORCES_CSV].write(_FORCES_ROW % tuple(row))

    def write_estimate(
        self,
        report: EstimateReport,
        split: tuple[float, float, float, float],
        stamp_ns: int,
        log_time: int,
        body_frame: str,
    ) -> None:
        """The ``/friction`` message and a ``friction.csv`` row of one filter step.

        ``split`` is :func:`split_estimate` of the report.
        """
        mu_x, mu_y = float(report.mu_x), float(report.mu_y)
        frame = body_frame.encode()
        self.writer.write(self.friction_conn, log_time, cdr_stamped(stamp_ns, frame, (mu_x, mu_y, 0.0)))
        own_x, own_y = published_states(report)
        bound = report.lower_bound.tolist()
        row = (seconds_text(stamp_ns), mu_x, mu_y, *split, int(report.updated), int(report.frozen),
               report.regimes[own_x].value, report.regimes[own_y].value, bound[own_x], bound[own_y])  # fmt: skip
        self._files[FRICTION_CSV].write(_FRICTION_ROW % row)

    def write_diagnostics(self, records: list[DiagnosticRecord], stamp_ns: int, log_time: int) -> None:
        """One ``/diagnostics`` message."""
        msg = diagnostic_array(
            stamp_ns, [diagnostic_status(r.level, r.name, r.message, r.values, r.hardware_id) for r in records]
        )
        self.writer.write(self.diag_conn, log_time, TYPESTORE.serialize_cdr(msg, DIAGNOSTIC_ARRAY))

    def path(self, name: str) -> Path:
        """Where a further output file (report, summary) is written."""
        return self.folder / name

    def close(self) -> None:
        """Close the files (they are left incomplete: the staging folder is removed after a failure)."""
        for handle in self._files.values():
            handle.close()
        self.writer.close()

    def finish(self) -> None:
        """Close everything and put ``results.mcap`` beside the CSV files."""
        self.close()
        self.writer.finish()
