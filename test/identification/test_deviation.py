"""Eq (44), the paper's deviation measure."""

from __future__ import annotations

import math

import pytest

from tire_eucb.identification.deviation import deviation_percent, epsilon_cell


def test_by_hand() -> None:
    # sqrt(((1.1-1)^2 + (1.8-2)^2) / (1 + 4)) = sqrt(0.05/5) = 0.1 -> 10 %
    assert deviation_percent([1.1, 1.8], [1.0, 2.0]) == pytest.approx(10.0)
    assert deviation_percent([3.0, -4.0], [3.0, -4.0]) == 0.0


def test_undefined_cases() -> None:
    assert math.isnan(deviation_percent([], []))
    assert math.isnan(deviation_percent([1.0], [0.0]))


def test_cell_is_empty_where_undefined() -> None:
    assert epsilon_cell(12.345678) == "12.3457"
    assert epsilon_cell(math.nan) == ""
