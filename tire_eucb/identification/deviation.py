"""The paper's deviation measure, eq (44)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike


def deviation_percent(predicted: ArrayLike, measured: ArrayLike) -> float:
    """Deviation between predicted and measured values, eq (44).

    ``eps = sqrt(sum (y_pred - y_meas)^2 / sum y_meas^2) * 100 %``

    Parameters
    ----------
    predicted, measured : array_like
        Values at the same points [any unit].

    Returns
    -------
    float
        eps [%]; NaN when there are no points or every measured value is 0.
    """
    pred = np.asarray(predicted, dtype=np.float64)
    meas = np.asarray(measured, dtype=np.float64)
    scale = float(np.sum(meas * meas))
    if pred.size == 0 or scale == 0.0:
        return math.nan
    return math.sqrt(float(np.sum((pred - meas) ** 2)) / scale) * 100.0  # eq (44)


def epsilon_cell(eps: float) -> str:
    """A deviation [%] as a CSV cell: four decimals, empty where eq (44) is undefined (NaN)."""
    return "" if math.isnan(eps) else f"{eps:.4f}"
