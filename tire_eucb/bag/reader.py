"""Streaming reader of rosbag2 bags (sqlite3 and MCAP): the pipeline's inputs and the simulator's truth.

:class:`BagReader` opens a bag folder (``metadata.yaml`` plus storage files) or
one ``.mcap`` / ``.db3`` file, and :meth:`BagReader.records` yields one
:class:`BagRecord` per message of the input topics (``joint_states``, ``odom``,
``imu``) and, when present, of the truth topics of a simulated bag
(``/truth/friction``, ``/truth/tire_forces/fl`` ...), in log-time order: the
order a live node would have received them. Nothing is held beyond the current
message, so memory does not grow with the bag.

What a bag can do wrong and what the reader does:

- not a bag, unreadable metadata, an unopenable storage file: :class:`BagError`;
- an MCAP file cut short (a recording that was killed: no summary, no footer):
  read from the start up to the first incomplete record, with a warning;
- a corrupt record in the middle (sqlite3 or MCAP): the stream stops there,
  :attr:`BagReader.stopped` says where; what was read stays valid;
- an input topic of an unexpected type: skipped with a warning naming it;
- a message that does not deserialise: skipped and counted per topic.

Duplicated, out-of-order and missing stamps are not judged here: the pipeline
drops them exactly as the live node does, and the replay summary reports them.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from rosbags.interfaces import Connection
from rosbags.rosbag2 import Reader

from tire_eucb.bag.input_cdr import NO_ORIENTATION, decode_input
from tire_eucb.bag.mcap_salvage import SalvagedMcap
from tire_eucb.bag.messages import TYPESTORE, VECTOR3_STAMPED, WRENCH_STAMPED, header_seconds
from tire_eucb.bag.sqlite_salvage import SalvagedSqlite
from tire_eucb.errors import BagError, UsageError
from tire_eucb.input_file import BAG_METADATA
from tire_eucb.pipeline.imu_frame import StaticTransform
from tire_eucb.pipeline.input_table import INPUTS, ROLES
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput
from tire_eucb.pipeline.output_topics import bag_topic
from tire_eucb.vehicle.wheels import WHEEL_NAMES
from tire_eucb.yaml_file import read_yaml

DEFAULT_TOPICS: dict[str, str] = {
    **{spec.role: bag_topic(spec.default_topic) for spec in INPUTS},
    "truth_friction": "/truth/friction",
    **{f"truth_forces_{w}": f"/truth/tire_forces/{w}" for w in WHEEL_NAMES},
}
"""Bag topic of each role; ``--topic ROLE=NAME`` changes one."""

EXPECTED_TYPES: dict[str, str] = {
    **{spec.role: spec.ros_type for spec in INPUTS},
    "truth_friction": VECTOR3_STAMPED,
    **{f"truth_forces_{w}": WRENCH_STAMPED for w in WHEEL_NAMES},
}
"""Message type each role must have."""

TF_STATIC = "/tf_static"
"""The static transforms' topic: the IMU's frame may be among them."""
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
"""Its type."""

_STORAGE_SUFFIXES = (".mcap", ".db3")

Storage = Reader | SalvagedMcap | SalvagedSqlite
"""What the reader streams from: rosbags' reader, or a damaged file read directly."""


@dataclass(frozen=True, slots=True)
class TruthFriction:
    """``/truth/friction`` of a simulated bag: the road's friction coefficients."""

    stamp: float
    """``header.stamp`` [s]."""
    mu_x: float
    """True longitudinal friction coefficient [-]."""
    mu_y: float
    """True lateral friction coefficient [-]."""


@dataclass(frozen=True, slots=True)
class TruthForce:
    """``/truth/tire_forces/<wheel>`` of a simulated bag, wheel frame."""

    stamp: float
    """``header.stamp`` [s]."""
    wheel: int
    """Wheel index, 0..3 for FL, FR, RL, RR."""
    fx: float
    """True longitudinal force [N]."""
    fy: float
    """True lateral force [N]."""
    fz: float
    """True vertical load [N]."""


RecordValue = JointStateInput | OdometryInput | ImuInput | TruthFriction | TruthForce
"""What one message becomes."""


class BagRecord(NamedTuple):
    """One message of the bag, converted."""

    log_time: int
    """When the recorder received it [ns]."""
    role: str
    """Key of :data:`DEFAULT_TOPICS`."""
    stamp_ns: int
    """Its ``header.stamp`` exactly [ns] (``value.stamp`` is the same in float seconds)."""
    value: RecordValue
    """The converted message."""
    child_frame_id: str = ""
    """``child_frame_id`` of an odometry message (the body frame), else empty."""


