"""Quasi-static vertical wheel loads from the measured accelerations.

Assumptions: flat road, rigid body in steady state (no pitch or roll dynamics,
no heave), lateral load transfer through the suspension springs with the roll
centres at ground level. Then, with ``W = m g``, ``L = l_f + l_r``:

- static axle loads ``W l_r / L`` (front) and ``W l_f / L`` (rear);
- longitudinal transfer ``m a_x h / L`` from the front to the rear axle;
- lateral transfer of axle ``i`` (``i`` = front, rear), added to its right wheel and
  taken from its left wheel for a positive (leftward) ``a_y``:
  ``dF_z,i = s_i m a_y h / t_i``, with ``s_i`` the axle's share of the roll
  stiffness (``s_f`` = ``roll_stiffness_front_share``, ``s_r = 1 - s_f``).

The roll moment ``m a_y h`` is carried by the axles in proportion to their roll
stiffness; with roll centres above ground part of it would go through the links
instead, which changes the split between the axles but not the total. A
roll-centre height would add two parameters that are rarely known well; the
share already sets the split the tyres see.

Wheel lift: an axle load is clipped to ``[0, W]`` (all the load on the other
axle); an axle's lateral transfer is clipped to half its load (the inner wheel
lifts) and the roll moment it cannot carry goes to the other axle, up to that
axle's limit; beyond both (roll-over) the loads stay at the limit. Lateral
transfer only moves load within an axle, so the loads always sum to ``m g``.

The accelerations are the accelerometer's (specific force, gravity excluded), in
the body frame.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.vehicle.parameters import GRAVITY, VehicleParameters
from tire_eucb.vehicle.wheels import N_WHEELS, Wheel

FloatArray = NDArray[np.float64]


def static_loads(vehicle: VehicleParameters) -> FloatArray:
    """Static wheel loads at rest on a flat road, shape (4,) [N]."""
    return wheel_loads(vehicle, 0.0, 0.0)


def wheel_loads(vehicle: VehicleParameters, ax: ArrayLike, ay: ArrayLike) -> FloatArray:
    """Quasi-static vertical loads of the four wheels (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        Mass, geometry and roll-stiffness share.
    ax, ay : array_like
        Longitudinal and lateral acceleration at the CG, body frame [m/s^2], shape (...).

    Returns
    -------
    ndarray
        Loads [N], shape (..., 4), each >= 0, summing to ``m g``. NaN in gives NaN out.
    """
    m, h = vehicle.mass, vehicle.cg_height
    weight = m * GRAVITY
    ax_a = np.asarray(ax, dtype=np.float64)
    ay_a = np.asarray(ay, dtype=np.float64)
    front = np.minimum(np.maximum((weight * vehicle.l_r - m * ax_a * h) / vehicle.wheelbase, 0.0), weight)
    rear = weight - front
    roll_moment = m * ay_a * h
    share = vehicle.roll_stiffness_front_share
    moment_f, moment_r = np.abs(share * roll_moment), np.abs((1.0 - share) * roll_moment)
    limit_f = 0.5 * front * vehicle.track_front  # roll moment that lifts the inner front wheel
    limit_r = 0.5 * rear * vehicle.track_rear
    excess_f = np.maximum(moment_f - limit_f, 0.0)
    excess_r = np.maximum(moment_r - limit_r, 0.0)
    direction = np.sign(roll_moment)
    transfer_f = direction * np.minimum(moment_f + excess_r, limit_f) / vehicle.track_front
    transfer_r = direction * np.minimum(moment_r + excess_f, limit_r) / vehicle.track_rear
    loads = np.empty((*np.broadcast_shapes(ax_a.shape, ay_a.shape), N_WHEELS))
    loads[..., Wheel.FL] = 0.5 * front - transfer_f
    loads[..., Wheel.FR] = 0.5 * front + transfer_f
    loads[..., Wheel.RL] = 0.5 * rear - transfer_r
    loads[..., Wheel.RR] = 0.5 * rear + transfer_r
    return loads
