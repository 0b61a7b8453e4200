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
    )
}
"""The scenarios by name."""
