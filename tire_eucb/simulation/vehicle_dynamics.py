"""Planar vehicle: longitudinal, lateral and yaw motion, four wheel spins, tyre relaxation.

Equations (REP-103 body frame, CG reference; Gillespie 1992 ch. 6, Pacejka 2012 ch. 1):

- body, in the road plane, with ``F``, ``M_z`` the tyre forces summed at the CG
  (:func:`tire_eucb.vehicle.forces.body_forces`), the aerodynamic drag ``F_d`` and gravity
  in the road frame ``g_r`` (:func:`tire_eucb.simulation.road.gravity_in_road`: grade
  theta positive uphill, bank phi REP-103 roll, left side up):
  ``m (dv_x/dt - r v_y) = F_x + F_d + m g_r,x``, ``g_r,x = -g sin theta``;
  ``m (dv_y/dt + r v_x) = F_y + m g_r,y``, ``g_r,y = -g cos theta sin phi``; ``I_z dr/dt = M_z``.
  So at constant speed up a grade the tyres carry ``m g sin theta`` (plus drag and rolling
  resistance). An accelerometer at the CG aligned with the road reads the specific force
  (REP-145: acceleration minus gravity) ``((F_x + F_d)/m, F_y/m, g cos theta cos phi)``;
  on a level road the plant is what it was before grade and bank were added, to the bit;
- pose in the ground frame: ``dX/dt = v_x cos(psi) - v_y sin(psi)``,
  ``dY/dt = v_x sin(psi) + v_y cos(psi)``, ``dpsi/dt = r``;
- wheel spin ``J dOmega/dt = T_drive - T_brake sign(Omega) - R_e F_x - f_r F_z R_e sign(Omega)``
  (rolling resistance as a moment, Gillespie 1992 eq 10-1 with ``f_r`` its coefficient);
- tyre lag, first-order relaxation of the slips (Pacejka 2012 section 7.2.2, eqs 7.10-7.11
  written for the practical slips): ``sigma_k dk/dt + |V_cx| k = Omega R_e - V_cx`` and
  ``sigma_a dq/dt + |V_cx| q = V_cy`` with ``q = tan(alpha)``; the steady state is the
  kinematic slip of :mod:`tire_eucb.kinematics`, and the tyre forces are the Magic
  Formula's at the relaxed slips. This also keeps the wheel-spin equation non-stiff at low
  speed (the force then follows the tread deflection, not ``1/|V_cx|``);
- vertical loads, quasi-static (:func:`tire_eucb.vehicle.loads.wheel_loads`) at the
  specific force passed through a first-order lag of ``load_lag`` (body pitch and roll do
  not follow the accelerations instantly; this also breaks the algebraic loop
  force -> acceleration -> load -> force). On grade and bank the weight normal to the road
  is ``c m g``, ``c = cos theta cos phi``; the loads are homogeneous of degree one in the
  weight and the transfer moments, so they are ``c wheel_loads(a_x / c, a_y / c)``;
- body pitch and roll on the suspension (:func:`body_attitude`), from the same lagged specific
  force: ``pitch = -K_pitch a_x / g`` (nose down when braking, REP-103 pitch positive),
  ``roll = K_roll a_y / g`` (a left turn rolls the body to the right, REP-103 roll positive),
  with the gradients of :class:`ChassisParameters` (Gillespie 1992). They move no load (the
  load transfer above is the rigid-body one) and turn the IMU with the body (:mod:`.imu_model`).

Integration: fixed step, semi-implicit Euler (forces from the state at the start of the
step; spins and velocities first, then pose and the slips from the updated spins and
velocities). The relaxation equations are integrated exactly for inputs held over the step,
``q+ = q + (u - |V_cx| q) (dt/sigma) phi(|V_cx| dt/sigma)``, ``phi(a) = (1 - e^-a)/a``, which is
stable at any speed. The spin-slip pair is an oscillator of angular frequency
``sqrt(R_e^2 K_x / (J sigma_k))`` ~ 250 rad/s for a car tyre; semi-implicit Euler is stable
for ``omega dt < 2``, so the default ``dt = 1 ms`` has a margin of 8. A brake torque can
stop a wheel but never reverse it (Coulomb friction: it removes at most the spin there is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from tire_eucb.simulation.road import FLAT, RoadSlope, gravity_in_road
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.vehicle.forces import aerodynamic_drag, body_forces
from tire_eucb.vehicle.loads import wheel_loads
from tire_eucb.vehicle.parameters import GRAVITY, VehicleParameters
from tire_eucb.vehicle.wheels import N_WHEELS, steer_angles, wheel_centre_velocities

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ChassisParameters:
    """What the plant needs beyond :class:`VehicleParameters` (typical passenger-car values)."""

    spin_inertia: float = 1.0
    """Spin inertia J of one wheel with tyre, brake disc and driveline share [kg m^2]:
    0.8-1.2 for a 16-17 inch car wheel (Gillespie 1992, ch. 2)."""
    relaxation_longitudinal: float = 0.15
    """Longitudinal relaxation length sigma_k [m]: 0.1-0.2 m for car tyres (Pacejka 2012 section 7.2)."""
    relaxation_lateral: float = 0.4
    """Lateral relaxation length sigma_a [m]: about the contact length plus half the radius, 0.3-0.6 m."""
    rolling_resistance: float = 0.012
    """Rolling resistance coefficient f_r [-] on asphalt (Gillespie 1992 ch. 4: 0.01-0.015)."""
    load_lag: float = 0.05
    """Time constant of the load transfer behind the accelerations [s] (body roll and pitch)."""
    pitch_gradient: float = 2.0 * math.pi / 180.0
    """Body pitch per g of longitudinal acceleration [rad/g]: 1 deg at 0.5 g; Gillespie 1992 ch. 9
    (brake dive and acceleration squat of passenger cars with anti-dive geometry, 1-2 deg/g)."""
    roll_gradient: float = 4.0 * math.pi / 180.0
    """Body roll per g of lateral acceleration [rad/g]: Gillespie 1992 ch. 8 (roll gradients of
    passenger cars 3-7 deg/g)."""
    dt: float = 1e-3
    """Integration step [s]."""


@dataclass
class PlantState:
    """The integrated state; arrays of four are in wheel order FL, FR, RL, RR."""

    vx: float
    """Longitudinal velocity of the CG, body frame [m/s]."""
    vy: float = 0.0
    """Lateral velocity of the CG, body frame [m/s]."""
    yaw_rate: float = 0.0
    """Yaw rate r [rad/s]."""
    x: float = 0.0
    """Ground-frame position of the CG [m]."""
    y: float = 0.0
    """Ground-frame position of the CG [m]."""
    yaw: float = 0.0
    """Heading psi [rad]."""
    omega: FloatArray = field(default_factory=lambda: np.zeros(N_WHEELS))
    """Spin speeds [rad/s]."""
    wheel_angle: FloatArray = field(default_factory=lambda: np.zeros(N_WHEELS))
    """Integrated spin angles [rad]."""
    kappa: FloatArray = field(default_factory=lambda: np.zeros(N_WHEELS))
    """Relaxed practical slip ratios [-]."""
    tan_alpha: FloatArray = field(default_factory=lambda: np.zeros(N_WHEELS))
    """Relaxed tangents of the slip angles [-]."""
    load_ax: float = 0.0
    """Lagged longitudinal specific force that sets the loads [m/s^2]."""
    load_ay: float = 0.0
    """Lagged lateral specific force that sets the loads [m/s^2]."""


@dataclass(frozen=True)
class Actuation:
    """The driver's commands of one step."""

    steer: float
    """Road-wheel steer angle of both front wheels [rad], left positive."""
    drive_torque: FloatArray
    """Drive torque per wheel [N m], shape (4,)."""
    brake_torque: FloatArray
    """Brake torque per wheel [N m], >= 0, shape (4,)."""


