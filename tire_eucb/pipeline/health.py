"""What the pipeline knows about its inputs and filter, for ``/diagnostics`` and the replay summary.

Ages and rates are in input time (the stamps), so they mean the same live, with
``use_sim_time`` and in a replay: ``age = now - last accepted stamp``, ``rate`` =
accepted messages per second over the last :data:`RATE_WINDOW` stamps.
"""

from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass, field

from tire_eucb.estimation.report import EstimateReport

NON_FINITE_FORCE = "non-finite force"
"""The withheld-forces kind of a tyre model that gave a non-finite force."""

RATE_WINDOW = 50
"""Number of stamps the rate is measured over (0.5 s at 100 Hz)."""


@dataclass
class InputMonitor:
    """Counts and recent stamps of one input topic."""

    timeout: float
    """Age after which the input is stale [s]."""
    accepted: int = 0
    """Messages used."""
    dropped: Counter[str] = field(default_factory=Counter)
    """Messages dropped, by kind of reason (the reason's text up to its first number)."""
    stamps: deque[float] = field(default_factory=lambda: deque(maxlen=RATE_WINDOW))
    """Latest accepted stamps."""
    ignored: int = 0
    """Messages that were not for the pipeline (joint_states naming none of the configured joints)."""

    @property
    def last_stamp(self) -> float | None:
        """Stamp of the latest accepted message [s], None before the first."""
        return self.stamps[-1] if self.stamps else None

    def accept(self, stamp: float) -> None:
        """Count a used message."""
        self.accepted += 1
        self.stamps.append(stamp)

    def ignore(self) -> None:
        """Count a message that was not for the pipeline."""
        self.ignored += 1

    def drop(self, reason: str) -> None:
        """Count a dropped message under the kind of its reason."""
        self.dropped[reason_kind(reason)] += 1

    def restart(self) -> None:
        """Forget the stamps (after a time jump); the counts stay."""
        self.stamps.clear()

    def fresh_at(self, t: float) -> bool:
        """The latest message is within the timeout of ``t`` (either side)."""
        last = self.last_stamp
        return last is not None and abs(t - last) <= self.timeout

    def status(self, now: float) -> InputStatus:
        """The snapshot at input time ``now``."""
        last = self.last_stamp
        rate = 0.0
        if len(self.stamps) >= 2 and self.stamps[-1] > self.stamps[0]:
            rate = (len(self.stamps) - 1) / (self.stamps[-1] - self.stamps[0])
        age = None if last is None else now - last
        return InputStatus(
            accepted=self.accepted,
            dropped=dict(self.dropped),
            ignored=self.ignored,
            rate=rate,
            age=age,
            stale=age is None or age > self.timeout,
        )


@dataclass(frozen=True)
class InputStatus:
    """One input's health at one instant."""

    accepted: int
    """Messages used so far."""
    dropped: dict[str, int]
    """Messages dropped so far, by kind of reason."""
    ignored: int
    """Messages not for the pipeline so far (:attr:`InputMonitor.ignored`)."""
    rate: float
    """Recent rate of accepted messages [Hz], 0 with fewer than two."""
    age: float | None
    """Time since the latest accepted stamp [s], None before the first."""
    stale: bool
    """No message yet, or older than the timeout."""


@dataclass(frozen=True)
class PipelineHealth:
    """The pipeline's health at one instant."""

    now: float
    """Input time of the snapshot [s]."""
    inputs: dict[str, InputStatus]
    """Per input topic."""
    forces_published: int
    """Force outputs so far."""
    forces_withheld: dict[str, int]
    """Wheel-speed messages that gave no forces, by reason (a stale input)."""
    filter_steps: int
    """Filter steps so far."""
    resets: int
    """Pipeline resets so far (time jumps and reconfigurations)."""
    estimate: EstimateReport | None
    """The latest filter report, None before the first step."""
    imu: ImuHealth
    """The IMU's frame and gravity."""
    radius_warning: str | None = None
    """The free-rolling slip's diagnostic (:class:`~tire_eucb.estimation.rolling_radius.CruiseSlip`), None: none."""


@dataclass(frozen=True)
class ImuHealth:
    """How the IMU's samples are taken into the base frame (:mod:`.imu_frame`, :mod:`.gravity`)."""

    frame_id: str | None
    """The latest sample's ``header.frame_id``, None before the first."""
    rotation: str
    """How it was rotated into the base frame."""
    unknown: dict[str, int]
    """Samples so far per frame_id that nothing covers (used unrotated)."""
    tf_static: str
    """Where /tf_static comes from, and how many transforms are known."""
    gravity: str
    """The verdict on gravity (:data:`.gravity.PRESENT` ...)."""
    gravity_text: str
    """The verdict in a sentence."""
    grade: tuple[float, float]
    """Estimated gravity components along the base frame's x, y [m/s^2]."""
    tilt: tuple[float, float] | None
    """Residual mount roll and pitch removed [rad], None when not estimated."""


def reason_kind(reason: str) -> str:
    """A reason without its values, to count like reasons together: ``"non-finite wheel speed"``."""
    words = []
    for word in reason.split():
        if _is_value(word):
            break
        words.append(word.rstrip(":,"))
    return " ".join(words) or reason


def _is_value(word: str) -> bool:
    """A number (``nan`` and ``inf`` included) or a quoted or bracketed value."""
    if word.startswith(("'", "(", "[")) or any(ch.isdigit() for ch in word):
        return True
    try:
        float(word)
    except ValueError:
        return False
    return True
