"""Writing output files and folders: complete or not at all, and one-line errors naming the path.

:func:`write_atomically` writes a text file as ``open(path, "w")`` would (through a
symlink to its target, with the mode a new file gets), but through a temporary file
renamed over the destination at the end, so that a failure leaves no partial file
looking complete. :func:`make_folder` makes an output folder. Both turn the operating
system's errors into :class:`~tire_eucb.errors.OutputError`.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import TextIO

from tire_eucb.errors import OutputError

_FOLDER_REASONS = {errno.EEXIST: "a file of that name exists", errno.ENOTDIR: "a part of the path is a file"}


def write_atomically(path: str | Path, write: Callable[[TextIO], object]) -> None:
    """Write a text file (UTF-8, newlines as given) so that it appears complete or not at all.

    The text goes to a temporary file beside the destination, renamed over it at the
    end. A symlink is followed: its target is written, the link stays. An existing
    path that is not a regular file (a device such as ``/dev/stdout``, a fifo) is
    written directly, since renaming over it would replace it. The file gets the
    mode ``open()`` would give it: an existing file's own, else ``0o666`` less the umask.

    Parameters
    ----------
    path : str or Path
        Destination.
    write : callable
        Called once with the open text file; writes the content.

    Raises
    ------
    OutputError
        If the destination is a folder, its folder is missing, or writing fails
        (no permission, disk full); the message names ``path``.
    """
    path = Path(path)
    target = path.resolve()
    try:
        existing = target.stat() if target.exists() else None
        if existing is not None and stat.S_ISDIR(existing.st_mode):
            raise OutputError(f"{path}: is a folder, expected a file name")
        if existing is not None and not stat.S_ISREG(existing.st_mode):
            with target.open("w", newline="", encoding="utf-8") as handle:
                write(handle)
            return
        mode = stat.S_IMODE(existing.st_mode) if existing is not None else 0o666 & ~_umask()
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent)
    except OSError as err:
        raise OutputError(f"{path}: cannot write ({err.strerror})") from err
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as handle:
            os.fchmod(handle.fileno(), mode)
            write(handle)
        os.replace(tmp, target)
    except OSError as err:
        Path(tmp).unlink(missing_ok=True)
        raise OutputError(f"{path}: cannot write ({err.strerror})") from err
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def make_folder(path: str | Path) -> Path:
    """Make an output folder and its parents, if missing.

    Parameters
    ----------
    path : str or Path
        The folder.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        If it cannot be made: a file in its place or in place of a parent, no permission.
    """
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        reason = _FOLDER_REASONS.get(err.errno, err.strerror)
        raise OutputError(f"{path}: cannot make the folder ({reason})") from err
    return path


def _umask() -> int:
    """The process's umask (read by setting it, the only portable way, and setting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