@dataclass(frozen=True)
class PlantOutput:
    """What happened during one step (forces at its start, accelerations over it)."""

    fx: FloatArray
    """Tyre longitudinal forces, wheel frames [N], shape (4,)."""
    fy: FloatArray
    """Tyre lateral forces, wheel frames [N], shape (4,)."""
    fz: FloatArray
    """Vertical loads [N], shape (4,)."""
    ax: float
    """Longitudinal specific force at the CG [m/s^2] (what an accelerometer reads)."""
    ay: float
    """Lateral specific force at the CG [m/s^2]."""
    az: float
    """Specific force normal to the road, ``g cos theta cos phi`` [m/s^2]."""
    yaw_acceleration: float
    """dr/dt [rad/s^2]."""


def free_rolling_state(vehicle: VehicleParameters, speed: float, radius_scale: FloatArray | None = None) -> PlantState:
    """Straight running at ``speed`` [m/s] with the wheels rolling freely (``Omega = v / R_e``).

    ``radius_scale``: the wheels' true rolling radii over the vehicle's, shape (4,) (:class:`Plant`).
    """
    radius = vehicle.wheel_radii() if radius_scale is None else vehicle.wheel_radii() * radius_scale
    return PlantState(vx=speed, omega=np.full(N_WHEELS, speed) / radius)


def body_attitude(chassis: ChassisParameters, ax: float, ay: float) -> tuple[float, float]:
    """Pitch and roll of the body on its suspension relative to the road [rad] (module docstring).

    Parameters
    ----------
    chassis : ChassisParameters
        The pitch and roll gradients.
    ax, ay : float
        The (lagged) specific force in the road plane [m/s^2].

    Returns
    -------
    pitch, roll : float
        REP-103 angles: pitch positive nose down, roll positive right side down.
    """
    return -chassis.pitch_gradient * ax / GRAVITY, chassis.roll_gradient * ay / GRAVITY


