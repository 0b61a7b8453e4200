"""Numeric CSV tables in and out, with errors that name the file, line and column."""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np
from numpy.typing import NDArray

from tire_eucb.errors import InputDataError
from tire_eucb.output_file import write_atomically


@dataclass(frozen=True)
class Table:
    """A CSV file read as text rows plus float columns."""

    header: list[str]
    """Column names, as in the file (stripped)."""
    rows: list[list[str]]
    """The data rows as text, as in the file."""
    columns: dict[str, NDArray[np.float64]]
    """The required and optional columns that are present, as floats."""


def read_csv_lines(path: str | Path, required: Sequence[str]) -> tuple[list[str], list[list[str]]]:
    """Read a CSV file with a header naming each column once.

    Parameters
    ----------
    path : str or Path
        The file (UTF-8, with or without a byte-order mark).
    required : sequence of str
        Columns that must be present.

    Returns
    -------
    header : list of str
        The column names, stripped.
    lines : list of list of str
        The rows after the header (line ``i`` of the list is line ``i + 2`` of the file).

    Raises
    ------
    InputDataError
        If the file cannot be read or is empty, the header names a column twice, or a
        required column is missing.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:  # -sig: a BOM is not part of the first name
            lines = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        raise InputDataError(f"{path}: cannot read CSV ({err})") from err
    if not lines:
        raise InputDataError(f"{path}: empty file, expected a header with {','.join(required)}")
    header = [name.strip() for name in lines[0]]
    repeated = next((name for i, name in enumerate(header) if name in header[:i]), None)
    if repeated is not None:
        raise InputDataError(f"{path}: line 1: column {repeated!r} named twice (header: {','.join(header)})")
    missing = [name for name in required if name not in header]
    if missing:
        raise InputDataError(f"{path}: missing column {missing[0]!r} (header: {','.join(header)})")
    return header, lines[1:]


def read_numeric_csv(
    path: str | Path, required: Sequence[str], optional: Sequence[str] = (), nonnegative: Sequence[str] = ()
) -> Table:
    """Read a CSV file with a header; parse the named columns as finite floats.

    Parameters
    ----------
    path : str or Path
        The file.
    required : sequence of str
        Columns that must be present.
    optional : sequence of str
        Columns parsed when present.
    nonnegative : sequence of str
        Columns whose values must be >= 0 (a load).

    Returns
    -------
    Table

    Raises
    ------
    InputDataError
        As :func:`read_csv_lines`, and if the file has no data rows, or holds a cell that
        is not a finite number or is negative in a ``nonnegative`` column (the message
        names line and column), or a row of the wrong length.
    """
    path = Path(path)
    header, lines = read_csv_lines(path, required)
    numbered = [(n, row) for n, row in enumerate(lines, start=2) if any(cell.strip() for cell in row)]
    if not numbered:
        raise InputDataError(f"{path}: no data rows")
    wanted = [name for name in (*required, *optional) if name in header]
    values = {name: np.empty(len(numbered)) for name in wanted}
    index = {name: header.index(name) for name in wanted}
    for i, (line, row) in enumerate(numbered):
        if len(row) != len(header):
            raise InputDataError(f"{path}: line {line}: {len(row)} cells, header has {len(header)}")
        for name in wanted:
            cell = row[index[name]].strip()
            try:
                number = float(cell)
            except ValueError:
                number = math.nan
            if not math.isfinite(number):
                raise InputDataError(f"{path}: line {line}, column {name!r}: {cell!r} is not a finite number")
            if number < 0 and name in nonnegative:
                raise InputDataError(f"{path}: line {line}, column {name!r}: {cell} is negative, expected >= 0")
            values[name][i] = number
    return Table(header, [row for _, row in numbered], values)


def write_csv_atomically(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[str]]) -> None:
    """Write a CSV file so that it appears complete or not at all (:func:`~tire_eucb.output_file.write_atomically`).

    Parameters
    ----------
    path : str or Path
        Destination.
    header : sequence of str
        Column names.
    rows : iterable of sequence of str
        Data rows, already formatted.

    Raises
    ------
    OutputError
        If the file cannot be written.
    """

    def write(handle: TextIO) -> None:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)

    write_atomically(path, write)
