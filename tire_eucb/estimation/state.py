"""The filter's state layout: one :class:`State` entry per state, everything the filter needs to know of it.

A state is a name, a prior (mean and standard deviation, the standard deviation
also the cap its variance may grow back to), bounds, its process noise (a random
walk of density ``random_walk``, or a first-order Gauss-Markov process of
correlation time ``correlation_time`` whose stationary standard deviation is the
prior's) and, for a friction state, the axis (x or y), the road it is on and the
wheels that take their friction from it. :class:`StateLayout` numbers the entries
(state order), so the filter (:mod:`.ukf`), its process model (:mod:`.process_model`),
its measurement model (:mod:`.measurement_model`) and the outputs take every index
from it, never from a name. A new state is one entry in :func:`state_layout` plus its
effect in the process or the measurement model.

Friction states (first), vehicle-wide (default): ``(mu_x, mu_y)``, one pair for all
four tyres: the road under the car is one surface far more often than not, and two
states are all the accelerations (a_x, a_y) can resolve. Per axle: ``(mu_x, mu_y)``
for the front and for the rear tyres, for split conditions along the car (a puddle
entered by the front axle first, different front and rear tyres); front and rear
can only be told apart through the yaw acceleration or different utilisation of
the axles. Per side: ``(mu_x, mu_y)`` for the left (FL, RL) and for the right (FR, RR) tyres,
for split friction (one side on a wet or icy shoulder, the braking that ABS and ESC care about);
the sides are told apart by the yaw balance (a braking car on split friction yaws towards the
high side) and the lateral force difference. A friction state's value is the tyre's friction coefficient at its
nominal load on the present road; the tyre file's load sensitivity still applies on
top of it. Friction states are random walks (``mu_random_walk``), correlated by
``mu_correlation`` in the prior and in the process noise (:attr:`StateLayout.correlation`).

Then, unless ``velocity_correlation`` is 0, the odometry's velocity errors
(:data:`VELOCITY_ERRORS`): Gauss-Markov processes of standard deviations ``vx_std``,
``vy_std``, unbounded, acting in the measurement model's slips.

Then the calibration states that the settings switch on (:data:`CALIBRATION_STATES`,
doc/calibration_states.md): a rolling-radius scale per axle, a longitudinal and a
lateral slip-stiffness scale per axle, the accelerometer's biases (b_x, b_y) and the
steering offset, random walks of small density (:attr:`State.calibration`: the filter
learns them only while friction is not observed, :mod:`.ukf` rule 5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from enum import IntEnum
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.estimation.settings import PRIOR_MU, EstimatorSettings
from tire_eucb.vehicle.wheels import FRONT_WHEELS, N_WHEELS, REAR_WHEELS, Wheel

IntArray = NDArray[np.intp]
FloatArray = NDArray[np.float64]

ALL_WHEELS = tuple(range(N_WHEELS))
"""The wheels FL, FR, RL, RR by index."""

LEFT_WHEELS = (Wheel.FL, Wheel.RL)
"""The left wheels (split friction's side 0)."""

RIGHT_WHEELS = (Wheel.FR, Wheel.RR)
"""The right wheels (side 1)."""

AXLE_OF_WHEEL = np.array([0, 0, 1, 1], dtype=np.intp)
"""For each wheel (FL, FR, RL, RR), its axle (0 front, 1 rear): the index into a per-axle state pair."""

RADIUS_SCALES = ("radius_scale_front", "radius_scale_rear")
"""Names of the rolling-radius scales, front and rear axle [-]."""

KX_SCALES = ("kx_scale_front", "kx_scale_rear")
"""Names of the longitudinal slip-stiffness scales, front and rear [-]."""

KY_SCALES = ("ky_scale_front", "ky_scale_rear")
"""Names of the cornering-stiffness scales, front and rear [-]."""

ACCEL_BIASES = ("accel_bias_x", "accel_bias_y")
"""Names of the accelerometer biases (b_x, b_y) [m/s^2]."""

STEER_OFFSET = ("steer_offset",)
"""Name of the steering offset of the front road-wheel angles [rad]."""

CALIBRATION_STATES = RADIUS_SCALES + KX_SCALES + KY_SCALES + ACCEL_BIASES + STEER_OFFSET
"""Every calibration state's name, in state order (module docstring)."""

VELOCITY_ERRORS = ("vx_error", "vy_error")
"""Names of the odometry's velocity error states, in the order (v_x, v_y) (module docstring)."""


class VehicleState(IntEnum):
    """State indices of the vehicle-wide friction layout."""

    MU_X = 0
    """Longitudinal friction coefficient of all tyres."""
    MU_Y = 1
    """Lateral friction coefficient of all tyres."""


class AxleState(IntEnum):
    """State indices of the per-axle friction layout."""

    MU_X_FRONT = 0
    """Longitudinal friction coefficient of the front tyres."""
    MU_Y_FRONT = 1
    """Lateral friction coefficient of the front tyres."""
    MU_X_REAR = 2
    """Longitudinal friction coefficient of the rear tyres."""
    MU_Y_REAR = 3
    """Lateral friction coefficient of the rear tyres."""


class SideState(IntEnum):
    """State indices of the per-side friction layout."""

    MU_X_LEFT = 0
    """Longitudinal friction coefficient of the left tyres (FL, RL)."""
    MU_Y_LEFT = 1
    """Lateral friction coefficient of the left tyres."""
    MU_X_RIGHT = 2
    """Longitudinal friction coefficient of the right tyres (FR, RR)."""
    MU_Y_RIGHT = 3
    """Lateral friction coefficient of the right tyres."""


@dataclass(frozen=True)
class State:
    """One filter state (module docstring)."""

    name: str
    """Name, as reports and outputs show it."""
    prior: float
    """Initial value."""
    std: float
    """Initial standard deviation, also the cap of the standard deviation while nothing observes it."""
    lower: float = -math.inf
    """Lower bound of the estimate (and of the sigma points the measurement model sees)."""
    upper: float = math.inf
    """Upper bound, as ``lower``."""
    random_walk: float = 0.0
    """Process noise of a random walk [unit/sqrt(s)]; used when ``correlation_time`` is infinite."""
    correlation_time: float = math.inf
    """Correlation time of a first-order Gauss-Markov process [s] (``x <- exp(-dt / tau) x``, variance
    ``(1 - exp(-2 dt / tau)) std^2`` added per step); infinite: a random walk."""
    friction_axis: str | None = None
    """``"x"`` or ``"y"`` for a friction coefficient, None for any other state."""
    road: int = 0
    """Surface of a friction state's wheels (0 front, left or car, 1 rear or right): states of one surface
    scale together (:mod:`.ukf`, rule 5)."""
    wheels: tuple[int, ...] = ()
    """Wheels that take their friction from a friction state."""
    calibration: bool = False
    """A calibration state (module docstring): learned only while no friction state is observed."""


@dataclass(frozen=True)
class StateLayout:
    """The filter's states in state order, and the indices derived from them.

    Parameters
    ----------
    states : tuple of State
        The entries; friction states first (the report's ``mu`` is the first block).
    friction_correlation : float
        Correlation of every two friction states in the prior and in the random walk [-].
    separate_roads : bool
        Whether an unobserved surface keeps its friction (per side) or follows the observed one (module docstring).
    """

    states: tuple[State, ...]
    friction_correlation: float = 0.0
    separate_roads: bool = False
    """The roads are told apart by the layout's purpose (per side: split friction): a friction state none of
    whose surface is observed keeps its value instead of following the other surface (:func:`road_change`)."""

    def __post_init__(self) -> None:
        axes = [s.friction_axis is not None for s in self.states]
        if axes != sorted(axes, reverse=True):
            raise ValueError(f"state layout {self.names!r}: the friction states must come first")
        if len(set(self.names)) != len(self.names):
            raise ValueError(f"state layout {self.names!r}: a name is used twice")

    @property
    def n_friction(self) -> int:
        """Number of friction states: the states ``[0, n_friction)``."""
        return sum(s.friction_axis is not None for s in self.states)

    @property
    def size(self) -> int:
        """Number of states."""
        return len(self.states)

    @cached_property
    def names(self) -> tuple[str, ...]:
        """State names, in state order."""
        return tuple(s.name for s in self.states)

    def index(self, name: str) -> int:
        """Index of the state called ``name``."""
        return self.names.index(name)

    @cached_property
    def friction_names(self) -> tuple[str, ...]:
        """Names of the friction states."""
        return self.names[: self.n_friction]

    @cached_property
    def mu_x_states(self) -> IntArray:
        """Indices of the mu_x states."""
        return self._axis("x")

    @cached_property
    def mu_y_states(self) -> IntArray:
        """Indices of the mu_y states."""
        return self._axis("y")

    @cached_property
    def wheel_mu_x(self) -> IntArray:
        """For each wheel (FL, FR, RL, RR), the index of its mu_x state, shape (4,)."""
        return self._wheel_states("x")

    @cached_property
    def wheel_mu_y(self) -> IntArray:
        """For each wheel, the index of its mu_y state, shape (4,)."""
        return self._wheel_states("y")

    @cached_property
    def road(self) -> IntArray:
        """For each friction state, the surface its wheels are on (:attr:`State.road`)."""
        return np.array([s.road for s in self.states[: self.n_friction]], dtype=np.intp)

    @cached_property
    def same_road(self) -> NDArray[np.bool_]:
        """``[i, j]``: friction states i and j are on one surface, shape (n_friction, n_friction)."""
        same: NDArray[np.bool_] = self.road[:, None] == self.road[None, :]
        return same

    @cached_property
    def velocity_errors(self) -> IntArray:
        """Indices of the velocity error states (v_x, v_y), empty if they are not states."""
        return np.array([self.index(name) for name in VELOCITY_ERRORS if name in self.names], dtype=np.intp)

    def indices(self, names: tuple[str, ...]) -> IntArray:
        """Indices of the states called ``names``, empty if they are not states (all or none are)."""
        return np.array([self.index(name) for name in names if name in self.names], dtype=np.intp)

    @cached_property
    def radius_scales(self) -> IntArray:
        """Indices of the rolling-radius scales (front, rear), empty if they are not states."""
        return self.indices(RADIUS_SCALES)

    @cached_property
    def kx_scales(self) -> IntArray:
        """Indices of the longitudinal stiffness scales (front, rear), empty if they are not states."""
        return self.indices(KX_SCALES)

    @cached_property
    def ky_scales(self) -> IntArray:
        """Indices of the cornering stiffness scales (front, rear), empty if they are not states."""
        return self.indices(KY_SCALES)

    @cached_property
    def accel_biases(self) -> IntArray:
        """Indices of the accelerometer biases (b_x, b_y), empty if they are not states."""
        return self.indices(ACCEL_BIASES)

    @cached_property
    def steer_offset(self) -> IntArray:
        """Index of the steering offset (one entry), empty if it is not a state."""
        return self.indices(STEER_OFFSET)

    @cached_property
    def calibration(self) -> NDArray[np.bool_]:
        """For each state, whether it is a calibration state (:attr:`State.calibration`)."""
        return np.array([s.calibration for s in self.states], dtype=bool)

    @cached_property
    def prior(self) -> FloatArray:
        """Initial state."""
        return np.array([s.prior for s in self.states])

    @cached_property
    def variance(self) -> FloatArray:
        """Initial variance of each state, also its cap."""
        return np.array([s.std for s in self.states]) ** 2

    @cached_property
    def correlation(self) -> FloatArray:
        """Correlation matrix of the prior and of the random walks, shape (n, n).

        Friction states correlated by ``friction_correlation`` (with :attr:`separate_roads` only those of one
        surface: the sides of a split-friction road are independent), every other state uncorrelated.
        """
        rho, n_mu = self.friction_correlation, self.n_friction
        c = np.eye(self.size)
        together = self.same_road if self.separate_roads else np.ones((n_mu, n_mu), dtype=bool)
        c[:n_mu, :n_mu] = (1.0 - rho) * np.eye(n_mu) + rho * together
        return c

    @cached_property
    def covariance(self) -> FloatArray:
        """Initial covariance P0, ``correlation * std std^T``."""
        std = np.array([s.std for s in self.states])
        covariance: FloatArray = self.correlation * (std[:, None] * std)
        return covariance

    @cached_property
    def lower(self) -> FloatArray:
        """Lower bound of each state."""
        return np.array([s.lower for s in self.states])

    @cached_property
    def upper(self) -> FloatArray:
        """Upper bound of each state."""
        return np.array([s.upper for s in self.states])

    def _axis(self, axis: str) -> IntArray:
        return np.array([i for i, s in enumerate(self.states) if s.friction_axis == axis], dtype=np.intp)

    def _wheel_states(self, axis: str) -> IntArray:
        out = np.full(N_WHEELS, -1, dtype=np.intp)
        for i, s in enumerate(self.states):
            if s.friction_axis == axis:
                out[list(s.wheels)] = i
        if (out < 0).any():
            raise ValueError(f"state layout {self.names!r} leaves a wheel without a mu_{axis} state")
        return out


def state_layout(settings: EstimatorSettings, prior: Mapping[str, tuple[float, float]] | None = None) -> StateLayout:
    """The filter's states for these settings (module docstring).

    ``prior``: learned calibration ``(value, std)`` by state name (:func:`calibration_states`).
    """
    s = settings
    mu0 = float(np.clip(PRIOR_MU if s.initial_mu is None else s.initial_mu, s.mu_min, s.mu_max))

    def friction(name: str, axis: str, road: int, wheels: tuple[int, ...]) -> State:
        return State(name, mu0, s.initial_std, s.mu_min, s.mu_max, s.mu_random_walk,
                     friction_axis=axis, road=road, wheels=wheels)  # fmt: skip

    if s.per_side:
        left, right = tuple(LEFT_WHEELS), tuple(RIGHT_WHEELS)
        states = [
            friction(SideState.MU_X_LEFT.name.lower(), "x", 0, left),
            friction(SideState.MU_Y_LEFT.name.lower(), "y", 0, left),
            friction(SideState.MU_X_RIGHT.name.lower(), "x", 1, right),
            friction(SideState.MU_Y_RIGHT.name.lower(), "y", 1, right),
        ]
    elif s.per_axle:
        front, rear = tuple(FRONT_WHEELS), tuple(REAR_WHEELS)
        states = [
            friction(AxleState.MU_X_FRONT.name.lower(), "x", 0, front),
            friction(AxleState.MU_Y_FRONT.name.lower(), "y", 0, front),
            friction(AxleState.MU_X_REAR.name.lower(), "x", 1, rear),
            friction(AxleState.MU_Y_REAR.name.lower(), "y", 1, rear),
        ]
    else:
        states = [
            friction(VehicleState.MU_X.name.lower(), "x", 0, ALL_WHEELS),
            friction(VehicleState.MU_Y.name.lower(), "y", 0, ALL_WHEELS),
        ]
    if s.velocity_correlation > 0.0 and min(s.vx_std, s.vy_std) > 0.0:
        for name, std in zip(VELOCITY_ERRORS, (s.vx_std, s.vy_std), strict=True):
            states.append(State(name, 0.0, std, correlation_time=s.velocity_correlation))
    states.extend(calibration_states(s, prior))
    return StateLayout(tuple(states), s.mu_correlation, separate_roads=s.per_side)


CALIBRATION_BOUNDS = {"radius": (0.7, 1.3), "stiffness": (0.3, 3.0), "bias": (-3.0, 3.0), "steer": (-0.1, 0.1)}
"""Bounds of the calibration states by kind: radius 30 % either way (the shipped car's 13 % error inside),
stiffness a factor 3, biases 0.3 g, steering offset 6 degrees."""


def calibration_states(
    settings: EstimatorSettings, prior: Mapping[str, tuple[float, float]] | None = None
) -> list[State]:
    """The calibration states the settings switch on (module docstring).

    Parameters
    ----------
    settings : EstimatorSettings
        Which, their prior standard deviations and random walks.
    prior : mapping, optional
        A learned ``(value, std)`` per state name (:mod:`tire_eucb.estimation.calibration_file`) that
        replaces the settings' prior of that state; default none.
    """
    s, learned = settings, prior or {}
    kinds = (
        (s.calibrate_radius, RADIUS_SCALES, 1.0, s.radius_scale_std, s.radius_scale_random_walk, "radius"),
        (s.calibrate_stiffness, KX_SCALES + KY_SCALES, 1.0, s.stiffness_scale_std, s.stiffness_scale_random_walk,
         "stiffness"),
        (s.calibrate_accel_bias, ACCEL_BIASES, 0.0, s.accel_bias_std, s.accel_bias_random_walk, "bias"),
        (s.calibrate_steer_offset, STEER_OFFSET, 0.0, s.steer_offset_std, s.steer_offset_random_walk, "steer"),
    )  # fmt: skip
    states = []
    for on, names, value, std, walk, kind in kinds:
        lower, upper = CALIBRATION_BOUNDS[kind]
        for name in names if on else ():
            mean, sigma = learned.get(name, (value, std))
            states.append(State(name, float(np.clip(mean, lower, upper)), sigma, lower, upper, walk, calibration=True))
    return states


def road_change(layout: StateLayout, before: ArrayLike, after: ArrayLike, observed: ArrayLike) -> FloatArray:
    """Log of the relative change of each friction state's road over an update.

    The geometric mean of ``after / before`` over the observed states of the state's surface
    (:attr:`StateLayout.road`), or over all observed states if none of its surface is (one
    surface under the car; 0 instead with :attr:`StateLayout.separate_roads`: the other side of
    a split-friction road says nothing of this one); 0 if nothing is observed.

    Parameters
    ----------
    layout : StateLayout
        The states.
    before, after : array_like
        Friction states before and after the update, positive, shape (n_friction,).
    observed : array_like of bool
        The friction states the update observed, shape (n_friction,).

    Returns
    -------
    ndarray
        ``log`` of the factor, shape (n_friction,).
    """
    seen = np.asarray(observed, dtype=bool)
    if not seen.any():
        return np.zeros(seen.size)
    log_change = np.where(seen, np.log(np.asarray(after, dtype=np.float64) / np.asarray(before, dtype=np.float64)), 0.0)
    same = layout.same_road & seen  # [state, observed state of its surface]
    counts = same.sum(axis=1)
    car = 0.0 if layout.separate_roads else log_change.sum() / np.count_nonzero(seen)
    change: FloatArray = np.where(counts > 0, (same @ log_change) / np.maximum(counts, 1), car)
    return change
