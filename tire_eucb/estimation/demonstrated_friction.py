"""The friction the car demonstrably uses: a lower bound of each friction state.

The accelerometer measures the specific force, i.e. the sum of the tyre forces and the
aerodynamic drag over the mass (:mod:`.measurement_model`). A tyre cannot carry more than
its friction times its load, so the measured acceleration and the estimated loads give,
without any tyre model, a friction the road must at least provide: the car is using it.

**The force each group of wheels carries** (a friction state's wheels,
:attr:`.state.State.wheels`). For the whole car (the default layout) it is the measured
one: ``F_x = m (a_x - F_drag / m)``, ``F_y = m a_y`` (body frame; at the steer angles of
normal driving the wheel frames differ from it by a few per cent of the other
component). For one axle it is split conservatively:

- laterally by the steady-state yaw balance ``F_yf l_f = F_yr l_r``, i.e. the front axle
  carries ``l_r / L`` of ``m a_y`` and the rear ``l_f / L`` (Gillespie 1992, ch. 6: the
  static distribution of the cornering force). A yaw acceleration moves force between
  the axles; when it is measured its share ``I_z |dr/dt| / L`` is taken off both axles,
  so that neither is credited with force the other may have carried;
- a group that holds only part of an axle (one side) is credited with no lateral force:
  the load transfer shares it unevenly between the sides;
- longitudinally not at all: how the drive and brake forces are shared (drive layout,
  brake balance, ABS) is not known to the filter, and an axle may carry none of them.

**Its capacity**: ``C_x = sum_i f_x,i F_z,i (1 + |mu_x_asymmetry|)`` and
``C_y = sum_i f_y,i F_z,i`` over the group's wheels, ``F_z`` the quasi-static loads and
``f`` the tyre file's load factor ``mu(F_z) / mu(F_z0)``: a state value ``mu`` lets the
wheels carry at most ``mu C``. The asymmetry is taken at its larger side (a state that
brakes at ``mu (1 - asymmetry)`` is credited with the larger driving friction), so the
bound stays below what the state must be.

**The bound of a state.** With the demonstrated utilisations ``u_x = |F_x| / C_x``,
``u_y = |F_y| / C_y`` the friction ellipse of the group (Pacejka 2012, section 4.3.2;
a weighted mean of the wheels' points in their ellipses lies in the ellipse) says
``(u_x / mu_x)^2 + (u_y / mu_y)^2 <= 1``. One constraint for two states: each state
alone is bounded by its own term (``mu_x >= u_x``), and with the anisotropy of a road
limited, ``mu_x / mu_y`` within ``[1/k, k]`` (:data:`MAX_ANISOTROPY`), the other term adds:
``mu_x >= sqrt(u_x^2 + (u_y / k)^2)`` and ``mu_y >= sqrt(u_y^2 + (u_x / k)^2)``
(substitute ``mu_y <= k mu_x`` into the ellipse).

**Noise and memory.** The accelerations are low-passed (first order,
:data:`SMOOTHING`: IMU vibration of 0.9 m/s^2 at 100 Hz is left at 0.14 m/s^2) and an
allowance (``demonstrated_friction_margin``, m/s^2, for the remaining noise, the
accelerometer's bias and the drag model) is taken off each component's magnitude
before the division. The bound is the maximum over the last ``memory`` seconds
(``demonstrated_friction_memory``): it is about the road the car is on now, so the use
of a dry corner lets go of the estimate that long after it (a wet patch that follows is
then read from its own excitation).
"""

from __future__ import annotations

import math
from collections import deque
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tire_eucb.estimation.measurement_model import Channel, StepContext
from tire_eucb.estimation.state import StateLayout
from tire_eucb.models.brush_tire import BrushTire
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.vehicle.wheels import FRONT_WHEELS, N_WHEELS, REAR_WHEELS

FloatArray = NDArray[np.float64]

SMOOTHING = 0.2
"""Time constant of the accelerations' low-pass [s]: a brake pulse or a lane change (0.5-2 s) is
kept at 90 % or more, white noise at 100 Hz is cut to ``sqrt(dt / (2 tau))`` = 0.16 of its std."""

MAX_ANISOTROPY = 1.5
"""Largest ratio of a road's mu_x and mu_y the bound assumes (module docstring): car tyres on
asphalt, wet or dry, and on snow read ``mu_x / mu_y`` of 0.9-1.3 (Pacejka 2012, ch. 4)."""


