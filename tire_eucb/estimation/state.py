"""The filter's state: which friction coefficients it estimates, and which wheel uses which.

Vehicle-wide (default): ``(mu_x, mu_y)``, one pair for all four tyres: the road
under the car is one surface far more often than not, and two states are all
the accelerations (a_x, a_y) can resolve. Per axle: ``(mu_x, mu_y)`` for the
front and for the rear tyres, for split conditions along the car (a puddle
entered by the front axle first, different front and rear tyres); front and
rear can only be told apart through the yaw acceleration or different
utilisation of the axles.

A state value is the tyre's friction coefficient at its nominal load on the
present road; the tyre file's load sensitivity still applies on top of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.vehicle.wheels import FRONT_WHEELS, N_WHEELS, REAR_WHEELS

IntArray = NDArray[np.intp]
FloatArray = NDArray[np.float64]


class VehicleState(IntEnum):
    """State indices of the vehicle-wide layout."""

    MU_X = 0
    """Longitudinal friction coefficient of all tyres."""
    MU_Y = 1
    """Lateral friction coefficient of all tyres."""


class AxleState(IntEnum):
    """State indices of the per-axle layout."""

    MU_X_FRONT = 0
    """Longitudinal friction coefficient of the front tyres."""
    MU_Y_FRONT = 1
    """Lateral friction coefficient of the front tyres."""
    MU_X_REAR = 2
    """Longitudinal friction coefficient of the rear tyres."""
    MU_Y_REAR = 3
    """Lateral friction coefficient of the rear tyres."""


@dataclass(frozen=True)
class StateLayout:
    """Names of the states and the state index each wheel takes its friction from."""

    names: tuple[str, ...]
    """State names, in state order."""
    wheel_mu_x: IntArray
    """For each wheel (FL, FR, RL, RR), the index of its mu_x state, shape (4,)."""
    wheel_mu_y: IntArray
    """For each wheel, the index of its mu_y state, shape (4,)."""
    mu_x_states: IntArray
    """Indices of the mu_x states."""
    mu_y_states: IntArray
    """Indices of the mu_y states."""
    road: IntArray
    """For each state, the surface its wheels are on: 0 for every state of the vehicle-wide
    layout, 0 (front) and 1 (rear) per axle; the states of one surface scale together
    (:mod:`.ukf`, rule 5)."""

    @cached_property
    def same_road(self) -> NDArray[np.bool_]:
        """``[i, j]``: states i and j are on one surface, shape (n_states, n_states)."""
        return self.road[:, None] == self.road[None, :]

    @property
    def size(self) -> int:
        """Number of states."""
        return len(self.names)


def state_layout(per_axle: bool) -> StateLayout:
    """The vehicle-wide or the per-axle layout (module docstring)."""
    if not per_axle:
        states = list(VehicleState)
        return StateLayout(
            names=tuple(s.name.lower() for s in states),
            wheel_mu_x=np.full(N_WHEELS, VehicleState.MU_X, dtype=np.intp),
            wheel_mu_y=np.full(N_WHEELS, VehicleState.MU_Y, dtype=np.intp),
            mu_x_states=np.array([VehicleState.MU_X], dtype=np.intp),
            mu_y_states=np.array([VehicleState.MU_Y], dtype=np.intp),
            road=np.zeros(len(states), dtype=np.intp),
        )
    wheel_mu_x = np.empty(N_WHEELS, dtype=np.intp)
    wheel_mu_y = np.empty(N_WHEELS, dtype=np.intp)
    wheel_mu_x[list(FRONT_WHEELS)], wheel_mu_x[list(REAR_WHEELS)] = AxleState.MU_X_FRONT, AxleState.MU_X_REAR
    wheel_mu_y[list(FRONT_WHEELS)], wheel_mu_y[list(REAR_WHEELS)] = AxleState.MU_Y_FRONT, AxleState.MU_Y_REAR
    return StateLayout(
        names=tuple(s.name.lower() for s in AxleState),
        wheel_mu_x=wheel_mu_x,
        wheel_mu_y=wheel_mu_y,
        mu_x_states=np.array([AxleState.MU_X_FRONT, AxleState.MU_X_REAR], dtype=np.intp),
        mu_y_states=np.array([AxleState.MU_Y_FRONT, AxleState.MU_Y_REAR], dtype=np.intp),
        road=np.array([0, 0, 1, 1], dtype=np.intp),
    )


def road_change(layout: StateLayout, before: ArrayLike, after: ArrayLike, observed: ArrayLike) -> FloatArray:
    """Log of the relative change of each state's road over an update.

    The geometric mean of ``after / before`` over the observed states of the state's surface
    (:attr:`StateLayout.road`), or over all observed states if none of its surface is (one
    surface under the car); 0 if nothing is observed.

    Parameters
    ----------
    layout : StateLayout
        The states.
    before, after : array_like
        Friction states before and after the update, positive, shape (n_states,).
    observed : array_like of bool
        The states the update observed, shape (n_states,).

    Returns
    -------
    ndarray
        ``log`` of the factor, shape (n_states,).
    """
    seen = np.asarray(observed, dtype=bool)
    if not seen.any():
        return np.zeros(seen.size)
    log_change = np.where(seen, np.log(np.asarray(after, dtype=np.float64) / np.asarray(before, dtype=np.float64)), 0.0)
    same = layout.same_road & seen  # [state, observed state of its surface]
    counts = same.sum(axis=1)
    car = log_change.sum() / np.count_nonzero(seen)
    return np.where(counts > 0, (same @ log_change) / np.maximum(counts, 1), car)