def parse_topic_remaps(items: Sequence[str]) -> dict[str, str]:
    """The topics of each role, defaults updated by ``ROLE=NAME`` items.

    Parameters
    ----------
    items : sequence of str
        E.g. ``["joint_states=/car/joint_states", "odom=/ekf/odom"]``; a name
        without a leading slash gets one (bag topics are absolute).

    Returns
    -------
    dict
        Role to bag topic.

    Raises
    ------
    UsageError
        On an item without ``=``, an unknown role or an empty name.
    """
    topics = dict(DEFAULT_TOPICS)
    for item in items:
        role, sep, name = item.partition("=")
        role, name = role.strip().lstrip("/"), name.strip()
        if not sep or not name:
            raise UsageError(f"--topic {item!r}: expected ROLE=NAME, e.g. odom=/my/odom")
        if role not in topics:
            raise UsageError(f"--topic {item!r}: unknown role {role!r}; roles are {', '.join(topics)}")
        topics[role] = name if name.startswith("/") else f"/{name}"
    return topics


def _stamp_ns(header: Any) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _decode(role: str, raw: bytes | memoryview, msgtype: str) -> tuple[int, RecordValue, str] | None:
    """(stamp [ns], converted value, child_frame_id) of a message, None if it does not deserialise.

    An input message is read straight from its bytes (:mod:`.input_cdr`); what that refuses,
    and the truth topics, go through rosbags.
    """
    if role in ROLES:
        try:
            value, stamp_ns, child = decode_input(raw, msgtype)
        except ValueError:
            pass
        else:
            return stamp_ns, value, child
    try:
        msg: Any = TYPESTORE.deserialize_cdr(raw, msgtype)  # a ROS message of any type, at the bag boundary
        return _stamp_ns(msg.header), _convert(role, msg), msg.child_frame_id if role == "odom" else ""
    except Exception:  # a corrupt message is skipped, whatever the decoder raised
        return None


def _convert(role: str, msg: Any) -> RecordValue:
    """The pipeline input or truth record of a deserialised message."""
    stamp = header_seconds(msg.header)
    if role == "joint_states":
        return JointStateInput(stamp, list(msg.name), msg.position, msg.velocity)
    if role == "odom":
        twist = msg.twist.twist
        return OdometryInput(stamp, float(twist.linear.x), float(twist.linear.y), float(twist.angular.z))
    if role == "imu":
        return imu_record(stamp, msg)
    if role == "truth_friction":
        return TruthFriction(stamp, float(msg.vector.x), float(msg.vector.y))
    force = msg.wrench.force
    return TruthForce(stamp, WHEEL_NAMES.index(role.rsplit("_", 1)[1]), float(force.x), float(force.y), float(force.z))


def imu_record(stamp: float, msg: Any) -> ImuInput:
    """The :class:`ImuInput` of a deserialised ``sensor_msgs/Imu``: every field the pipeline reads (REP-145)."""
    acc, gyro, q = msg.linear_acceleration, msg.angular_velocity, msg.orientation
    given = float(msg.orientation_covariance[0]) != NO_ORIENTATION
    orientation = (float(q.x), float(q.y), float(q.z), float(q.w)) if given else None
    return ImuInput(
        stamp, float(acc.x), float(acc.y), float(gyro.z), float(acc.z), float(gyro.x), float(gyro.y),
        str(msg.header.frame_id), orientation,
    )  # fmt: skip