class Demonstrated(NamedTuple):
    """One step's demonstrated friction per friction state [-], shape (n_friction,) each."""

    bound: FloatArray
    """The maximum of ``used`` over the memory: the state's lower bound."""
    used: FloatArray
    """This step's utilisation of the whole car in the state's direction (low-passed, the allowance
    taken off, not held): whether the car uses friction at all (:mod:`.ukf`, rule 5). The car's, not
    the axle's, so that a per-axle mu_x counts as used in braking, whose split the bound leaves out."""


class DemonstratedFriction:
    """The friction each state must at least have, step by step (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        The vehicle (mass, axle positions, yaw inertia).
    tire : BrushTire
        Its tyres (the longitudinal asymmetry).
    layout : StateLayout
        The friction states and their wheels.
    memory : float
        Length of the windowed maximum [s], > 0.
    margin : float
        Allowance taken off each acceleration's magnitude [m/s^2], >= 0.
    """

    def __init__(
        self, vehicle: VehicleParameters, tire: BrushTire, layout: StateLayout, memory: float, margin: float
    ) -> None:
        n = layout.n_friction
        self.memory, self.margin = float(memory), float(margin)
        self.mass, self.inertia, wheelbase = vehicle.mass, vehicle.yaw_inertia, vehicle.wheelbase
        members = np.zeros((n, N_WHEELS))  # [state, wheel]: the state's wheels
        share_y = np.zeros(n)
        for i, state in enumerate(layout.states[:n]):
            members[i, list(state.wheels)] = 1.0
            for axle, share in ((FRONT_WHEELS, vehicle.l_r), (REAR_WHEELS, vehicle.l_f)):
                if set(axle) <= set(state.wheels):  # a whole axle: its static share; a part of one: none
                    share_y[i] += share / wheelbase
        self._members = members
        whole_car = members.sum(axis=1) == N_WHEELS
        self._share_x = whole_car.astype(np.float64)  # longitudinal: only the whole car's is known
        self._share_y = share_y
        self._transient = np.where(whole_car, 0.0, 1.0 / wheelbase)  # yaw acceleration's share, per axle
        self._x_axis = np.array([s.friction_axis == "x" for s in layout.states[:n]])
        self._asymmetry = 1.0 + abs(tire.mu_x_asymmetry)
        self.reset()

    def reset(self) -> None:
        """Forget the past: no acceleration seen, no bound."""
        self._smoothed: FloatArray | None = None
        self._window: list[deque[tuple[float, float]]] = [deque() for _ in range(self._members.shape[0])]
        self._t = 0.0

    def step(self, dt: float, context: StepContext) -> Demonstrated:
        """The friction each state demonstrably has after this step's measurement.

        Parameters
        ----------
        dt : float
            Time since the last step [s] (0 on the first).
        context : StepContext
            The step's loads, load factors, drag and measured channels (:meth:`.MeasurementModel.prepare`).
        """
        z = context.z
        tyre = np.array([z[Channel.AX] - context.drag / self.mass, z[Channel.AY]])
        if self._smoothed is None:
            self._smoothed = tyre
        else:
            self._smoothed = self._smoothed + (1.0 - math.exp(-dt / SMOOTHING)) * (tyre - self._smoothed)
        ax, ay = np.maximum(np.abs(self._smoothed) - self.margin, 0.0) * self.mass
        fy = self._share_y * ay
        if len(z) > Channel.YAW_ACCELERATION:
            fy = np.maximum(fy - self._transient * self.inertia * abs(float(z[Channel.YAW_ACCELERATION])), 0.0)
        capacity_x = self._members @ (context.load_factor_x * context.fz) * self._asymmetry
        capacity_y = self._members @ (context.load_factor_y * context.fz)
        bound = self._combined(self._share_x * ax / capacity_x, fy / capacity_y)
        car_x = ax / float(context.load_factor_x @ context.fz) / self._asymmetry
        car_y = ay / float(context.load_factor_y @ context.fz)
        self._t += dt
        held = np.array([self._hold(i, value) for i, value in enumerate(bound.tolist())])
        return Demonstrated(held, self._combined(np.full(len(bound), car_x), np.full(len(bound), car_y)))

    def _combined(self, ux: FloatArray, uy: FloatArray) -> FloatArray:
        """Each state's demonstrated friction from the utilisations of its axis and the other (module docstring)."""
        combined: FloatArray = np.where(
            self._x_axis, np.hypot(ux, uy / MAX_ANISOTROPY), np.hypot(uy, ux / MAX_ANISOTROPY)
        )
        return combined

    def _hold(self, i: int, value: float) -> float:
        """Maximum of state ``i``'s values over the last ``memory`` seconds (a monotone queue)."""
        window, t = self._window[i], self._t
        while window and window[-1][1] <= value:
            window.pop()
        window.append((t, value))
        while window[0][0] < t - self.memory:
            window.popleft()
        return window[0][1]
