"""The processing pipeline: input messages in, wheel forces and friction estimates out.

One object, fed the inputs (:data:`.input_table.INPUTS`) in arrival order through
:meth:`Pipeline.feed`, used alike by the node (:mod:`tire_eucb.node`) and the replay
(:mod:`tire_eucb.replay`): that is what makes live and replay give the same numbers.
:meth:`Pipeline.feed` first puts the messages back in stamp order (:mod:`.ordering`),
then takes each. It keeps the latest accepted value of
each input and, on each wheel-speed message:

1. checks that odom, imu and the steer angles are fresh at the message's stamp
   (within their timeouts); if one is not, no output, and the reason is counted
   (a stale input stops what depends on it);
2. builds the :class:`~tire_eucb.estimation.measurement.VehicleMeasurement`:
   ``v_x, v_y`` from odom, moved to the message's stamp with the IMU's kinematic
   accelerations (:func:`_velocity_at`, :mod:`.gravity`), yaw rate from the IMU's gyro
   (the direct sensor, at its higher rate), ``a_x, a_y`` the IMU's specific force, steer
   angles and spin speeds from joint_states. Each IMU sample is first rotated from its
   ``frame_id`` into the base frame (:mod:`.imu_frame`) and, when estimated, levelled by
   the residual mount tilt (:mod:`.gravity`). The IMU's value at the wheel-speed stamp is
   its latest sample at or before it (zero-order hold, at most one IMU period old): the
   stamp order lets a sample stamped after the wheel speeds in only after them, so
   interpolating to the stamp would delay every force by up to an IMU period;
3. computes the four wheels' slips and forces with the friction estimated so far
   (the filter's own measurement model, so the published forces are the ones the
   filter explains the accelerations with) and returns them with the message's stamp,
   with the force model's aligning moments where it gives them (an output only:
   the filter does not use them);
4. then runs one filter step if at least ``estimator_period`` of input time has
   passed since the last (the filter's rate is set in input time, so a replay at any
   speed steps exactly as the live node did). Forces first: each :class:`Fed` item
   of :meth:`Pipeline.feed` comes before the filter step it made due, which
   :meth:`Pipeline.run_filter` runs (the node and the replay call it once the forces
   are out, so the forces' latency does not include it; drawing the next item runs it
   otherwise). :meth:`Pipeline.process` does both for one message already in order.

Every message is checked first (:mod:`.checks`); a bad one is dropped with its
reason and counted. Stamps: per input, a stamp older than the last accepted one
is out of order and dropped. A wheel-speed and a steer-angle message may share a
stamp. A stamp more than ``time_jump`` away from the inputs' time is a *jump*
(:mod:`.stamp_jumps`): the message is held (:attr:`StepResult.held`) until a message
of another input decides:

- it jumped too, to within ``time_jump`` of the held ones: the jump is real. A jump
  back resets the pipeline (filter, latest values; the counts stay); then the held
  messages and this one are taken. The held ones give no output of their own: the
  inputs they would be combined with are from before the jump, older than
  ``time_jump``, which exceeds every input timeout (:func:`.config.pipeline_config`);
- it continues the inputs' time: the held messages were outliers and are dropped with
  their reason (:attr:`StepResult.discarded`), and this one is taken as usual. A bad
  stamp costs that message only, not the friction estimate.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, replace
from typing import Any, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.calibration_file import digest
from tire_eucb.estimation.force_models import wheel_moment
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import StepContext
from tire_eucb.estimation.report import EstimateReport
from tire_eucb.estimation.ukf import FrictionEstimator
from tire_eucb.pipeline.checks import holds_configured_joints
from tire_eucb.pipeline.config import PipelineConfig
from tire_eucb.pipeline.gravity import Gravity
from tire_eucb.pipeline.health import NON_FINITE_FORCE, ImuHealth, InputMonitor, PipelineHealth, reason_kind
from tire_eucb.pipeline.imu_frame import IDENTITY, ImuFrames, StaticTransform
from tire_eucb.pipeline.input_table import STEER, input_spec, monitor_timeouts
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput, PipelineInput
from tire_eucb.pipeline.ordering import StampOrder
from tire_eucb.pipeline.stamp_jumps import StampJumps
from tire_eucb.pipeline.yaw_acceleration import YawAcceleration

FloatArray = NDArray[np.float64]

PERIOD_TOLERANCE = 1e-2
"""Share of the filter period by which a step may come early and still run: stamps in float seconds
near 1.7e9 s (epoch time) are good to 0.24 us and sensor clocks jitter by microseconds, so a
100 Hz filter on 100 Hz wheel speeds must not skip the steps that come 0.1 ms early."""

T = TypeVar("T")

_Due = tuple[PipelineInput, Any, str]
"""A message waiting in the stamp order: the record, its source, the frame it names."""


@dataclass(frozen=True, slots=True)
class WheelForces:
    """The forces of the four wheels at one stamp, wheel frames, order FL, FR, RL, RR."""

    stamp: float
    """Stamp of the wheel-speed message they were computed from [s]."""
    fx: FloatArray
    """Longitudinal forces [N]."""
    fy: FloatArray
    """Lateral forces [N]."""
    fz: FloatArray
    """Vertical loads [N]."""
    kappa: FloatArray
    """Practical longitudinal slips [-], those ``fx``, ``fy`` are computed at: with the calibration
    states' radius scales and steering offset."""
    alpha: FloatArray
    """Slip angles [rad], likewise calibrated."""
    mz: FloatArray
    """Aligning moments [N m], ISO-W; zeros when the force model gives none with this tyre
    (:func:`~tire_eucb.estimation.force_models.aligning_moment_unavailable`)."""