class BagReader:
    """A bag opened for streaming its input and truth topics (module docstring).

    Parameters
    ----------
    path : str or Path
        A rosbag2 folder, or the ``.mcap`` / ``.db3`` file of one.
    topics : mapping, optional
        Role to bag topic (:func:`parse_topic_remaps`); default :data:`DEFAULT_TOPICS`.

    Raises
    ------
    BagError
        If the path is not a bag or cannot be opened; the message names it.

    Attributes
    ----------
    warnings : list of str
        What was skipped and why, one line each.
    stopped : str or None
        Why reading stopped before the end (a corrupt or truncated file), else None.
    """

    def __init__(self, path: str | Path, topics: Mapping[str, str] | None = None) -> None:
        self.path = Path(path)
        self.topics = dict(DEFAULT_TOPICS if topics is None else topics)
        self.warnings: list[str] = []
        self.stopped: str | None = None
        self.undecodable: Counter[str] = Counter()
        self.counts: Counter[str] = Counter()
        self._storage, self._connections = self._open()
        self.bag_topics = {c.topic: c.msgtype for c in self._connections}
        self.roles = self._select_roles()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the storage."""
        self._storage.close()

    @property
    def start_time(self) -> int:
        """Log time of the bag's first message [ns], 0 when unknown."""
        start = int(self._storage_metadata("start_time"))
        return start if start < 2**62 else 0

    @property
    def duration(self) -> int:
        """Log time from the first to the last message [ns], 0 when unknown (a truncated file)."""
        return int(self._storage_metadata("duration"))

    @property
    def connections(self) -> list[Connection]:
        """Every connection of the bag (topic and type), whatever the roles."""
        return list(self._connections)

    def raw_messages(self, connections: Sequence[Connection]) -> Iterator[tuple[Connection, int, bytes | memoryview]]:
        """The messages of ``connections`` as recorded (serialised), in log-time order, salvaged as in :meth:`records`.

        Counted per topic in :attr:`counts`; a storage error ends the stream and sets :attr:`stopped`.
        """
        self.counts.clear()
        self.stopped = None
        last_log = self.start_time
        try:
            for message in self._messages(list(connections)):
                self.counts[message[0].topic] += 1
                last_log = message[1]
                yield message
        except Exception as err:  # a corrupt storage ends the readable part
            self.stopped = self._unreadable(err, last_log)
        else:
            self.stopped = self._short(list(connections), last_log)

    def static_transforms(self) -> list[StaticTransform]:
        """The rotations of the bag's /tf_static (``tf2_msgs/msg/TFMessage``), in log-time order.

        Read in a pass of their own before the inputs, so that the IMU's first sample finds
        its frame whenever the recording has it. A message that does not deserialise, or a
        storage error, ends this pass with a warning; the inputs are read as ever.
        """
        connections = [c for c in self._connections if c.topic == TF_STATIC and c.msgtype == TF_MESSAGE]
        found: list[StaticTransform] = []
        try:
            for _, _, raw in self._storage.messages(connections) if connections else ():
                msg: Any = TYPESTORE.deserialize_cdr(raw, TF_MESSAGE)  # a ROS message, at the bag boundary
                for t in msg.transforms:
                    q = t.transform.rotation
                    found.append(StaticTransform(t.header.frame_id, t.child_frame_id, (q.x, q.y, q.z, q.w)))
        except Exception as err:  # a damaged /tf_static costs the transforms after it, not the replay
            self.warnings.append(
                f"{self.path}: {TF_STATIC} unreadable ({_one_line(err)}); kept {len(found)} transforms"
            )
        return found

    def present(self, role: str) -> bool:
        """The bag has the role's topic with the expected type."""
        return role in self.roles

    def _storage_metadata(self, key: str) -> int:
        """A key of rosbags' metadata; 0 (unknown) for a damaged file read directly."""
        storage = self._storage
        return int(getattr(storage, key)) if isinstance(storage, Reader) else 0

    def _open(self) -> tuple[Storage, list[Connection]]:
        path = self.path
        if not path.exists():
            raise BagError(f"{path}: no such bag folder or file")
        if path.is_dir() and not (path / "metadata.yaml").exists():
            file = _storage_file(path)
            if file is None:
                raise BagError(
                    f"{path}: not a rosbag2 folder (no metadata.yaml and not exactly one .mcap or .db3 file)"
                )
            self.warnings.append(f"{path}: no metadata.yaml; reading {file.name} alone")
            path = file
        elif path.is_file() and path.suffix not in _STORAGE_SUFFIXES:
            raise BagError(f"{path}: not a bag (expected a rosbag2 folder, a .mcap or a .db3 file)")
        try:
            if path.is_dir():  # rosbags reads metadata.yaml unbounded: a FIFO would block, a bomb expand
                read_yaml(path / "metadata.yaml", BAG_METADATA, BagError)
            reader = Reader(path)
            reader.open()
        except Exception as err:  # rosbags, apsw and yaml errors alike mean an unreadable bag
            return self._open_damaged(path, _one_line(err))
        return reader, list(reader.connections)

    def _open_damaged(self, path: Path, error: str) -> tuple[Storage, list[Connection]]:
        """The bag's one storage file, when rosbags cannot open the bag (module docstring).

        Its metadata.yaml may be what is broken: the file is tried alone with rosbags first.
        Then an MCAP file is walked record by record (:mod:`.mcap_salvage`) and a sqlite3
        file read row by row (:mod:`.sqlite_salvage`).
        """
        file = _storage_file(path)
        if file is None:
            raise BagError(f"{self.path}: cannot open bag: {error}")
        storage: Storage
        try:
            if file != path:
                storage = Reader(file)
                storage.open()
                self.warnings.append(f"{self.path}: {error}; read {file.name} alone")
            elif file.suffix == ".mcap":
                storage = SalvagedMcap(file)
                storage.open()
                self.warnings.append(f"{self.path}: {error}; read {file.name} record by record from its start")
            else:
                storage = SalvagedSqlite(file)
                self.warnings.append(f"{self.path}: {error}; read the rows of {file.name} directly")
        except Exception:  # not even that: nothing of the bag is readable
            if file != path:
                return self._open_damaged(file, error)
            raise BagError(f"{self.path}: cannot open bag: {error}") from None
        return storage, list(storage.connections)

    def _messages(self, wanted: list[Connection]) -> Iterator[tuple[Connection, int, bytes | memoryview]]:
        """The storage's messages of ``wanted``; if rosbags fails inside an MCAP file, the rest walked.

        rosbags reads an indexed file chunk by chunk and raises on a chunk whose records no
        longer parse, before yielding any of it; a short recording is a single chunk. Then
        the file is walked record by record (:class:`.mcap_salvage.SalvagedMcap`) for the
        messages after the last one yielded: the damaged chunk's records up to the damage,
        and the chunks after it.
        """
        last: int | None = None
        try:
            for message in self._storage.messages(wanted):
                last = message[1]
                yield message
        except Exception as err:
            file = _storage_file(self.path) if isinstance(self._storage, Reader) else None
            if file is None or file.suffix != ".mcap":
                raise
            self.warnings.append(f"{self.path}: {_one_line(err)}; read the rest of {file.name} record by record")
            walk = SalvagedMcap(file)
            walk.open()
            try:
                by_id = {c.id: c for c in wanted}
                same = [c for c in walk.connections if c.id in by_id and c.topic == by_id[c.id].topic]
                for conn, log_time, raw in walk.messages(same):
                    if last is None or log_time > last:
                        yield by_id[conn.id], log_time, raw
            finally:
                walk.close()

    def _unreadable(self, err: Exception, last_log: int) -> str:
        """Why the stream ended at a storage error."""
        return (
            f"{self.path}: unreadable after log time {last_log * 1e-9:.3f} s "
            f"({type(err).__name__}: {_one_line(err)}); kept the {sum(self.counts.values())} messages before"
        )

    def _short(self, wanted: list[Connection], last_log: int) -> str | None:
        """Why the stream ended before the file's end without an error, or None if it did not.

        A file cut short ends inside a record (:class:`.mcap_salvage.SalvagedMcap`). An indexed
        file whose chunk was overwritten in the middle reads without an error in rosbags (its
        records no longer parse, and what follows in that chunk is skipped), but yields fewer
        messages than its index counts.
        """
        storage = self._storage
        if isinstance(storage, SalvagedMcap):
            if storage.stopped_at is None:
                return None
            return (
                f"{self.path}: the file ends inside the record at byte {storage.stopped_at} "
                f"(of {storage.data_end}), after log time {last_log * 1e-9:.3f} s; "
                f"kept the {sum(self.counts.values())} messages before"
            )
        read = sum(self.counts.values()) + sum(self.undecodable.values())
        indexed = sum(c.msgcount for c in wanted)
        if read >= indexed:
            return None
        return (
            f"{self.path}: damaged: {read} of the {indexed} messages the bag's index counts on the topics read "
            f"could be read, the last at log time {last_log * 1e-9:.3f} s"
        )

    def _select_roles(self) -> dict[str, list[Connection]]:
        roles: dict[str, list[Connection]] = {}
        for role, topic in self.topics.items():
            conns = [c for c in self._connections if c.topic == topic]
            good = [c for c in conns if c.msgtype == EXPECTED_TYPES[role]]
            for c in conns:
                if c.msgtype != EXPECTED_TYPES[role]:
                    self.warnings.append(
                        f"{self.path}: topic {topic} has type {c.msgtype}, expected {EXPECTED_TYPES[role]}: skipped"
                    )
            if good:
                roles[role] = good
        return roles

    def records(self) -> Iterator[BagRecord]:
        """The messages of the present roles, converted, in log-time order.

        A message that does not deserialise is skipped and counted in
        :attr:`undecodable`; a storage error ends the stream and sets :attr:`stopped`.
        """
        role_of = {c.id: role for role, conns in self.roles.items() for c in conns}
        wanted = [c for conns in self.roles.values() for c in conns]
        if not wanted:
            return
        last_log = self.start_time
        try:
            for conn, log_time, raw in self._messages(wanted):
                role = role_of[conn.id]
                decoded = _decode(role, raw, conn.msgtype)
                if decoded is None:
                    self.undecodable[conn.topic] += 1
                    continue
                self.counts[role] += 1
                last_log = log_time
                yield BagRecord(log_time, role, *decoded)
        except Exception as err:  # a corrupt storage ends the readable part
            self.stopped = self._unreadable(err, last_log)
        else:
            self.stopped = self._short(wanted, last_log)
        for topic, n in self.undecodable.items():
            self.warnings.append(f"{self.path}: {n} messages on {topic} did not deserialise: skipped")


def _storage_file(path: Path) -> Path | None:
    """The one storage file of a bag folder, or the file itself; None if there is not exactly one."""
    files = sorted(p for p in path.iterdir() if p.suffix in _STORAGE_SUFFIXES) if path.is_dir() else [path]
    return files[0] if len(files) == 1 else None


def _one_line(err: Exception) -> str:
    """An error's message on one line (a YAML error spans several)."""
    return " ".join(str(err).split())
