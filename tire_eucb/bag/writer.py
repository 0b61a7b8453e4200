"""Writers of rosbag2 storage over ``rosbags.rosbag2.Writer``: a bag in any message order, or one MCAP file.

:class:`BagWriter` writes message objects to a bag folder (MCAP by default). Messages
are serialised (CDR) as they are given and kept in memory; on close they are written
in timestamp order (stable: equal timestamps keep the order given), so callers may
write topic by topic. Closing happens on leaving the ``with`` block also when an
exception leaves it, so an interrupted run still leaves a valid bag with what was
given so far. Memory: the serialised messages, about 100-400 bytes each (a 60 s
simulation is ~10 MB).

Example::

    with BagWriter(path) as bag:
        bag.write("/friction", VECTOR3_STAMPED, stamp_ns(t), vector3_stamped(t, 0.9, 0.9))

:class:`McapFileWriter` writes messages already serialised, in the order given, straight
to disk, into a single ``.mcap`` file (no bag folder, no ``metadata.yaml``): the
replay's ``results.mcap``, which grows with the bag replayed.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from types import TracebackType
from typing import Final

from rosbags.interfaces import (
    Connection,
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer

from tire_eucb.bag.messages import TYPESTORE

STORAGE = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}
"""Storage plugins by their rosbag2 names."""

BAG_VERSION: Final = 9
"""rosbag2 metadata version (Jazzy)."""

_FOREVER = QosTime(sec=9223372036, nsec=854775807)
"""rmw's infinite duration, as rosbag2 records it."""

LATCHED_QOS = Qos(
    history=QosHistory.KEEP_LAST,
    depth=1,
    reliability=QosReliability.RELIABLE,
    durability=QosDurability.TRANSIENT_LOCAL,
    deadline=_FOREVER,
    lifespan=_FOREVER,
    liveliness=QosLiveliness.AUTOMATIC,
    liveliness_lease_duration=_FOREVER,
    avoid_ros_namespace_conventions=False,
)
"""The QoS tf2's static broadcaster offers on /tf_static (reliable, transient local, depth 1): recorded with
the topic so that ``ros2 bag play`` republishes it latched and late subscribers still get it."""


class BagWriter:
    """Write messages to a new rosbag2 folder (module docstring).

    Parameters
    ----------
    path : str or Path
        The bag folder; must not exist.
    storage : str
        ``"mcap"`` (default) or ``"sqlite3"``.
    """

    def __init__(self, path: str | Path, storage: str = "mcap") -> None:
        self.path = Path(path)
        self.storage = STORAGE[storage]
        self._pending: list[tuple[int, int, str, bytes]] = []
        self._types: dict[str, str] = {}
        self._latched: set[str] = set()

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.close()

    def latch(self, topic: str) -> None:
        """Record ``topic`` with :data:`LATCHED_QOS` (a /tf_static)."""
        self._latched.add(topic)

    def write(self, topic: str, msgtype: str, timestamp_ns: int, message: object) -> None:
        """Add one message.

        Parameters
        ----------
        topic : str
            Topic name, e.g. ``"/joint_states"``.
        msgtype : str
            ROS type, e.g. ``"sensor_msgs/msg/JointState"``; one per topic.
        timestamp_ns : int
            Bag (receive) timestamp [ns].
        message : object
            A message object of the Jazzy typestore (:mod:`tire_eucb.bag.messages`).

        Raises
        ------
        ValueError
            If the topic was given another type before.
        """
        known = self._types.setdefault(topic, msgtype)
        if known != msgtype:
            raise ValueError(f"topic {topic!r} has type {known!r}, got a {msgtype!r}")
        data = bytes(TYPESTORE.serialize_cdr(message, msgtype))
        self._pending.append((int(timestamp_ns), len(self._pending), topic, data))

    def close(self) -> None:
        """Write the bag: connections in order of first use, messages in timestamp order."""
        pending, self._pending = self._pending, []
        if not self._types:
            return
        with Writer(self.path, version=BAG_VERSION, storage_plugin=self.storage) as writer:
            connections = {
                topic: writer.add_connection(
                    topic,
                    msgtype,
                    typestore=TYPESTORE,
                    offered_qos_profiles=[LATCHED_QOS] if topic in self._latched else [],
                )
                for topic, msgtype in self._types.items()
            }
            for timestamp, _, topic, data in sorted(pending):
                writer.write(connections[topic], timestamp, data)
        self._types = {}
        self._latched = set()


class McapFileWriter:
    """Write serialised messages to a new MCAP file, in the order given (module docstring).

    The file is written as the storage of a bag folder named after it (``results.mcap``
    in ``results/``), whose ``metadata.yaml`` the MCAP file also holds; :meth:`finish`
    moves it out and removes the folder.

    Parameters
    ----------
    path : Path
        The ``.mcap`` file; neither it nor the folder of its name without the suffix may exist.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self._folder = path.with_suffix("")
        self._writer = Writer(self._folder, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()

    def add_connection(self, topic: str, msgtype: str) -> Connection:
        """A topic of type ``msgtype`` (``"geometry_msgs/msg/WrenchStamped"``), to give to :meth:`write`."""
        return self._writer.add_connection(topic, msgtype, typestore=TYPESTORE)

    def write(self, connection: Connection, timestamp_ns: int, data: bytes | memoryview) -> None:
        """One message: its log time [ns] and its CDR bytes (encapsulation header first)."""
        self._writer.write(connection, timestamp_ns, data)

    def close(self) -> None:
        """Finish the MCAP file in its bag folder, once (a later call does nothing)."""
        if self._writer.storage is not None:
            self._writer.close()

    def finish(self) -> None:
        """Close, move the MCAP file to :attr:`path` and remove its bag folder."""
        self.close()
        os.replace(self._folder / f"{self._folder.name}.mcap", self.path)
        shutil.rmtree(self._folder)
