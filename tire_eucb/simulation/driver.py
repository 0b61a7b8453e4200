"""The driver: path following by pure pursuit, longitudinal acceleration demand to torques.

Steering (pure pursuit, Coulter 1992): the target is the point of the path
``Y = path(X)`` at a preview distance ``l_d = max(l_min, t_preview v_x)`` ahead; in
the body frame it lies at ``(l_x, l_y)``, the arc through it has the curvature
``c = 2 l_y / (l_x^2 + l_y^2)``, and the kinematic bicycle (Gillespie 1992 eq 6-1)
steers ``delta = atan(L c)``, limited to ``max_steer``.

Longitudinal: the scenario demands an acceleration ``a`` (:mod:`.scenarios`); the
force to deliver is ``m a - F_d + f_r m g + m g sin theta`` (drag, rolling resistance
and the grade theta compensated, as a driver holding a speed up a hill does), delivered
through a first-order lag of ``actuator_lag`` (brake pressure build-up and engine torque
response take 0.1-0.3 s; a step of torque would also be a step of wheel slip no tyre
follows). A positive force is drive torque ``F R_e`` shared by the front wheels
(a front-wheel-drive car); a negative one is brake torque ``|F| R_e``
distributed ``brake_front_share`` to the front axle, half per wheel.

ABS: each wheel's brake torque is scaled by
``clip((kappa - kappa_release) / (kappa_apply - kappa_release), 0, 1)`` of its
present slip: full torque above ``kappa_apply``, none below ``kappa_release``,
so a wheel never locks on a low-friction surface (a simple slip-threshold ABS
without the pressure cycling of a real one).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tire_eucb.simulation.vehicle_dynamics import Actuation, ChassisParameters, PlantState
from tire_eucb.vehicle.forces import aerodynamic_drag
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.vehicle.wheels import FRONT_WHEELS, N_WHEELS, REAR_WHEELS

FloatArray = NDArray[np.float64]

Path = Callable[[float], float]
"""Lateral position of the path ``Y(X)`` [m] at the ground-frame ``X`` [m]."""


@dataclass(frozen=True)
class DriverSettings:
    """Gains and limits of the driver model."""

    preview_time: float = 0.7
    """Preview time of pure pursuit [s]: 0.5-1 s is how far ahead drivers look in lane changes."""
    min_preview: float = 4.0
    """Least preview distance [m]."""
    max_steer: float = 0.5
    """Road-wheel steer limit [rad]."""
    brake_front_share: float = 0.6
    """Front axle's share of the brake torque [-]: near the ideal share (l_r + h a/g)/L at 0.3 g."""
    kappa_apply: float = -0.08
    """ABS: slip above which the full brake torque acts [-]."""
    kappa_release: float = -0.15
    """ABS: slip below which the brake is released [-]."""
    actuator_lag: float = 0.15
    """Time constant of the delivered longitudinal force behind the demand [s]."""


class Driver:
    """Steer and torques from the path and the demanded acceleration (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        Wheelbase, mass, radii, drag.
    chassis : ChassisParameters
        Rolling resistance.
    settings : DriverSettings, optional
        Gains and limits.
    """

    def __init__(
        self, vehicle: VehicleParameters, chassis: ChassisParameters, settings: DriverSettings | None = None
    ) -> None:
        self.vehicle = vehicle
        self.chassis = chassis
        self.settings = settings or DriverSettings()
        self._radius = vehicle.wheel_radii()
        self._force: float | None = None

    def steer(self, state: PlantState, path: Path) -> float:
        """Pure-pursuit road-wheel steer angle [rad] (module docstring)."""
        s = self.settings
        preview = max(s.min_preview, s.preview_time * abs(state.vx))
        dx = preview
        dy = path(state.x + preview) - state.y
        cos_yaw, sin_yaw = math.cos(state.yaw), math.sin(state.yaw)
        lx = cos_yaw * dx + sin_yaw * dy
        ly = -sin_yaw * dx + cos_yaw * dy
        curvature = 2.0 * ly / (lx * lx + ly * ly)
        delta = math.atan(self.vehicle.wheelbase * curvature)
        return max(-s.max_steer, min(s.max_steer, delta))

    def actuation(self, state: PlantState, path: Path, acceleration: float, grade: float = 0.0) -> Actuation:
        """The commands of one step ``chassis.dt`` for the demanded longitudinal acceleration [m/s^2].

        ``grade``: the road's grade angle under the car [rad], positive uphill
        (:mod:`tire_eucb.simulation.road`). Called once per step: the delivered force is a
        state (it starts at the first demand).
        """
        v, s = self.vehicle, self.settings
        demand = (
            v.mass * acceleration - float(aerodynamic_drag(v, state.vx)) + self.chassis.rolling_resistance * v.weight
        ) + v.weight * math.sin(grade)
        lag = -math.expm1(-self.chassis.dt / s.actuator_lag)
        force = demand if self._force is None else self._force + lag * (demand - self._force)
        self._force = force
        drive = np.zeros(N_WHEELS)
        brake = np.zeros(N_WHEELS)
        if force >= 0.0:
            drive[list(FRONT_WHEELS)] = 0.5 * force * self._radius[list(FRONT_WHEELS)]
        else:
            brake[list(FRONT_WHEELS)] = 0.5 * s.brake_front_share * -force * self._radius[list(FRONT_WHEELS)]
            brake[list(REAR_WHEELS)] = 0.5 * (1.0 - s.brake_front_share) * -force * self._radius[list(REAR_WHEELS)]
            abs_factor = np.clip((state.kappa - s.kappa_release) / (s.kappa_apply - s.kappa_release), 0.0, 1.0)
            brake *= abs_factor
        return Actuation(steer=self.steer(state, path), drive_torque=drive, brake_torque=brake)


def speed_hold(target: Callable[[float], float], gain: float = 1.0) -> Callable[[float, float], float]:
    """Acceleration demand ``gain (v_target(t) - v_x)`` of a driver holding a speed profile [m/s^2].

    Parameters
    ----------
    target : callable
        Target speed [m/s] at time t [s].
    gain : float
        Proportional gain [1/s]: 1/s closes the speed loop in about a second.
    """
    return lambda t, vx: gain * (target(t) - vx)
