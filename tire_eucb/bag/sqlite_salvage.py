"""What a damaged rosbag2 sqlite3 file still holds: its messages up to the first unreadable page.

rosbags opens a ``.db3`` with queries over the whole ``messages`` table, so one
overwritten page anywhere makes the bag unopenable ("database disk image is
malformed"), although SQLite reads every row stored before that page. Here the
file is opened read-only with Python's ``sqlite3`` and the rows are streamed in
log-time order; the first unreadable page raises, and the reader
(:class:`tire_eucb.bag.reader.BagReader`) ends the stream there and says so.
The tables are rosbag2's (``topics``: id, name, type, serialization_format;
``messages``: topic_id, timestamp, data), as rosbags reads them.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Collection, Iterator
from pathlib import Path

from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinition, MessageDefinitionFormat

_UNKNOWN = MessageDefinition(MessageDefinitionFormat.NONE, "")


class SalvagedSqlite:
    """A rosbag2 ``.db3`` read directly (module docstring); used like rosbags' storage readers.

    Parameters
    ----------
    path : Path
        The ``.db3`` file.

    Raises
    ------
    sqlite3.DatabaseError
        If not even its ``topics`` table can be read.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self._db = sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True)
        try:
            rows = self._db.execute("SELECT id, name, type, serialization_format FROM topics").fetchall()
        except sqlite3.DatabaseError:
            self._db.close()
            raise
        self.connections = [
            Connection(cid, name, msgtype, _UNKNOWN, "", 0, ConnectionExtRosbag2(encoding, []), self)
            for cid, name, msgtype, encoding in rows
        ]

    def messages(self, connections: Collection[Connection]) -> Iterator[tuple[Connection, int, bytes]]:
        """``(connection, log time [ns], raw data)`` of the messages of ``connections``, in log-time order."""
        wanted = {c.id: c for c in connections}
        marks = ",".join("?" * len(wanted))
        query = f"SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN ({marks}) ORDER BY timestamp"
        for topic_id, log_time, data in self._db.execute(query, list(wanted)):
            yield wanted[topic_id], log_time, data

    def close(self) -> None:
        """Close the file."""
        self._db.close()