@dataclass(frozen=True, slots=True)
class StepResult:
    """What one input message produced."""

    forces: WheelForces | None = None
    """Wheel forces, on a usable wheel-speed message with fresh inputs."""
    estimate: EstimateReport | None = None
    """The filter's report, when :meth:`Pipeline.process` ran a filter step (:meth:`Pipeline.feed` leaves
    the step to :meth:`Pipeline.run_filter`)."""
    dropped: str | None = None
    """Why the message was dropped, None if it was accepted."""
    withheld: str | None = None
    """Why an accepted wheel-speed message gave no forces (a stale input)."""
    reset: bool = False
    """The message confirmed a time jump back: the pipeline was reset before it."""
    held: bool = False
    """The message's stamp jumped (module docstring): held until the next message decides."""
    discarded: tuple[str, str] | None = None
    """``(topic, reason)`` of the held messages this one showed to be outliers, dropped (the last of them)."""
    warnings: tuple[str, ...] = ()
    """What an accepted imu message showed, to log (throttled by kind): a frame_id not known
    (:mod:`.imu_frame`), or, once each, the frame assumed and the verdict on gravity (:mod:`.gravity`)."""


@dataclass(frozen=True, slots=True)
class Fed(Generic[T]):
    """One message taken by :meth:`Pipeline.feed`: its input, what the caller fed with it, and what it produced."""

    role: str
    """Its input (:data:`.input_table.INPUTS`)."""
    source: T
    """What the caller fed with it (the ROS message, the bag record), for its stamp and log time."""
    result: StepResult
    """Its outputs but the filter step (:meth:`Pipeline.run_filter`)."""


