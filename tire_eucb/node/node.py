"""The ``tire_eucb_node``: ROS I/O around :class:`tire_eucb.pipeline.pipeline.Pipeline`.

Each input message is converted (:mod:`.conversions`) and handed to the
pipeline, which checks it, decides staleness at its stamp, steps the filter at
its rate and computes the forces. This node only publishes what comes back:

* ``tire_forces/fl|fr|rl|rr`` (``geometry_msgs/WrenchStamped``) for each usable
  wheel-speed message, stamped with that message's stamp (torque.z the aligning
  moment where the force model gives it, else 0: ``/diagnostics`` says which);
* ``friction`` (``geometry_msgs/Vector3Stamped``, x = mu_x, y = mu_y) on each
  filter step, stamped with the input that stepped it, in the body frame
  (the latest odom ``child_frame_id``);
* reads ``/tf_static`` (transient local) for the IMU's frame when ``tf2_msgs`` can be
  imported (it has no PyPI wheel: without a ROS install the node says so once and in
  ``/diagnostics``, and the IMU's mount comes from the ``imu.mount_*`` parameters);
* ``/diagnostics`` every ``diagnostics.period`` of wall time
  (:mod:`tire_eucb.pipeline.diagnostics`, ages at the node clock, so with
  ``use_sim_time`` at the ``/clock`` time), and the node's intake
  (:mod:`.intake`: input messages lost before their callback, callbacks run
  late, processing time per message; WARN when it falls behind).

One subscription per input of :data:`tire_eucb.pipeline.input_table.INPUTS`, on
the input's role as topic name. Odom and imu messages stamped after the latest
wheel speeds wait for them in the pipeline (:meth:`Pipeline.feed
<tire_eucb.pipeline.pipeline.Pipeline.feed>`, :mod:`tire_eucb.pipeline.ordering`),
so it sees the inputs in stamp order even when the executor, after a stall,
drains the three queues at different paces.

A dropped message or withheld output is logged as a warning at most once per
``diagnostics.warn_throttle`` seconds per kind of reason, and counted in
``/diagnostics``; so are resets. A backwards jump of the node clock (a bag played in a loop
with ``/clock``) resets the pipeline if it holds inputs stamped after the new
time; the pipeline resets itself on a confirmed backwards jump of the stamps.
"""

from __future__ import annotations

import importlib.util
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType, JumpThreshold, TimeJump
from rclpy.duration import Duration
from rclpy.event_handler import QoSMessageLostInfo, SubscriptionEventCallbacks, UnsupportedEventTypeError
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription
from rclpy.timer import Timer

from tire_eucb.errors import ParameterError, TireEucbError
from tire_eucb.estimation.calibration_file import write_calibration
from tire_eucb.node.conversions import (
    CONVERTERS,
    TF_MESSAGE,
    diagnostic_array,
    fill_wrenches,
    friction_message,
    message_class,
    stamp_seconds,
    static_transforms,
)
from tire_eucb.node.intake import Intake
from tire_eucb.node.parameters import declare_parameters, updated_values
from tire_eucb.pipeline.config import PipelineConfig, pipeline_config
from tire_eucb.pipeline.diagnostics import diagnostic_statuses
from tire_eucb.pipeline.health import PipelineHealth, reason_kind
from tire_eucb.pipeline.input_table import INPUTS, InputSpec
from tire_eucb.pipeline.output_topics import DIAGNOSTICS_TOPIC, FORCE_TOPICS, FRICTION_TOPIC
from tire_eucb.pipeline.parameters import NODE_NAME, ParameterValue, as_number, resolve_tire_file
from tire_eucb.pipeline.pipeline import Fed, Pipeline, StepResult

OUTPUT_DEPTH = 100
"""Queue depth of the output publishers (reliable): room for a burst of 1 kHz wheel speeds."""

TF_STATIC_TOPIC = "/tf_static"
"""The static transforms (tf2's latched topic); the IMU's frame may be among them."""

