"""Eq (44) per model, load and slip angle of combined-slip points, where it is defined and where not."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tire_eucb.errors import InputDataError
from tire_eucb.identification.measurements import Measurements
from tire_eucb.identification.validation import deviation_table, validate
from tire_eucb.models.eucb import eucb
from tire_eucb.models.paper_tire import PAPER_SIM_TIRE

LOADS = (3000.0, 5000.0)
ALPHAS = (np.deg2rad(2.0), np.deg2rad(5.0))


def combined_points() -> Measurements:
    """Slip-ratio sweeps at two loads and two slip angles, measured as the paper's tyre gives them."""
    kappa = np.tile(np.linspace(-0.3, 0.3, 20), len(LOADS) * len(ALPHAS))
    alpha = np.tile(np.repeat(ALPHAS, 20), len(LOADS))
    fz = np.repeat(LOADS, 20 * len(ALPHAS))
    fx, fy = eucb(PAPER_SIM_TIRE, kappa, alpha, fz)
    zero, vx = np.zeros_like(fz), np.full_like(fz, PAPER_SIM_TIRE.v_nominal)
    return Measurements(fz, kappa, alpha, zero, vx, np.full_like(fz, np.nan), fx, fy, source=("run.csv",) * fz.size)


@pytest.mark.parametrize("channel", ["fx", "fy"])
def test_a_channel_measured_zero_everywhere_is_an_input_error(channel: str) -> None:
    points = combined_points()
    zeroed = replace(points, **{channel: np.zeros_like(points.fz)})
    with pytest.raises(InputDataError, match=rf"run.csv: the measured {channel} .* all zero: eq \(44\)'s deviation"):
        validate(zeroed, PAPER_SIM_TIRE)


def test_a_group_measured_zero_has_no_deviation_and_the_others_keep_theirs() -> None:
    points = combined_points()
    group = (points.fz == LOADS[0]) & (points.alpha == ALPHAS[0])
    validation = validate(replace(points, fx=np.where(group, 0.0, points.fx)), PAPER_SIM_TIRE)
    eucb_fx = [r for r in validation.rows if r.model == "eucb" and r.channel == "fx"]
    undefined = [r for r in eucb_fx if math.isnan(r.epsilon_percent)]
    assert [(r.fz, r.alpha) for r in undefined] == [(LOADS[0], pytest.approx(ALPHAS[0]))]
    assert all(r.epsilon_percent < 1e-9 for r in eucb_fx if r.fz == LOADS[1])  # EUCB's own forces
    assert math.isfinite(next(r.epsilon_percent for r in eucb_fx if r.fz is None))
    assert "nan" not in "\n".join(deviation_table(validation))