class Pipeline:
    """From input messages to forces and friction (module docstring).

    Parameters
    ----------
    config : PipelineConfig
        Vehicle, tyre, estimator settings, names, timeouts, limits.
    """

    config: PipelineConfig
    """The configuration it runs on."""

    def __init__(self, config: PipelineConfig) -> None:
        self.monitors = {topic: InputMonitor(timeout) for topic, timeout in monitor_timeouts(config.timeouts).items()}
        self.forces_published = 0
        self.forces_withheld: Counter[str] = Counter()
        self.filter_steps = 0
        self.resets = 0
        self.body_frame = ""
        """The frame the friction estimate is in: the one named by the latest accepted message that names
        one (odometry's ``child_frame_id``)."""
        self._order: StampOrder[_Due] = StampOrder()
        self._jumps = StampJumps()
        self.static_transforms: dict[str, StaticTransform] = {}
        """The /tf_static transforms known, by child frame (kept across resets: /tf_static is sent once)."""
        self.tf_static = "not read"
        """Where the transforms come from, for ``/diagnostics`` (set by the node or the replay)."""
        self.imu_frames = ImuFrames(config.imu_mount, self.static_transforms)
        self._configure(config)

    def _configure(self, config: PipelineConfig, learned: Mapping[str, tuple[float, float]] | None = None) -> None:
        """Run on ``config``; ``learned``: the calibration the filter had, kept if the car is the same."""
        prior = None if config.calibration is None else config.calibration.prior(config.settings)
        if learned and [digest(config.vehicle), digest(config.tire)] == [digest(self.config.vehicle),
                                                                         digest(self.config.tire)]:  # fmt: skip
            prior = {**(prior or {}), **learned}  # a restart on the same car keeps what it learned
        self.config = config
        self.estimator = FrictionEstimator(config.vehicle, config.tire, config.settings, config.force_model, prior)
        self._moment = wheel_moment(config.force_model_name, config.tire)  # the force model's M_z and the tyre's a
        self.imu_frames.configure(config.imu_mount)
        self.gravity = Gravity(config.gravity)
        for topic, timeout in monitor_timeouts(config.timeouts).items():
            self.monitors[topic].timeout = timeout
        self._clear()

    def _clear(self) -> None:
        self._latest: dict[str, PipelineInput] = {}
        self._imu_rotation = IDENTITY
        self._steer: tuple[float, float] | None = None
        self._last_filter_stamp: float | None = None
        self._pending: tuple[float, VehicleMeasurement, StepContext] | None = None
        self.latest_estimate: EstimateReport | None = None
        self._yaw_acceleration = YawAcceleration()
        self._jumps.clear()
        for monitor in self.monitors.values():
            monitor.restart()

    def reconfigure(self, config: PipelineConfig) -> None:
        """Run on a new configuration from now on (a runtime parameter update).

        The filter restarts from its prior: its model changed, so the old
        estimate and covariance are no longer consistent with it; on the same
        vehicle and tyre its calibration states start from what they learned
        (doc/calibration_states.md). Counts stay.
        """
        self.resets += 1
        self._configure(config, self.estimator.calibration())

    def reset(self) -> None:
        """Forget the filter, the latest inputs and the messages waiting in the stamp order; the counts stay.

        For a jump back of the node clock.
        """
        self._order.clear()
        self._restart()

    def _restart(self) -> None:
        """Forget the filter and the inputs (a confirmed jump back of the stamps); counts and calibration stay."""
        self.resets += 1
        self._configure(self.config, self.estimator.calibration())

    def add_static_transform(self, transform: StaticTransform) -> None:
        """Take one /tf_static transform: the IMU's frame may hang below the base frame (:mod:`.imu_frame`)."""
        self.imu_frames.add_transform(transform)

    def feed(self, msg: PipelineInput, source: T, frame: str = "") -> Iterator[Fed[T]]:
        """Take one input message in arrival order: the messages it lets through, in stamp order.

        A message of the leading input (the wheel speeds) releases the others stamped
        at or before it, then is taken itself; another input's message stamped after the
        latest wheel speeds waits for them (:mod:`.ordering`). Call :meth:`run_filter`
        after each item, once its forces are out (module docstring, step 4).

        Parameters
        ----------
        msg : PipelineInput
            The converted message.
        source : object
            Handed back with it in :attr:`Fed.source` (the ROS message, the bag record).
        frame : str
            The body frame the message names, if any (odometry's ``child_frame_id``):
            :attr:`body_frame` once it is accepted.
        """
        due: _Due = (msg, source, frame)
        if input_spec(msg).leads:
            return self._steps([*self._order.wheels(msg.stamp, self.config.time_jump), due])
        return self._steps(self._order.motion(msg.stamp, due))

    def flush(self) -> Iterator[Fed[Any]]:
        """Take every message waiting in the stamp order (no wheel speeds came for a while)."""
        return self._steps(self._order.flush())

    def end_of_input(self) -> None:
        """The inputs have ended (a bag's end, after :meth:`flush`): messages still held for a jump are dropped."""
        for role, reason in self._jumps.discard_all(self.inputs_time(), self.config.time_jump):
            self.monitors[role].drop(reason)

    def _steps(self, due: list[_Due]) -> Iterator[Fed[Any]]:
        for msg, source, frame in due:
            result = self._receive(msg)
            if frame and result.dropped is None and not result.held:
                self.body_frame = frame
            yield Fed(input_spec(msg).role, source, result)
            self.run_filter()  # the caller's :meth:`run_filter` ran it already, unless it did not call it

    def process(self, msg: PipelineInput) -> StepResult:
        """Take one input message already in stamp order and return what it produced, the filter step included.

        What :meth:`feed` does for each message it lets through, with the filter step
        run at once: for callers whose messages are in stamp order (a simulation, tests).
        """
        result = self._receive(msg)
        report = self.run_filter()
        return result if report is None else replace(result, estimate=report)

    def _receive(self, msg: PipelineInput) -> StepResult:
        """Take one input message and return its outputs but the filter step, which it may make due."""
        self._pending = None
        spec = input_spec(msg)
        topic = spec.role
        if isinstance(msg, JointStateInput) and not holds_configured_joints(msg, self.config):
            self.monitors[topic].ignore()  # another publisher's joints: not ours to judge
            return StepResult()
        reason = spec.check(msg, self.config)
        if reason is not None:  # a bad message says nothing about time: checked before its stamp counts
            return self._drop(topic, reason)
        if not math.isfinite(msg.stamp):
            return self._drop(topic, f"non-finite stamp {msg.stamp!r}")
        verdict = self._jumps.judge(msg, self.inputs_time(), self.config.time_jump)
        if verdict.followed is not None:
            if verdict.back:
                self._restart()
            for message in verdict.followed:
                self._take(message)  # no output of their own (module docstring)
            return replace(self._take(msg), reset=verdict.back)
        discarded = None
        for role, reason in verdict.discarded:
            self.monitors[role].drop(reason)
            discarded = (role, reason)
        if verdict.hold:
            return StepResult(held=True, discarded=discarded)
        return replace(self._take(msg), discarded=discarded)

    def _take(self, msg: PipelineInput) -> StepResult:
        """A checked message whose stamp is continuous with the inputs' time."""
        if isinstance(msg, JointStateInput):
            return self._joint_states(msg)
        return self._accept(msg)

    def inputs_time(self) -> float | None:
        """The inputs' time: the latest stamp accepted on any input, None before the first."""
        stamps = [m.last_stamp for m in self.monitors.values() if m.last_stamp is not None]
        return max(stamps) if stamps else None

    def health(self, now: float) -> PipelineHealth:
        """The health snapshot at input time ``now`` (:mod:`.health`)."""
        return PipelineHealth(
            now=now,
            inputs={topic: monitor.status(now) for topic, monitor in self.monitors.items()},
            forces_published=self.forces_published,
            forces_withheld=dict(self.forces_withheld),
            filter_steps=self.filter_steps,
            resets=self.resets,
            estimate=self.latest_estimate,
            imu=self._imu_health(),
            radius_warning=self.estimator.cruise_slip.warning(),
        )

    def _imu_health(self) -> ImuHealth:
        frames, gravity = self.imu_frames, self.gravity
        return ImuHealth(
            frame_id=frames.frame_id,
            rotation=frames.source,
            unknown=dict(frames.unknown),
            tf_static=f"{self.tf_static}; {len(self.static_transforms)} transforms",
            gravity=gravity.verdict,
            gravity_text=gravity.describe(),
            grade=(float(gravity.offset[0]), float(gravity.offset[1])),
            tilt=gravity.tilt,
        )

    def _stamp_problem(self, topic: str, stamp: float) -> str | None:
        """Why the stamp is unusable on ``topic``: the last accepted one again, or before it (out of order)."""
        last = self.monitors[topic].last_stamp
        if last is None or stamp > last:
            return None
        if stamp == last:
            return f"duplicated stamp {stamp!r}"
        return f"out-of-order stamp {stamp!r} before {last!r}"

    def _drop(self, topic: str, reason: str) -> StepResult:
        self.monitors[topic].drop(reason)
        return StepResult(dropped=reason)

    def _accept(self, msg: PipelineInput) -> StepResult:
        """A message of an input other than the wheel speeds: kept as that input's latest value."""
        topic = input_spec(msg).role
        problem = self._stamp_problem(topic, msg.stamp)
        if problem is not None:
            return self._drop(topic, problem)
        self.monitors[topic].accept(msg.stamp)
        if isinstance(msg, OdometryInput):
            self.gravity.odometry(msg)
            self._latest[topic] = msg
            return StepResult()
        assert isinstance(msg, ImuInput)
        base, frame_warning = self.imu_frames.to_base(msg)
        self._imu_rotation = self.imu_frames.rotation
        sample, gravity_warning = self.gravity.take(base)
        self._latest[topic] = sample
        self._yaw_acceleration.add(sample.stamp, sample.yaw_rate)
        return StepResult(warnings=tuple(w for w in (frame_warning, gravity_warning) if w is not None))

    def _joint_states(self, msg: JointStateInput) -> StepResult:
        config = self.config
        names = list(msg.names)
        has_wheels = config.wheel_joints[0] in names
        if config.steer_joints[0] in names:
            problem = self._stamp_problem(STEER, msg.stamp)
            if problem is not None and not has_wheels:
                return self._drop("joint_states", problem)
            if problem is None:
                self.monitors[STEER].accept(msg.stamp)
                fl, fr = (float(msg.positions[names.index(n)]) for n in config.steer_joints)
                self._steer = (fl, fr)
        if not has_wheels:
            return StepResult()
        problem = self._stamp_problem("joint_states", msg.stamp)
        if problem is not None:
            return self._drop("joint_states", problem)
        self.monitors["joint_states"].accept(msg.stamp)
        speeds = [float(msg.velocities[names.index(n)]) for n in config.wheel_joints]
        return self._wheel_step(msg.stamp, speeds)

    def _wheel_step(self, t: float, speeds: list[float]) -> StepResult:
        withheld = self._stale_input(t)
        if withheld is not None:
            return self._withhold(withheld, reason_kind(withheld))
        odom, imu, steer = self._latest.get("odom"), self._latest.get("imu"), self._steer
        assert isinstance(odom, OdometryInput) and isinstance(imu, ImuInput) and steer is not None  # fresh: received
        vx, vy = _velocity_at(odom, self.gravity.kinematic(imu, self._imu_rotation), imu.yaw_rate, t)
        yaw_acceleration = self._yaw_acceleration.value if self.config.settings.yaw_acceleration_channel else None
        measurement = VehicleMeasurement(
            vx=vx, vy=vy, yaw_rate=imu.yaw_rate, steer=steer, wheel_speeds=speeds, ax=imu.ax, ay=imu.ay,
            yaw_acceleration=yaw_acceleration,
        )  # fmt: skip
        model = self.estimator.model
        last = self._last_filter_stamp
        filter_due = last is None or t - last >= self.config.estimator_period * (1.0 - PERIOD_TOLERANCE)
        context = model.prepare(measurement, for_filter=filter_due)
        if filter_due:
            self._pending = (t, measurement, context)
        fx, fy = model.wheel_forces(self.estimator.x, context)  # the calibration states act too
        calibrated = context._replace(slips=model.calibrated(self.estimator.x, context)[0])  # the slips of fx, fy
        mz = np.zeros(4) if self._moment is None else model.wheel_moments(self.estimator.mu, calibrated, *self._moment)
        slips = calibrated.slips
        forces = WheelForces(t, fx, fy, context.fz, slips.kappa, slips.alpha, mz)
        if not np.isfinite((fx, fy, context.fz, forces.kappa, forces.alpha, mz)).all():
            return self._withhold("the tyre model gave a non-finite force", NON_FINITE_FORCE)
        self.forces_published += 1
        return StepResult(forces=forces)

    def run_filter(self) -> EstimateReport | None:
        """The filter step the last message taken made due, if any (module docstring, step 4)."""
        if self._pending is None:
            return None
        t, measurement, context = self._pending
        self._pending = None
        report = self.estimator.step(t, measurement, context)
        self._last_filter_stamp = t
        self.filter_steps += 1
        self.latest_estimate = report
        return report

    def _withhold(self, reason: str, kind: str) -> StepResult:
        """No forces for an accepted wheel-speed message: counted under ``kind``."""
        self.forces_withheld[kind] += 1
        return StepResult(withheld=reason)

    def _stale_input(self, t: float) -> str | None:
        for topic in ("odom", "imu", STEER):
            monitor = self.monitors[topic]
            if not monitor.fresh_at(t):
                last = monitor.last_stamp
                if last is None:
                    return f"no {topic} yet"
                return f"{topic} stale: {t - last:.3f} s old at the wheel-speed stamp"
        return None


def _velocity_at(odom: OdometryInput, acceleration: tuple[float, float], r: float, t: float) -> tuple[float, float]:
    """The body velocity moved from the odometry's stamp to ``t`` with the IMU's kinematic acceleration.

    Planar rigid-body kinematics in the rotating body frame: ``dv_x/dt = a_x + r v_y``,
    ``dv_y/dt = a_y - r v_x``, ``a`` the kinematic acceleration (the specific force less
    gravity, :meth:`.gravity.Gravity.kinematic`). Odometry at 20-50 Hz is up to 50 ms older than a 100 Hz
    wheel-speed message; braking at 0.5 g that is 0.25 m/s, a 1.2 % slip at 20 m/s, so the
    step matters for the slips.
    """
    dt = t - odom.stamp
    ax, ay = acceleration
    return odom.vx + (ax + r * odom.vy) * dt, odom.vy + (ay - r * odom.vx) * dt