TF_STATIC_DEPTH = 100
"""Queue depth of /tf_static: every static transform of a robot, sent at once by each publisher."""

SEQUENCE_UNSUPPORTED = 2**64 - 1
"""``RMW_MESSAGE_INFO_SEQUENCE_NUMBER_UNSUPPORTED``: the RMW gives no sequence number."""


class TireEucbNode(Node):
    """Tyre forces and friction estimate from joint_states, odom and imu (module docstring).

    Parameters
    ----------
    params_folder : Path
        Folder a relative ``tire_file`` is taken from (that of the parameter file).
    **kwargs
        Passed to :class:`rclpy.node.Node` (``context``, ``parameter_overrides``...).

    Raises
    ------
    ParameterError
        If the parameters give an invalid configuration (a missing tyre file...).
    rclpy.exceptions.ParameterException
        If a parameter file gives a value of the wrong type or out of range.
    """

    def __init__(self, params_folder: Path, **kwargs: object) -> None:
        super().__init__(NODE_NAME, **kwargs)  # type: ignore[arg-type]
        self._params_folder = params_folder
        values = resolve_tire_file(declare_parameters(self), params_folder)
        self._pipeline = Pipeline(pipeline_config(values, "parameters"))
        self._values = self._pipeline.config.values
        self._pending: tuple[dict[str, ParameterValue], PipelineConfig, bool] | None = None
        self._last_warning: dict[str, float] = {}
        self._previous_health: PipelineHealth | None = None
        self._wheels_arrived = False
        self._intake = Intake(*self._intake_settings())
        self._last_diagnostics = time.monotonic()
        self._force_publishers = [self.create_publisher(WrenchStamped, t, OUTPUT_DEPTH) for t in FORCE_TOPICS]
        self._wrenches = [WrenchStamped() for _ in FORCE_TOPICS]
        self._friction_publisher = self.create_publisher(Vector3Stamped, FRICTION_TOPIC, OUTPUT_DEPTH)
        self._diagnostics_publisher = self.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self._input_subscriptions: list[Subscription] = []
        self._subscribe()
        self._tf_static = self._subscribe_tf_static()
        self._diagnostics_timer = self._start_diagnostics()
        self._jump_handler = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None, min_backward=Duration(nanoseconds=-1), on_clock_change=False),
            post_callback=self._on_time_jump,
        )
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        tyre, model = self.config.tire_file, self.config.force_model_name
        Node.get_logger(self).info(f"running on tyre {tyre}, force model {model}")

    @property
    def config(self) -> PipelineConfig:
        """The configuration the pipeline runs on."""
        return self._pipeline.config

    def save_calibration(self) -> None:
        """Write the learned calibration to ``calibration_file`` (on a clean stop; doc/calibration_states.md).

        Nothing without a file, without calibration states, or before the first filter step; a
        file that cannot be written is an error in the log, not a traceback.
        """
        path, states = self.config.calibration_file, self._pipeline.estimator.calibration()
        if path is None or not states or self._pipeline.filter_steps == 0:
            return
        try:
            write_calibration(path, states, self.config.vehicle, self.config.tire)
        except TireEucbError as err:
            Node.get_logger(self).error(f"calibration not saved: {err}")
            return
        Node.get_logger(self).info(f"calibration saved to {path}")

    @property
    def pipeline(self) -> Pipeline:
        """The pipeline (read it, do not feed it: the subscriptions do)."""
        return self._pipeline

    def _input_qos(self) -> QoSProfile:
        values = self._values
        reliable = ReliabilityPolicy.RELIABLE if values["qos.reliable"] else ReliabilityPolicy.BEST_EFFORT
        return QoSProfile(
            reliability=reliable,
            history=HistoryPolicy.KEEP_LAST,
            depth=int(as_number(values["qos.depth"])),
            durability=DurabilityPolicy.VOLATILE,
        )

    def _subscribe(self) -> None:
        for subscription in self._input_subscriptions:
            self.destroy_subscription(subscription)
        qos = self._input_qos()
        self._input_subscriptions = [self._subscription(spec, qos) for spec in INPUTS]

    def _subscription(self, spec: InputSpec, qos: QoSProfile) -> Subscription:
        kind, topic = message_class(spec.ros_type), spec.default_topic
        take = self._taking(spec, self._on_input(spec))
        try:
            events = self._lost_events(spec.role)
            # rclpy also calls (msg, info) callbacks; its type says (msg) only
            return self.create_subscription(kind, topic, take, qos, event_callbacks=events)  # type: ignore[arg-type]
        except UnsupportedEventTypeError:  # an RMW without the message-lost event: the rest still counts
            return self.create_subscription(kind, topic, take, qos)  # type: ignore[arg-type]  # as above

    def _subscribe_tf_static(self) -> Subscription | None:
        """/tf_static, latched (transient local), for the IMU's frame; None when tf2_msgs cannot be imported."""
        if importlib.util.find_spec(TF_MESSAGE.split("/")[0]) is None:
            self._pipeline.tf_static = "not read: tf2_msgs is not importable"
            Node.get_logger(self).warning(
                "tf2_msgs is not importable (it has no PyPI wheel; source a ROS install to get it): /tf_static is "
                "not read, the IMU's rotation into frames.base comes from imu.mount_roll, mount_pitch, mount_yaw"
            )
            return None
        qos = QoSProfile(
            reliability=ReliabilityPolicy.RELIABLE,
            history=HistoryPolicy.KEEP_LAST,
            depth=TF_STATIC_DEPTH,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self._pipeline.tf_static = f"subscribed to {TF_STATIC_TOPIC}"

        def on_tf_static(msg: Any) -> None:
            for transform in static_transforms(msg):
                self._pipeline.add_static_transform(transform)

        return self.create_subscription(message_class(TF_MESSAGE), TF_STATIC_TOPIC, on_tf_static, qos)

    def _intake_settings(self) -> tuple[dict[str, float], float, float]:
        values = self._values
        late_after, share = values["diagnostics.late_after"], values["diagnostics.lost_share"]
        return dict(self.config.timeouts), as_number(late_after), as_number(share)

    def _lost_events(self, topic: str) -> SubscriptionEventCallbacks:
        """The middleware's message-lost event counted in the intake (where the RMW has one)."""

        def lost(info: QoSMessageLostInfo) -> None:
            self._intake.middleware_lost(topic, int(info.total_count_change))

        return SubscriptionEventCallbacks(message_lost=lost)

    def _taking(self, spec: InputSpec, callback: Callable[[Any], None]) -> Callable[[Any, dict[str, Any]], None]:
        """``callback`` with the message counted in the intake (:mod:`.intake`) and its duration measured."""

        def take(msg: Any, info: dict[str, Any]) -> None:
            start = time.perf_counter()
            sequence = info.get("publication_sequence_number")
            received = info.get("received_timestamp")
            wait = (time.time_ns() - received) * 1e-9 if received else None
            stamp: float | None = stamp_seconds(msg.header.stamp)
            if spec.leads and self.config.wheel_joints[0] not in msg.name:
                stamp = None  # steer angles alone: their stamps are no wheel-speed period
            usable = isinstance(sequence, int) and 0 < sequence < SEQUENCE_UNSUPPORTED
            self._intake.receive(spec.role, sequence if usable else None, stamp, wait)
            callback(msg)
            self._intake.processed(time.perf_counter() - start)

        return take

    def _start_diagnostics(self) -> Timer:
        # steady clock: /diagnostics keeps coming when /clock stops, and then says so
        period = as_number(self._values["diagnostics.period"])
        return self.create_timer(period, self._publish_diagnostics, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _on_input(self, spec: InputSpec) -> Callable[[Any], None]:
        """The callback of one input: convert, feed, publish."""
        convert = CONVERTERS[spec.role]

        def on_message(msg: Any) -> None:
            if spec.leads:
                self._wheels_arrived = True
            for fed in self._pipeline.feed(convert(msg), msg, getattr(msg, "child_frame_id", "")):
                self._publish(fed)

        return on_message

    def _publish(self, fed: Fed[Any]) -> None:
        """Publish what one input message produced: its forces, then the filter step it made due."""
        stamp = fed.source.header.stamp
        self._handle(fed.role, fed.result, stamp)
        report = self._pipeline.run_filter()  # after the forces are out: their latency leaves the filter out
        if report is not None:
            self._friction_publisher.publish(friction_message(report, stamp, self._pipeline.body_frame))

    def _handle(self, topic: str, result: StepResult, stamp: Time) -> None:
        """Publish the forces of one input message, and warn about what it did not give."""
        if result.reset:
            self._warn("reset", f"{topic}: stamps jumped back by more than time_jump: pipeline reset")
        if result.discarded is not None:
            held_topic, reason = result.discarded
            self._warn(f"{held_topic}: {reason_kind(reason)}", f"{held_topic}: dropped: {reason}")
        if result.dropped is not None:
            self._warn(f"{topic}: {reason_kind(result.dropped)}", f"{topic}: dropped: {result.dropped}")
        if result.withheld is not None:
            self._warn(f"forces: {reason_kind(result.withheld)}", f"no forces: {result.withheld}")
        for warning in result.warnings:
            self._warn(reason_kind(warning), warning)
        if result.forces is not None:
            fill_wrenches(self._wrenches, result.forces, stamp, self.config.wheel_frames)
            for publisher, msg in zip(self._force_publishers, self._wrenches, strict=True):
                publisher.publish(msg)

    def _warn(self, kind: str, text: str) -> None:
        now = time.monotonic()
        last = self._last_warning.get(kind)
        if last is None or now - last >= as_number(self._values["diagnostics.warn_throttle"]):
            self._last_warning[kind] = now
            Node.get_logger(self).warning(text)

    def _publish_diagnostics(self) -> None:
        if not self._wheels_arrived:  # nothing releases held odom and imu: hand them on now
            for fed in self._pipeline.flush():
                self._publish(fed)
        self._wheels_arrived = False
        now = self.get_clock().now()
        health = self._pipeline.health(now.nanoseconds * 1e-9)
        records = diagnostic_statuses(health, self.config, self._previous_health, self.get_name())
        self._previous_health = health
        wall = time.monotonic()
        records.append(self._intake.status(self.get_name(), wall - self._last_diagnostics))
        self._last_diagnostics = wall
        self._diagnostics_publisher.publish(diagnostic_array(records, now.to_msg()))

    def _on_time_jump(self, jump: TimeJump) -> None:
        if jump.delta.nanoseconds >= 0:
            return
        now = self.get_clock().now().nanoseconds * 1e-9
        latest = self._pipeline.inputs_time()
        if latest is not None and latest > now:
            self._warn("reset", f"clock jumped back by {-jump.delta.nanoseconds * 1e-9:.3f} s: pipeline reset")
            self._pipeline.reset()

    def _check_parameters(self, changes: list[Parameter]) -> SetParametersResult:
        """Accept the changes only if they give a valid configuration (called before they are stored)."""
        try:
            self._pending = updated_values(self._values, changes, self._params_folder)
        except ParameterError as err:
            self._pending = None
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, changes: list[Parameter]) -> None:
        """Run on the configuration checked by :meth:`_check_parameters` (called after the change is stored)."""
        if self._pending is None:
            return
        values, config, pipeline_affected = self._pending
        self._pending = None
        old, self._values = self._values, values
        self._intake.configure(*self._intake_settings())
        if pipeline_affected:
            self._pipeline.reconfigure(config)
            Node.get_logger(self).info(f"reconfigured ({', '.join(p.name for p in changes)}): filter restarted")
        if any(old[name] != values[name] for name in ("qos.reliable", "qos.depth")):
            self._subscribe()
        if old["diagnostics.period"] != values["diagnostics.period"]:
            self.destroy_timer(self._diagnostics_timer)
            self._diagnostics_timer = self._start_diagnostics()
