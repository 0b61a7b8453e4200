"""Measurement files read as a user's files would be: hand-written CSV, TTC .dat and .mat."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from tire_eucb.errors import InputDataError
from tire_eucb.identification.loaders import read_many, read_measurements

NAMES = ["ET", "V", "N", "SA", "IA", "RL", "RE", "P", "FX", "FY", "FZ", "MX", "MZ", "SR", "SL"]
UNITS = ["s", "kph", "rpm", "deg", "deg", "cm", "cm", "kPa", "N", "N", "N", "N-m", "N-m", "none", "none"]
# Three points of a TTC run in the TTC's SAE axes (x forward, y right, z down), by physics:
# row 1 corners with the velocity to the right of the wheel heading (SAE SA > 0), so the
# belt pushes the tyre to the left (SAE FY < 0); row 2 brakes (SL < 0, FX < 0); row 3
# rolls freely with 1 deg of inclination. The loaded tyre pushes down on the belt: the
# rig measures FZ < 0.
ROWS = [
    [0.00, 72.0, 500.0, 4.0, 0.0, 20.0, 20.5, 82.7, 15.0, -800.0, -1000.0, 10.0, 20.0, 0.01, 0.0],
    [0.01, 36.0, 490.0, 0.0, 0.0, 20.1, 20.6, 83.0, -900.0, 5.0, -1100.0, 1.0, 2.0, -0.09, -0.1],
    [0.02, 54.0, 480.0, 0.0, 1.0, 20.2, 20.7, 68.9, 12.0, 30.0, -450.0, 3.0, 4.0, 0.0, 0.0],
]
DEG = math.pi / 180.0


def write_dat(path: Path, names: list[str] = NAMES, units: list[str] = UNITS, rows: list[list[object]] = ROWS) -> Path:
    lines = ["Run 7 of a hand-written test file", "\t".join(names), "\t".join(units)]
    lines += ["\t".join(str(value) for value in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def write_csv(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def expect_error(path: Path, *fragments: str) -> str:
    with pytest.raises(InputDataError) as caught:
        read_measurements(path)
    message = str(caught.value)
    assert "\n" not in message
    assert path.name in message
    for fragment in fragments:
        assert fragment in message
    return message


def check_the_three_rows(m, path: Path) -> None:
    # each conversion worked out by hand from ROWS
    np.testing.assert_allclose(m.fz, [1000.0, 1100.0, 450.0])
    np.testing.assert_allclose(m.fy, [800.0, -5.0, -30.0])
    np.testing.assert_allclose(m.fx, [15.0, -900.0, 12.0])
    np.testing.assert_allclose(m.alpha, [-4.0 * DEG, 0.0, 0.0])
    np.testing.assert_allclose(m.gamma, [0.0, 0.0, 1.0 * DEG])
    np.testing.assert_allclose(m.kappa, [0.0, -0.1, 0.0])  # SL, not SR
    np.testing.assert_allclose(m.vx, [20.0, 10.0, 15.0])  # 72, 36, 54 kph
    np.testing.assert_allclose(m.pressure, [82700.0, 83000.0, 68900.0])
    assert m.source == (str(path),) * 3
    # ISO-W physics: the cornering point has alpha and fy of opposite signs, the braking
    # point kappa < 0 and fx < 0, every load is positive
    assert m.alpha[0] * m.fy[0] < 0
    assert m.kappa[1] < 0 and m.fx[1] < 0
    assert np.all(m.fz > 0)


def test_ttc_dat_converts_units_and_signs(tmp_path: Path) -> None:
    path = write_dat(tmp_path / "run7.dat")
    check_the_three_rows(read_measurements(path), path)


def test_ttc_mat_converts_units_and_signs(tmp_path: Path) -> None:
    path = tmp_path / "run7.mat"
    table = np.array(ROWS)
    content: dict[str, object] = {name: table[:, [i]] for i, name in enumerate(NAMES)}
    units = ["" if name in ("SR", "SL") else unit for name, unit in zip(NAMES, UNITS, strict=True)]  # empty texts
    content["channel"] = {"name": np.array(NAMES, dtype=object), "units": np.array(units, dtype=object)}
    content["tireid"] = "hand-written"
    scipy.io.savemat(path, content)
    check_the_three_rows(read_measurements(path), path)


def test_ttc_mat_without_unit_table_and_extra_channels(tmp_path: Path) -> None:
    path = tmp_path / "RUN7.MAT"
    table = np.array(ROWS)
    needed = ["V", "SA", "IA", "P", "FX", "FY", "FZ", "SL"]
    scipy.io.savemat(path, {name: table[:, NAMES.index(name)] for name in needed})  # 1-D rows, no units
    check_the_three_rows(read_measurements(path), path)


def test_csv_with_every_column_is_taken_as_is(tmp_path: Path) -> None:
    path = write_csv(
        tmp_path / "points.csv",
        "fy, fx ,fz,kappa,alpha,gamma,vx,pressure,comment\n"
        "-100.5,20,3000,0.01,0.02,0.001,25,200000,a\n"
        "\n"
        "300,-50,3100,-0.02,-0.01,0,25,210000,b\n",
    )
    m = read_measurements(path)
    np.testing.assert_array_equal(m.fz, [3000.0, 3100.0])
    np.testing.assert_array_equal(m.fy, [-100.5, 300.0])
    np.testing.assert_array_equal(m.fx, [20.0, -50.0])
    np.testing.assert_array_equal(m.kappa, [0.01, -0.02])
    np.testing.assert_array_equal(m.alpha, [0.02, -0.01])
    np.testing.assert_array_equal(m.gamma, [0.001, 0.0])
    np.testing.assert_array_equal(m.vx, [25.0, 25.0])
    np.testing.assert_array_equal(m.pressure, [200000.0, 210000.0])


def test_csv_optional_columns_default_to_zero_camber_and_unknown_speed_and_pressure(tmp_path: Path) -> None:
    m = read_measurements(write_csv(tmp_path / "p.csv", "fz,kappa,alpha,fx,fy\n3000,0,0.1,0,-2000\n"))
    assert m.gamma.tolist() == [0.0]
    assert np.isnan(m.vx).all() and np.isnan(m.pressure).all()


def test_empty_and_nan_cells_are_kept_as_nan_for_the_selection(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "gaps.csv", "fz,kappa,alpha,fx,fy\n3000,0,0.1,0,-2000\n3000,,0.1,NaN,-2000\n")
    m = read_measurements(path)
    assert len(m) == 2
    assert np.isnan(m.kappa[1]) and np.isnan(m.fx[1]) and m.fz[1] == 3000.0


def test_read_many_concatenates_in_order_and_names_each_source(tmp_path: Path) -> None:
    dat = write_dat(tmp_path / "a.dat")
    csv = write_csv(tmp_path / "b.csv", "fz,kappa,alpha,fx,fy\n3000,0,0.1,0,-2000\n")
    m = read_many([dat, csv])
    assert len(m) == 4
    assert m.source == (str(dat),) * 3 + (str(csv),)
    np.testing.assert_allclose(m.fz, [1000.0, 1100.0, 450.0, 3000.0])


def test_read_many_without_files_is_an_error() -> None:
    with pytest.raises(InputDataError, match="no measurement files"):
        read_many([])


def test_unsupported_suffix_names_the_supported_kinds(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "points.txt", "fz,kappa,alpha,fx,fy\n")
    expect_error(path, "'.txt'", ".csv", ".dat", ".mat")


@pytest.mark.parametrize("missing", ["FY", "SL", "FZ"])
def test_ttc_dat_missing_channel(tmp_path: Path, missing: str) -> None:
    keep = [i for i, name in enumerate(NAMES) if name != missing]
    path = write_dat(
        tmp_path / "run.dat", [NAMES[i] for i in keep], [UNITS[i] for i in keep], [[r[i] for i in keep] for r in ROWS]
    )
    expect_error(path, f"missing TTC channel {missing!r}")


def test_ttc_mat_missing_channel(tmp_path: Path) -> None:
    path = tmp_path / "run.mat"
    table = np.array(ROWS)
    scipy.io.savemat(path, {name: table[:, [i]] for i, name in enumerate(NAMES) if name != "FY"})
    expect_error(path, "missing TTC channel 'FY'")


def test_csv_missing_column(tmp_path: Path) -> None:
    expect_error(write_csv(tmp_path / "p.csv", "fz,kappa,alpha,fx\n3000,0,0,0\n"), "missing column 'fy'")


@pytest.mark.parametrize(("channel", "unit"), [("V", "mph"), ("SA", "rad"), ("P", "psi"), ("FY", "lbf"), ("SL", "%")])
def test_ttc_dat_channel_in_unexpected_units(tmp_path: Path, channel: str, unit: str) -> None:
    units = [unit if name == channel else u for name, u in zip(NAMES, UNITS, strict=True)]
    expect_error(write_dat(tmp_path / "run.dat", units=units), f"channel {channel!r} in {unit!r}")


def test_ttc_mat_channel_in_unexpected_units(tmp_path: Path) -> None:
    path = tmp_path / "run.mat"
    table = np.array(ROWS)
    units = ["lbf" if name == "FZ" else u for name, u in zip(NAMES, UNITS, strict=True)]
    content: dict[str, object] = {name: table[:, [i]] for i, name in enumerate(NAMES)}
    content["channel"] = {"name": np.array(NAMES, dtype=object), "units": np.array(units, dtype=object)}
    scipy.io.savemat(path, content)
    expect_error(path, "channel 'FZ' in 'lbf', expected 'n'")


def test_non_numeric_cell_names_line_and_channel(tmp_path: Path) -> None:
    rows = [list(r) for r in ROWS]
    rows[1][NAMES.index("FX")] = "12,5"
    expect_error(write_dat(tmp_path / "run.dat", rows=rows), "line 5", "channel 'FX'", "'12,5'")
    path = write_csv(tmp_path / "p.csv", "fz,kappa,alpha,fx,fy\n3000,0,0,0,0\n3000,0,x,0,0\n")
    expect_error(path, "line 3", "column 'alpha'", "'x'")


@pytest.mark.parametrize("suffix", [".csv", ".dat", ".mat"])
def test_empty_file(tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"empty{suffix}"
    path.write_bytes(b"")
    expect_error(path)


def test_file_without_data_rows(tmp_path: Path) -> None:
    expect_error(write_dat(tmp_path / "run.dat", rows=[]), "no data rows")
    expect_error(write_csv(tmp_path / "p.csv", "fz,kappa,alpha,fx,fy\n"), "no data rows")


def test_truncated_dat_names_the_short_line(tmp_path: Path) -> None:
    path = write_dat(tmp_path / "run.dat")
    text = path.read_text()
    path.write_text(text[: text.rindex("\t", 0, len(text) - 20)])  # cut inside the last row
    expect_error(path, "line 6", "truncated")
    path.write_text("Run 7\nET\tV\n")  # cut before the units line
    expect_error(path, "truncated")


def test_truncated_mat(tmp_path: Path) -> None:
    path = tmp_path / "run.mat"
    table = np.array(ROWS * 100)
    scipy.io.savemat(path, {name: table[:, [i]] for i, name in enumerate(NAMES)})
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    expect_error(path, "cannot read")


def test_mat_shorter_than_its_header(tmp_path: Path) -> None:
    path = tmp_path / "run.mat"
    scipy.io.savemat(path, {name: np.array(ROWS)[:, [i]] for i, name in enumerate(NAMES)})
    path.write_bytes(path.read_bytes()[:100])
    expect_error(path, "100 bytes, shorter than the 128-byte header")


def test_csv_column_named_twice(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "p.csv", "fz,kappa,alpha,fx,fy,fz\n3000,0,0,0,0,3000\n")
    expect_error(path, "line 1", "column 'fz' named twice")


def test_csv_with_a_byte_order_mark(tmp_path: Path) -> None:
    path = tmp_path / "bom.csv"
    path.write_text("\ufefffz,kappa,alpha,fx,fy\n3000,0.01,0,100,0\n", encoding="utf-8")
    assert read_measurements(path).fz.tolist() == [3000.0]


def test_mat_channels_of_different_length(tmp_path: Path) -> None:
    path = tmp_path / "run.mat"
    table = np.array(ROWS)
    content = {name: table[:, [i]] for i, name in enumerate(NAMES)}
    content["FY"] = table[:2, [NAMES.index("FY")]]
    scipy.io.savemat(path, content)
    expect_error(path, "differ in length", "'FY': 2")


def test_load_sign_of_the_wrong_axis_system_is_refused(tmp_path: Path) -> None:
    path = write_csv(tmp_path / "sae.csv", "fz,kappa,alpha,fx,fy\n-3000,0,0,0,0\n-3100,0,0,0,0\n")
    expect_error(path, "column 'fz'", "SAE")
    rows = [list(r) for r in ROWS]
    for row in rows:
        row[NAMES.index("FZ")] = -row[NAMES.index("FZ")]
    expect_error(write_dat(tmp_path / "iso.dat", rows=rows), "channel 'FZ'", "FZ < 0")
