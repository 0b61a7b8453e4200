"""The road's geometry beyond the plane: grade and bank, and roads built from curvature.

Frames (REP-103, ISO 8855): the *road frame* at the car is the level frame turned by the
heading psi about z, then by the road's pitch ``-theta`` about y, then by its roll
``phi`` about x (the z-y-x order of REP-103 / ISO 8855 Euler angles):

- ``theta``, the **grade** angle, positive uphill (nose up; REP-103 pitch is positive nose
  down, so the road's pitch is ``-theta``); a grade of ``p`` percent is ``atan(p / 100)``;
- ``phi``, the **bank** angle, REP-103 roll: positive when the left side of the road is
  higher. A curve to the left (positive curvature) banked to help the car has ``phi < 0``.

Gravity ``(0, 0, -g)`` of the level frame is, in the road frame (:func:`gravity_in_road`),
``g_r = (-g sin theta, -g cos theta sin phi, -g cos theta cos phi)``: uphill it pulls back,
on a left-high bank it pulls to the right. The plant (:mod:`.vehicle_dynamics`) moves in the
road plane and adds ``g_r``'s x and y to its accelerations; an accelerometer aligned with the
road reads the specific force ``f = a - g_r`` (REP-145), whose z is ``g cos theta cos phi``.

Roads of the realistic scenarios (:func:`curvature_road`) are given by their curvature along
the arc length, with half-cosine transitions between the segments (a driver cannot follow
a step of curvature), integrated to the centre line, which the scenario follows as
``Y(X)`` (:data:`tire_eucb.simulation.driver.Path`); grade and bank are functions of ``X``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tire_eucb.vehicle.parameters import GRAVITY

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RoadSlope:
    """Grade and bank of the road under the car [rad] (module docstring)."""

    grade: float = 0.0
    """Grade angle theta, positive uphill [rad]."""
    bank: float = 0.0
    """Bank angle phi, REP-103 roll: positive with the left side higher [rad]."""


FLAT = RoadSlope()
"""A level road."""

Slope = Callable[[float], RoadSlope]
"""Grade and bank at the ground-frame ``X`` [m]."""


def gravity_in_road(slope: RoadSlope) -> tuple[float, float, float]:
    """Gravity in the road frame [m/s^2]: ``(-g sin theta, -g cos theta sin phi, -g cos theta cos phi)``."""
    cos_theta = math.cos(slope.grade)
    return (
        -GRAVITY * math.sin(slope.grade),
        -GRAVITY * cos_theta * math.sin(slope.bank),
        -GRAVITY * cos_theta * math.cos(slope.bank),
    )


@dataclass(frozen=True)
class Segment:
    """A piece of road of constant curvature."""

    length: float
    """Arc length [m]."""
    curvature: float = 0.0
    """Curvature [1/m], positive to the left."""


@dataclass(frozen=True)
class LaneChange:
    """A lane change on top of the road's curvature: ``offset`` to the left over ``length`` from ``start``."""

    start: float
    """Arc length where it begins [m]."""
    length: float
    """Arc length it takes [m]."""
    offset: float
    """Lateral offset [m], positive to the left."""


@dataclass(frozen=True)
class CurvedRoad:
    """A road built by :func:`curvature_road`: its centre line and its slope, both functions of ``X``."""

    path: Callable[[float], float]
    """Centre line ``Y(X)`` [m] (a :data:`tire_eucb.simulation.driver.Path`)."""
    slope: Slope
    """Grade and bank at ``X``."""
    length: float
    """Arc length [m]."""


def curvature_road(
    segments: Sequence[Segment],
    transition: float,
    grade: Callable[[FloatArray], FloatArray],
    bank_per_curvature: float,
    lane_changes: Sequence[LaneChange] = (),
    step: float = 0.5,
) -> CurvedRoad:
    """A road from its curvature segments (module docstring).

    Parameters
    ----------
    segments : sequence of Segment
        From the start, which is at the origin heading along X.
    transition : float
        Length of the half-cosine change of curvature between segments [m].
    grade : callable
        Grade angle [rad] at arc lengths [m] (vectorised).
    bank_per_curvature : float
        Bank angle per curvature [rad m]: the bank is ``-bank_per_curvature kappa``, so a curve
        to the left (kappa > 0) is higher on its right, outer side (phi < 0).
    lane_changes : sequence of LaneChange
        Lane changes of continuous curvature, ``Y = A (u - sin(2 pi u) / (2 pi))`` over
        ``u = (s - start) / L`` in [0, 1]: added as the curvature ``(2 pi A / L^2) sin(2 pi u)``
        (small angles), which returns the heading to where it was; the peak lateral acceleration
        at speed v is ``2 pi A v^2 / L^2``. They do not bank the road.
    step : float
        Arc-length step of the tabulated centre line [m].

    Returns
    -------
    CurvedRoad
    """
    ends = np.cumsum([s.length for s in segments])
    s = np.arange(0.0, ends[-1] + step, step)
    curvature = np.zeros_like(s)
    start = 0.0
    previous = 0.0
    for end, segment in zip(ends, segments, strict=True):
        ramp = np.clip((s - start) / transition, 0.0, 1.0)
        blend = previous + (segment.curvature - previous) * 0.5 * (1.0 - np.cos(np.pi * ramp))
        inside = s >= start
        curvature[inside] = blend[inside]
        previous, start = segment.curvature, float(end)
    bank_s = 0.0 - bank_per_curvature * curvature  # 0.0 - : no negative zeros on the straights
    for change in lane_changes:
        u = (s - change.start) / change.length
        inside = (u >= 0.0) & (u <= 1.0)
        curvature[inside] += 2.0 * np.pi * change.offset / change.length**2 * np.sin(2.0 * np.pi * u[inside])
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (curvature[1:] + curvature[:-1]) * step)])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (np.cos(heading[1:]) + np.cos(heading[:-1])) * step)])
    y = np.concatenate([[0.0], np.cumsum(0.5 * (np.sin(heading[1:]) + np.sin(heading[:-1])) * step)])
    grade_s = grade(s)

    def path(x_at: float) -> float:
        return float(np.interp(x_at, x, y))

    def slope(x_at: float) -> RoadSlope:
        return RoadSlope(float(np.interp(x_at, x, grade_s)), float(np.interp(x_at, x, bank_s)))

    return CurvedRoad(path, slope, float(ends[-1]))