class Plant:
    """The vehicle on its true tyres (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        Mass, inertia, geometry, rolling radii, drag.
    tire : TruthTire
        The tyre of all four wheels.
    chassis : ChassisParameters, optional
        Wheel inertia, relaxation lengths, rolling resistance, load lag, step.
    radius_scale : ndarray, optional
        The wheels' true rolling radii over the vehicle's ``wheel_radii()``, shape (4,): a real
        car's wheels roll on radii that its vehicle file knows only to about 1 %
        (:mod:`.real_car_sensors`); default 1.
    """

    def __init__(
        self,
        vehicle: VehicleParameters,
        tire: TruthTire,
        chassis: ChassisParameters | None = None,
        radius_scale: FloatArray | None = None,
    ) -> None:
        self.vehicle = vehicle
        self.tire = tire
        self.chassis = chassis or ChassisParameters()
        self._radius = vehicle.wheel_radii() if radius_scale is None else vehicle.wheel_radii() * radius_scale

    def step(
        self,
        state: PlantState,
        actuation: Actuation,
        scale_x: FloatArray,
        scale_y: FloatArray,
        slope: RoadSlope = FLAT,
    ) -> PlantOutput:
        """Advance ``state`` in place by one step ``chassis.dt``.

        Parameters
        ----------
        state : PlantState
            Updated in place.
        actuation : Actuation
            Steer, drive and brake torques, held over the step.
        scale_x, scale_y : ndarray
            Friction scales of the wheels' Magic Formula (:mod:`.truth_tire`), shape (4,).
        slope : RoadSlope
            Grade and bank under the car, held over the step; default level.

        Returns
        -------
        PlantOutput
            Forces at the start of the step and the resulting accelerations.
        """
        v, ch, s = self.vehicle, self.chassis, state
        dt = ch.dt
        steer = steer_angles(actuation.steer, actuation.steer)
        gx, gy, gz = gravity_in_road(slope)
        normal = -gz / GRAVITY  # cos theta cos phi
        fz = normal * wheel_loads(v, s.load_ax / normal, s.load_ay / normal)
        vcx, _ = wheel_centre_velocities(v, s.vx, s.vy, s.yaw_rate, steer)
        fx, fy = self.tire.forces(s.kappa, np.arctan(s.tan_alpha), fz, vcx, scale_x, scale_y)
        total = body_forces(v, fx, fy, steer)
        ax = float((total.fx + aerodynamic_drag(v, s.vx)) / v.mass)
        ay = float(total.fy / v.mass)
        yaw_acceleration = float(total.mz / v.yaw_inertia)

        spin_sign = np.tanh(s.omega / 0.1)  # sign(Omega), smooth within 0.1 rad/s of standstill
        rolling = ch.rolling_resistance * fz * self._radius * spin_sign
        omega = s.omega + dt * (actuation.drive_torque - self._radius * fx - rolling) / ch.spin_inertia
        brake_step = dt * np.maximum(actuation.brake_torque, 0.0) / ch.spin_inertia
        omega = np.sign(omega) * np.maximum(np.abs(omega) - brake_step, 0.0)  # brakes never reverse a wheel

        cos_yaw, sin_yaw = np.cos(s.yaw), np.sin(s.yaw)
        s.x += dt * (s.vx * cos_yaw - s.vy * sin_yaw)
        s.y += dt * (s.vx * sin_yaw + s.vy * cos_yaw)
        s.yaw += dt * s.yaw_rate
        s.vx, s.vy = s.vx + dt * (ax + gx + s.yaw_rate * s.vy), s.vy + dt * (ay + gy - s.yaw_rate * s.vx)
        s.yaw_rate += dt * yaw_acceleration
        s.wheel_angle = s.wheel_angle + dt * omega
        s.omega = omega

        vcx, vcy = wheel_centre_velocities(v, s.vx, s.vy, s.yaw_rate, steer)
        s.kappa = _relax(s.kappa, omega * self._radius - vcx, vcx, ch.relaxation_longitudinal, dt)
        s.tan_alpha = _relax(s.tan_alpha, vcy, vcx, ch.relaxation_lateral, dt)
        lag = -np.expm1(-dt / ch.load_lag)
        s.load_ax += lag * (ax - s.load_ax)
        s.load_ay += lag * (ay - s.load_ay)
        return PlantOutput(fx=fx, fy=fy, fz=fz, ax=ax, ay=ay, az=-gz, yaw_acceleration=yaw_acceleration)


def _relax(q: FloatArray, drive: FloatArray, vcx: FloatArray, sigma: float, dt: float) -> FloatArray:
    """Exact step of ``sigma dq/dt = drive - |V_cx| q`` with inputs held (module docstring)."""
    a = np.abs(vcx) * dt / sigma
    phi = np.where(a > 1e-9, -np.expm1(-a) / np.maximum(a, 1e-300), 1.0)
    return q + (drive - np.abs(vcx) * q) * (dt / sigma) * phi
