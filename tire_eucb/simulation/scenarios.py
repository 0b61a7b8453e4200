"""The named test drives: path, speed or braking demand, and the road's friction over time.

Friction here is the road's level mu per wheel: the true tyre is the Magic Formula
scaled so that an estimator with the matching EUCB tyre file should read exactly mu
(:mod:`.truth_tire`). Time t starts at 0 with the car running straight at
``initial_speed`` with free-rolling wheels.

- ``mu_step``: 20 m/s, weaving (1.4 m amplitude, 80 m wavelength: 0.25 Hz, ~3.5 m/s^2)
  from X = 40 m, brake pulses of :data:`MU_STEP_BRAKING` for 1 s every 4 s from t = 3 s,
  combined with the weave; friction 0.9, then 0.4 from t = 10 s (:data:`MU_STEP_TIME`).
  The pulses are what make mu_x observable at all: a tyre's longitudinal force depends on
  friction only once a good part of it is used (:mod:`tire_eucb.estimation.excitation`),
  and 2 m/s^2 on 0.9 is a utilisation of 0.23, slip ~0.5 %, the linear range, where no
  estimator can read mu_x whatever its tuning. 5 m/s^2 is a firm stop (0.5 g): on 0.9 a
  utilisation of ~0.6 with the weave's lateral share, on 0.4 more than the road gives, so
  the ABS cycles; a friction estimator is needed exactly there. Between pulses the speed
  comes back at no more than :data:`MU_STEP_REACCELERATION`.
- ``double_lane_change``: ISO 3888-1 lane change at 80 km/h after a 3 s run-up, mu 0.9.
- ``double_lane_change_wet``: the same at 60 km/h on mu 0.5.
- ``brake_low_mu``: 22 m/s straight; from t = 2 s braking at 0.25 g (ABS) down to 5 m/s, mu 0.3.
- ``split_mu``: as ``brake_low_mu`` with the left wheels on 0.3 and the right on 0.9; the
  driver holds the lane.
- ``cruise``: 60 s at 25 m/s on gentle curves (1 m over 500 m, starting straight) and +-0.5 m/s speed
  changes: 0.1 m/s^2 lateral, 0.16 m/s^2 longitudinal, utilisation below 0.05: no
  excitation; mu 0.9.

Scenarios for the real-car model (``--sensors realistic``; they run with the ideal sensors
too), on roads with grade and banked curves (:mod:`.road`):

- ``dry_cruise``, the false-alarm case: 90 s on a dry road (mu 0.95) over curves of 350-500 m
  radius banked 3 deg at 400 m (2.4-3.4 deg), a grade of +-4 % (700 m wavelength), two lane
  changes (3.5 m over 100 m, 1.4-2 m/s^2) and speed changes between 22 and 30 m/s at up to 1.6 m/s^2
  (:data:`DRY_CRUISE_SPEED`). Measured (seed 0): lateral specific force up to 2 m/s^2 (the
  bank carries up to 0.5 m/s^2 more), longitudinal -1.3..1.8 m/s^2 with the grade; the
  vehicle's mean utilisation ``|F| / (mu F_z)`` 0.02-0.30, 78 % of the time in 0.05-0.35, the
  most loaded wheel's up to 0.5. A friction estimator must never report low friction here.
- ``mixed_drive``: 45 s at 25 m/s, dry (0.95) through a banked left curve, then from
  :data:`MIXED_WET_TIME` a wet road (0.5): a lane change on it, and at
  :data:`MIXED_BRAKE_TIME` braking at a 6 m/s^2 demand for 3 s, more than the wet road gives
  (the ABS cycles), back to 22 m/s at 1 m/s^2; grade +-2 %.
- ``mixed_drive_split``: as ``mixed_drive`` but the wet part only under the left wheels
  (the right stay at 0.95): split-friction braking, the case of per-side estimation.

ISO 3888-1 (1999) centre line, from the gate entry: 15 m straight, 30 m lateral
transition of 3.5 m (the lane offset), 25 m at the offset, 25 m transition back, 30 m
straight; transitions are half-cosines. Drivers of the standard release the throttle
at entry; here the speed is held, which is harder.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tire_eucb.simulation.driver import Path, speed_hold
from tire_eucb.simulation.road import LaneChange, Segment, Slope, curvature_road
from tire_eucb.vehicle.parameters import GRAVITY
from tire_eucb.vehicle.wheels import N_WHEELS, Wheel

FloatArray = NDArray[np.float64]

MU_STEP_TIME = 10.0
"""Time of the friction step of ``mu_step`` [s]."""

MU_STEP_BRAKING = 5.0
"""Deceleration demand of the brake pulses of ``mu_step`` [m/s^2] (module docstring)."""

MU_STEP_REACCELERATION = 1.0
"""Largest acceleration demand of ``mu_step`` back to 20 m/s after a pulse [m/s^2]: gentle, as a driver
on a slippery road; the car has no traction control, and 4 m/s^2 on mu 0.4 would spin the driven
wheels for seconds (a test of wheel spin, not of the estimator's reading of a manoeuvre)."""

LANE_OFFSET = 3.5
"""Lateral offset of the ISO 3888-1 lane [m]."""

DRY_MU = 0.95
"""Friction of the dry road of the realistic scenarios [-]."""

WET_MU = 0.5
"""Friction of the wet road of ``mixed_drive`` [-]."""

BANK_PER_CURVATURE = 3.0 * math.pi / 180.0 * 400.0
"""Bank per curvature of the realistic roads [rad m]: 3 deg in a curve of 400 m radius."""

DRY_CRUISE_SPEED = ((0.0, 25.0), (8.0, 25.0), (11.1, 30.0), (30.0, 30.0), (35.0, 23.0), (45.0, 23.0),
                    (48.0, 27.5), (62.0, 27.5), (66.0, 22.5), (76.0, 22.5), (79.0, 26.0), (90.0, 26.0))  # fmt: skip
"""Target speed of ``dry_cruise``, (t [s], v [m/s]) knots, linear between: ramps of 1.2-1.6 m/s^2."""

MIXED_WET_TIME = 15.0
"""Time from which ``mixed_drive`` is wet [s]."""

MIXED_BRAKE_TIME = 27.0
"""Start of the 3 s of ABS braking of ``mixed_drive`` [s]."""

MIXED_BRAKING = 6.0
"""Deceleration demand of that braking [m/s^2]: more than the wet road's 0.5 g."""


@dataclass(frozen=True)
class Scenario:
    """One test drive (module docstring)."""

    name: str
    """Name, as ``tire-eucb simulate --scenario`` takes it."""
    description: str
    """One line."""
    duration: float
    """Length [s]."""
    initial_speed: float
    """Speed at t = 0 [m/s]."""
    path: Path
    """Path to follow, ``Y(X)`` [m]."""
    acceleration: Callable[[float, float], float]
    """Longitudinal acceleration demand [m/s^2] at (t [s], v_x [m/s])."""
    friction: Callable[[float], FloatArray]
    """Road friction per wheel (FL, FR, RL, RR) at t [s], shape (4,)."""
    step_time: float | None = None
    """Time of a friction step [s], if the scenario has one."""
    slope: Slope | None = None
    """Grade and bank at the ground-frame X (:mod:`.road`); None: a level road."""


def _uniform(mu: float) -> Callable[[float], FloatArray]:
    return lambda t: np.full(N_WHEELS, mu)


def _straight(x: float) -> float:
    return 0.0


def _half_cosine(xi: float) -> float:
    """0 at xi <= 0, 1 at xi >= 1, a half cosine between."""
    xi = min(max(xi, 0.0), 1.0)
    return 0.5 * (1.0 - math.cos(math.pi * xi))


def iso_lane_change(x_entry: float) -> Path:
    """ISO 3888-1 centre line beginning at ``x_entry`` [m] (module docstring)."""

    def path(x: float) -> float:
        s = x - x_entry
        return LANE_OFFSET * (_half_cosine((s - 15.0) / 30.0) - _half_cosine((s - 70.0) / 25.0))

    return path


def _weave(x_start: float, amplitude: float, wavelength: float) -> Path:
    def path(x: float) -> float:
        s = x - x_start
        return amplitude * _half_cosine(s / wavelength) * math.sin(2.0 * math.pi * s / wavelength) if s > 0 else 0.0

    return path


def _mu_step_acceleration(t: float, vx: float) -> float:
    if t >= 3.0 and (t - 3.0) % 4.0 < 1.0:
        return -MU_STEP_BRAKING
    return min(1.0 * (20.0 - vx), MU_STEP_REACCELERATION)


def _braking(speed: float, start: float, deceleration: float) -> Callable[[float, float], float]:
    def demand(t: float, vx: float) -> float:
        if t < start:
            return speed - vx
        return -deceleration if vx > 5.0 else 0.0

    return demand


def _split(low: float, high: float) -> Callable[[float], FloatArray]:
    mu = np.full(N_WHEELS, high)
    mu[[Wheel.FL, Wheel.RL]] = low
    return lambda t: mu


def _cruise_speed(t: float) -> float:
    return 25.0 + 0.5 * math.sin(2.0 * math.pi * t / 20.0)


def _lane_change(name: str, speed_kmh: float, mu: float) -> Scenario:
    speed = speed_kmh / 3.6
    run_up = 3.0
    return Scenario(
        name=name,
        description=f"ISO 3888-1 double lane change at {speed_kmh:g} km/h on mu {mu:g}",
        duration=run_up + 125.0 / speed + 2.0,
        initial_speed=speed,
        path=iso_lane_change(run_up * speed),
        acceleration=speed_hold(lambda t: speed),
        friction=_uniform(mu),
    )


def _straight_braking(name: str, road: str, friction: Callable[[float], FloatArray]) -> Scenario:
    return Scenario(
        name=name,
        description=f"straight braking at 0.25 g with ABS from 22 m/s {road}",
        duration=10.0,
        initial_speed=22.0,
        path=_straight,
        acceleration=_braking(22.0, 2.0, 0.25 * GRAVITY),
        friction=friction,
    )


def _percent_grade(percent: float, wavelength: float) -> Callable[[FloatArray], FloatArray]:
    """Grade angle ``atan(p/100 sin(2 pi s / wavelength))`` at arc lengths s [rad]."""
    return lambda s: np.arctan(0.01 * percent * np.sin(2.0 * np.pi * s / wavelength))


def _dry_cruise() -> Scenario:
    road = curvature_road(
        [Segment(150.0), Segment(250.0, 1.0 / 450.0), Segment(150.0), Segment(300.0, -1.0 / 400.0),
         Segment(250.0), Segment(250.0, 1.0 / 350.0), Segment(150.0), Segment(250.0, -1.0 / 500.0),
         Segment(1000.0)],
        transition=60.0,
        grade=_percent_grade(4.0, 700.0),
        bank_per_curvature=BANK_PER_CURVATURE,
        lane_changes=[LaneChange(1000.0, 100.0, LANE_OFFSET), LaneChange(1950.0, 100.0, -LANE_OFFSET)],
    )  # fmt: skip
    knots_t, knots_v = np.array(DRY_CRUISE_SPEED).T
    return Scenario(
        name="dry_cruise",
        description="90 s dry (mu 0.95): +-4 % grade, banked curves, two lane changes, up to 1.6 m/s^2",
        duration=90.0,
        initial_speed=25.0,
        path=road.path,
        acceleration=speed_hold(lambda t: float(np.interp(t, knots_t, knots_v))),
        friction=_uniform(DRY_MU),
        slope=road.slope,
    )


def _mixed_acceleration(t: float, vx: float) -> float:
    if t < MIXED_BRAKE_TIME:
        return 25.0 - vx
    if t < MIXED_BRAKE_TIME + 3.0:
        return -MIXED_BRAKING
    return min(10.0 + 1.0 * (t - MIXED_BRAKE_TIME - 3.0), 22.0) - vx


def _dry_then_wet(wet: FloatArray) -> Callable[[float], FloatArray]:
    dry = np.full(N_WHEELS, DRY_MU)
    return lambda t: dry if t < MIXED_WET_TIME else wet


def _mixed_drive(name: str, wet: FloatArray, where: str) -> Scenario:
    road = curvature_road(
        [Segment(100.0), Segment(200.0, 1.0 / 350.0), Segment(1100.0)],
        transition=50.0,
        grade=_percent_grade(2.0, 600.0),
        bank_per_curvature=BANK_PER_CURVATURE,
        lane_changes=[LaneChange(480.0, 100.0, LANE_OFFSET)],
    )
    return Scenario(
        name=name,
        description=f"25 m/s dry (0.95) curve, then {where} wet (0.5): lane change, ABS braking at 6 m/s^2",
        duration=45.0,
        initial_speed=25.0,
        path=road.path,
        acceleration=_mixed_acceleration,
        friction=_dry_then_wet(wet),
        step_time=MIXED_WET_TIME,
        slope=road.slope,
    )


def _left_wet() -> FloatArray:
    mu = np.full(N_WHEELS, DRY_MU)
    mu[[Wheel.FL, Wheel.RL]] = WET_MU
    return mu


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            name="mu_step",
            description="weaving and 0.5 g brake pulses at 20 m/s, friction 0.9 then 0.4 from t = 10 s",
            duration=20.0,
            initial_speed=20.0,
            path=_weave(40.0, 1.4, 80.0),
            acceleration=_mu_step_acceleration,
            friction=lambda t: np.full(N_WHEELS, 0.9 if t < MU_STEP_TIME else 0.4),
            step_time=MU_STEP_TIME,
        ),
        _lane_change("double_lane_change", 80.0, 0.9),
        _lane_change("double_lane_change_wet", 60.0, 0.5),
        _straight_braking("brake_low_mu", "on mu 0.3", _uniform(0.3)),
        _straight_braking("split_mu", "with the left wheels on mu 0.3, the right on 0.9", _split(0.3, 0.9)),
        Scenario(
            name="cruise",
            description="60 s at 25 m/s on gentle curves, below 0.2 m/s^2: no excitation",
            duration=60.0,
            initial_speed=25.0,
            path=lambda x: 0.5 * (1.0 - math.cos(2.0 * math.pi * x / 500.0)),
            acceleration=speed_hold(_cruise_speed),
            friction=_uniform(0.9),
        ),
        _dry_cruise(),
        _mixed_drive("mixed_drive", np.full(N_WHEELS, WET_MU), "all"),
        _mixed_drive("mixed_drive_split", _left_wet(), "the left wheels"),
    )
}
"""The scenarios by name."""
