"""The filter's measurement function: friction state -> predicted accelerations.

Per step, everything that does not depend on friction is computed once
(:meth:`MeasurementModel.prepare`): the wheel slips from the measured motion,
the quasi-static loads from the measured accelerations, and the tyre's
stiffnesses and friction load sensitivity at those loads. The prediction
(:meth:`MeasurementModel.predict`) then only sets each wheel's friction from
the state and evaluates the force model, for all sigma points at once:

``a_x = (sum_i F_x,i + F_drag) / m``, ``a_y = sum_i F_y,i / m``,
``dr/dt = M_z / I_z``, with the wheel forces turned into the body frame
(:mod:`tire_eucb.vehicle.forces`). At one step these are linear in the wheel-frame
forces: ``a = F_x C_x + F_y C_y + (F_drag / m, 0, 0)`` with the (4, channels)
matrices ``C_x``, ``C_y`` of the step's steer angles (``StepContext.to_channels``:
``C_x = (cos d, sin d, sin d p_x - cos d p_y) / (m, m, I_z)``,
``C_y = (-sin d, cos d, cos d p_x + sin d p_y) / (m, m, I_z)`` per wheel at
``(p_x, p_y)``), so a prediction is two matrix products.

The accelerometer measures specific force: the non-gravitational force over
the mass, i.e. exactly the tyre and aerodynamic forces. So road grade and bank
do not enter this balance (only the loads, by their cosine, neglected).

Each wheel's friction is the state value times the tyre's load factor
``mu(F_z)/mu(F_z0)`` (the file's ``mu_*_load_sensitivity``) and, longitudinally,
its direction factor ``1 +- mu_x_asymmetry`` (driving or braking, by the sign of the
wheel's S_x at each sigma point); a state is thus the friction coefficient at the
tyre's nominal load, mu_x the mean of driving and braking. A tyre file with
speed-dependent friction is used with its dynamic (sliding) coefficients.

Noise of the step (:meth:`MeasurementModel.prepare`, ``StepContext.noise``): the
accelerometer noise of the settings is not all. The slips are computed from measured
inputs, and an error in an input moves the predicted force as surely as an error in the
accelerometer moves the measured one; a filter that takes the inputs as exact explains
that error with friction (on a straight road, where the force is small and its
sensitivity to mu is nil, it drags mu to a bound). In the linear range of the tyre
(the input errors are small, and the linear slope is the largest: an upper bound
beyond it) ``dF_x = k_x dS_x``, ``dF_y = k_y dS_y`` with ``S_x ~ kappa``,
``S_y ~ -tan(alpha) = -V_cy / |V_cx|``, so one standard deviation of each input moves
each wheel by:

- body ``v_x``, ``v_y`` and yaw rate ``r``: the wheel-centre velocity by
  ``(dV_cx, dV_cy)`` = the input's std turned into the wheel frame (``v_x``:
  ``(cos d, -sin d)``; ``v_y``: ``(sin d, cos d)``; ``r``: the wheel position's lever), so
  ``dF_x = -k_x dV_cx / |V_cx|`` and ``dF_y = -k_y dV_cy / |V_cx|``; one input moves all
  wheels together (the errors add before they are squared);
- a wheel's spin speed ``Omega``: ``dF_x = k_x R_e sigma_Omega / |V_cx|`` of that wheel only.

Taken to the channels by ``C_x``, ``C_y`` (above) this is a column ``d_j`` of channel errors
per input j; the inputs are
independent, so their covariance is ``sum_j d_j d_j^T`` (the first-order propagation
``G Sigma G^T``). For the shipped car at 20 m/s, 0.02 m/s of v_x is ~0.2 m/s^2 of a_x: as
much as the accelerometer's allowance. When the filter estimates the odometry's velocity errors as states (:mod:`.ukf`:
an INS's velocity error is correlated over about a second, so as white noise in R it
would average into a bias of the slips, and of mu), their R terms are left out and the
prediction takes the errors per sigma point instead (:meth:`MeasurementModel.predict`,
the layout's ``vx_error``, ``vy_error`` states): the true wheel-centre velocity is the measured one minus the
error turned into the wheel frame, so, to first order (the errors are ~0.1 % of the
speed), ``kappa += (1 + kappa s) dV_cx / |V_cx|`` (s the sign of V_cx) and
``tan(alpha) -= dV_cy / |V_cx|``, added to the relaxed slips (a bias that changes over a
second passes a 20 ms lag unchanged). On top, the force model's own error: EUCB
identified from a Magic Formula tyre is off by a few per cent of the force, an error
that grows with the force, so ``(force_model_error * z)^2`` per channel, z the measured
value (friction-independent, so it can be computed here).

Calibration states (:data:`.state.CALIBRATION_STATES`, doc/calibration_states.md), each
acting at every sigma point when the layout has it:

- rolling-radius scale ``s`` of an axle: a wheel of true radius ``s R`` where the model
  takes ``R`` has ``kappa' = s (kappa + d) - d`` (``d`` the rolling direction, 1 forward),
  from ``kappa = (Omega R - V_cx) / |V_cx|`` (eq 2): to first order a slip offset ``s - 1``;
- slip-stiffness scales ``c_x``, ``c_y`` of an axle: ``k_x -> c_x k_x``, ``k_y -> c_y k_y``;
- accelerometer biases ``b_x``, ``b_y``: added to the predicted (a_x, a_y), what the
  accelerometer measures beyond the forces;
- steering offset ``d_0``, added to the front road-wheel angles: the front wheel frame
  turns by ``d_0``: to first order ``V_cx' = V_cx + V_cy d_0``, ``V_cy' = V_cy - V_cx d_0``,
  so ``kappa -= (1 + d kappa) tan(alpha) d_0`` and ``tan(alpha) -= d d_0``; and
  ``dC_x/dd = C_y``, ``dC_y/dd = -C_x`` (the matrices above), so the front wheels add
  ``d_0 (F_x C_y - F_y C_x)`` to the channels.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.estimation.force_models import ForceModel, MomentModel
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.state import AXLE_OF_WHEEL, StateLayout
from tire_eucb.kinematics import V_LOW_DEFAULT, theoretical_from_tangent
from tire_eucb.models.brush_tire import BrushCoefficients, BrushTire
from tire_eucb.models.eucb import eucb_model
from tire_eucb.vehicle.forces import aerodynamic_drag
from tire_eucb.vehicle.loads import wheel_loads
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.vehicle.wheels import (
    FRONT_WHEELS,
    N_WHEELS,
    WHEEL_SIDES,
    WheelKinematics,
    steer_angles,
    wheel_kinematics,
)

FloatArray = NDArray[np.float64]


class Channel(IntEnum):
    """Measurement vector indices."""

    AX = 0
    """Longitudinal acceleration [m/s^2]."""
    AY = 1
    """Lateral acceleration [m/s^2]."""
    YAW_ACCELERATION = 2
    """Yaw acceleration [rad/s^2], when measured."""


class StepContext(NamedTuple):
    """Everything of one step that does not depend on friction (shapes (4,) per wheel)."""

    slips: WheelKinematics
    """Wheel velocities and slips."""
    fz: FloatArray
    """Quasi-static loads [N]."""
    kx: FloatArray
    """Longitudinal slip stiffness at the load [N]."""
    ky: FloatArray
    """Cornering stiffness at the load [N/rad]."""
    load_factor_x: FloatArray
    """``mu_x(F_z) / mu_x(F_z0)`` of the tyre [-]."""
    load_factor_y: FloatArray
    """``mu_y(F_z) / mu_y(F_z0)`` of the tyre [-]."""
    fy_offset: FloatArray
    """The tyre's lateral force offset at the load [N]."""
    steer: FloatArray
    """Per-wheel steer angles [rad]."""
    drag: float
    """Aerodynamic force along x [N]."""
    z: FloatArray
    """Measured (a_x, a_y[, yaw acceleration])."""
    velocity_slip: FloatArray | None = None
    """Slip changes per unit velocity error (module docstring), shape (2, 2, 4): [kappa, -tan alpha] x
    [v_x, v_y error] x wheel [1/(m/s)]; None if prepared for forces alone (:meth:`MeasurementModel.prepare`)."""
    noise: FloatArray | None = None
    """Covariance the inputs' noise and the force model's error add to R this step (module
    docstring), shape (len(z), len(z)); None: nothing added."""
    to_channels: FloatArray | None = None
    """``(C_x, C_y)`` (module docstring), shape (2, 4, len(z)): each channel's change per newton
    of each wheel's F_x and F_y in its wheel frame; None if prepared for forces alone."""


class MeasurementModel:
    """Predicted accelerations of a vehicle on four tyres of one kind (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        The vehicle.
    tire : BrushTire
        Its tyres' stiffness, load dependence and offsets; the friction
        coefficients are replaced by the state.
    layout : StateLayout
        Which state each wheel's friction comes from.
    force_model : ForceModel
        The tyre model (default EUCB, eq 28).
    v_low : float
        Low-speed floor of the slips [m/s].
    input_stds : tuple of float
        Standard deviations of the inputs (v_x [m/s], v_y [m/s], yaw rate [rad/s],
        spin speed [rad/s]) propagated into ``StepContext.noise``; default none.
    force_model_error : float
        Relative error of the force model [-] (module docstring); default 0.
    """

    def __init__(
        self,
        vehicle: VehicleParameters,
        tire: BrushTire,
        layout: StateLayout,
        force_model: ForceModel = eucb_model,
        v_low: float = V_LOW_DEFAULT,
        input_stds: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
        force_model_error: float = 0.0,
    ) -> None:
        self.vehicle = vehicle
        self.tire = tire
        self.layout = layout
        self.force_model = force_model
        self.v_low = v_low
        self.input_stds = tuple(float(v) for v in input_stds)
        self._body_input_stds = np.array(self.input_stds[:3])[:, None]  # (v_x, v_y, r), a column
        self.force_model_error = float(force_model_error)
        positions = vehicle.wheel_positions()
        self._px, self._py = positions[:, 0].copy(), positions[:, 1].copy()
        self.radii = np.asarray(vehicle.wheel_radii(), dtype=np.float64)
        """Rolling radius of each wheel [m]."""
        self._calibrating = bool(layout.calibration.any())
        self._front = np.zeros(N_WHEELS)
        self._front[list(FRONT_WHEELS)] = 1.0

    def prepare(self, measurement: VehicleMeasurement, *, for_filter: bool = True) -> StepContext:
        """The friction-independent part of a step (module docstring).

        Parameters
        ----------
        measurement : VehicleMeasurement
            Finite values.
        for_filter : bool
            Also the terms only a filter step uses (``velocity_slip``, ``noise``, ``to_channels``); False
            for forces alone (wheel speeds faster than the filter's rate).

        Returns
        -------
        StepContext
        """
        m, tire = measurement, self.tire
        steer = steer_angles(*m.steer)
        speeds = np.asarray(m.wheel_speeds)
        offsets = tire.alpha_offsets(WHEEL_SIDES)  # mirrored on the side the file does not describe
        slips = wheel_kinematics(self.vehicle, m.vx, m.vy, m.yaw_rate, steer, speeds, self.v_low, offsets)
        fz = wheel_loads(self.vehicle, m.ax, m.ay)
        c = tire.coefficients(fz)
        z = np.array([m.ax, m.ay] + ([m.yaw_acceleration] if m.yaw_acceleration is not None else []))
        velocity_slip = noise = to_channels = None
        if for_filter:
            cos_d, sin_d = np.cos(steer), np.sin(steer)
            inv_speed = 1.0 / np.maximum(np.abs(slips.vcx), self.v_low)
            to_channels = self.to_channels(cos_d, sin_d, len(z))
            velocity_slip = self.velocity_slip(slips, cos_d, sin_d, inv_speed)
            noise = self.input_noise(c.kx, c.ky, cos_d, sin_d, inv_speed, to_channels, z)
        return StepContext(
            slips=slips,
            fz=fz,
            kx=c.kx,
            ky=c.ky,
            load_factor_x=c.mu_x / tire.mu_x,
            load_factor_y=c.mu_y / tire.mu_y,
            fy_offset=tire.fy_shift(fz, WHEEL_SIDES),
            steer=steer,
            drag=float(aerodynamic_drag(self.vehicle, m.vx)),
            z=z,
            velocity_slip=velocity_slip,
            noise=noise,
            to_channels=to_channels,
        )

    def to_channels(self, cos_d: FloatArray, sin_d: FloatArray, n_channels: int) -> FloatArray:
        """``(C_x, C_y)`` of the module docstring at the steer angles d (their cosines and sines, shape (4,)).

        Shape (2, 4, n_channels).
        """
        px, py = self._px, self._py
        mass = self.vehicle.mass
        # the body forces of tire_eucb.vehicle.forces: F_x,b = F_x cos d - F_y sin d, F_y,b = F_x sin d + F_y cos d,
        # M_z = F_y,b p_x - F_x,b p_y
        from_fx = [cos_d / mass, sin_d / mass]
        from_fy = [-sin_d / mass, cos_d / mass]
        if n_channels > Channel.YAW_ACCELERATION:
            inertia = self.vehicle.yaw_inertia
            from_fx.append((sin_d * px - cos_d * py) / inertia)
            from_fy.append((cos_d * px + sin_d * py) / inertia)
        return np.array([from_fx, from_fy]).transpose(0, 2, 1)

    def velocity_slip(
        self, slips: WheelKinematics, cos_d: FloatArray, sin_d: FloatArray, inv_speed: FloatArray
    ) -> FloatArray:
        """Change of (kappa, tan alpha) per unit error of the measured (v_x, v_y) (module docstring), (2, 2, 4).

        ``cos_d``, ``sin_d`` of the steer angles and ``inv_speed = 1 / max(|V_cx|, v_low)``, per wheel.
        """
        sign = 1.0 - 2.0 * slips.reverse  # -1 in reverse, 1 forward
        dk = (1.0 + slips.kappa * sign) * inv_speed
        return np.array([[dk * cos_d, dk * sin_d], [-sin_d * inv_speed, cos_d * inv_speed]])

    def input_noise(
        self,
        kx: FloatArray,
        ky: FloatArray,
        cos_d: FloatArray,
        sin_d: FloatArray,
        inv_speed: FloatArray,
        to_channels: FloatArray,
        z: FloatArray,
    ) -> FloatArray:
        """Covariance of the predicted channels due to the inputs' noise and the model's error (module docstring).

        Parameters
        ----------
        kx, ky : ndarray
            Slip and cornering stiffness at the loads [N], [N/rad], shape (4,).
        cos_d, sin_d : ndarray
            Cosines and sines of the per-wheel steer angles, shape (4,).
        inv_speed : ndarray
            ``1 / max(|V_cx|, v_low)`` per wheel [s/m].
        to_channels : ndarray
            ``(C_x, C_y)`` at these steer angles (:meth:`to_channels`).
        z : ndarray
            The measured channels.

        Returns
        -------
        ndarray
            Shape (len(z), len(z)).
        """
        px, py = self._px, self._py
        # wheel-centre velocity errors (dV_cx, dV_cy) per body input (v_x, v_y, r), rows: per unit, times the std
        dvcx = np.array([cos_d, sin_d, sin_d * px - cos_d * py]) * self._body_input_stds
        dvcy = np.array([-sin_d, cos_d, cos_d * px + sin_d * py]) * self._body_input_stds
        fx = -(kx * inv_speed) * dvcx
        fy = -(ky * inv_speed) * dvcy
        body = fx @ to_channels[0] + fy @ to_channels[1]  # (input, channel)
        spin = kx * self.radii * self.input_stds[3] * inv_speed  # one wheel's F_x error per spin-speed std
        wheels = spin[:, None] * to_channels[0]  # (wheel, channel)
        covariance = body.T @ body + wheels.T @ wheels
        covariance.flat[:: len(z) + 1] += np.square(self.force_model_error * z)  # its diagonal
        typed: FloatArray = covariance
        return typed

    def wheel_forces(self, states: ArrayLike, context: StepContext) -> tuple[FloatArray, FloatArray]:
        """Each wheel's tyre forces in its wheel frame for each friction state.

        Parameters
        ----------
        states : array_like
            States of the layout, shape (..., n_states); the friction states alone (the first block) suffice.
        context : StepContext
            From :meth:`prepare`.

        Returns
        -------
        fx, fy : ndarray
            Shape (..., 4) [N], the lateral offset of the tyre file included.
        """
        x = np.asarray(states, dtype=np.float64)
        slips, kx, ky = self.calibrated(x, context)
        return self._forces(x, context._replace(slips=slips), kx, ky)

    def _forces(
        self, x: FloatArray, context: StepContext, kx: FloatArray, ky: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        c = context
        mu_x, mu_y = self.wheel_friction(x, context)
        fx, fy = self.force_model(c.slips, c.fz, BrushCoefficients.constant(kx, ky, mu_x, mu_y))
        return fx, fy + c.fy_offset

    def _present(self, indices: NDArray[np.intp], x: FloatArray) -> bool:
        """Whether the states ``indices`` are in the layout and in ``x`` (the friction block alone may be given)."""
        return bool(indices.size) and x.shape[-1] > int(indices.max())

    def calibrated(
        self, x: FloatArray, context: StepContext, velocity_errors: bool = False
    ) -> tuple[WheelKinematics, FloatArray, FloatArray]:
        """The slips and stiffnesses of the states ``x`` (module docstring): ``(slips, k_x, k_y)``.

        The calibration states of the layout that ``x`` holds act (radius scales and the steering
        offset on the slips, stiffness scales on k_x, k_y) and, with ``velocity_errors``, the
        odometry's velocity errors; none present: the context's own, unchanged.
        """
        c, layout = context, self.layout
        if not self._calibrating and not (velocity_errors and layout.velocity_errors.size):
            return c.slips, c.kx, c.ky
        kappa, tan_alpha, changed = c.slips.kappa, None, False
        direction = 1.0 - 2.0 * c.slips.reverse  # -1 in reverse, 1 forward
        if self._present(layout.radius_scales, x):
            scale = x[..., layout.radius_scales][..., AXLE_OF_WHEEL]
            kappa = scale * (kappa + direction) - direction
            changed = True
        errors = layout.velocity_errors
        if velocity_errors and errors.size and c.velocity_slip is not None:
            e = x[..., errors]  # (..., 2)
            kappa = kappa + e @ c.velocity_slip[0]
            tan_alpha = np.tan(c.slips.alpha) - e @ c.velocity_slip[1]
            changed = True
        if self._present(layout.steer_offset, x):
            turn = self._front * x[..., layout.steer_offset]  # the front wheels' d_0, (..., 4)
            before = np.tan(c.slips.alpha) if tan_alpha is None else tan_alpha
            kappa = kappa - (1.0 + direction * kappa) * before * turn
            tan_alpha = before - direction * turn
            changed = True
        slips = c.slips
        if changed:
            if tan_alpha is None:
                tan_alpha = np.tan(c.slips.alpha)
            theoretical = theoretical_from_tangent(kappa, tan_alpha, c.slips.reverse)
            slips = c.slips._replace(kappa=kappa, alpha=np.arctan(tan_alpha), sx=theoretical.sx, sy=theoretical.sy)
        kx, ky = c.kx, c.ky
        if self._present(layout.kx_scales, x):
            kx = kx * x[..., layout.kx_scales][..., AXLE_OF_WHEEL]
            ky = ky * x[..., layout.ky_scales][..., AXLE_OF_WHEEL]
        return slips, kx, ky

    def wheel_friction(self, states: ArrayLike, context: StepContext) -> tuple[FloatArray, FloatArray]:
        """Each wheel's friction coefficients ``(mu_x, mu_y)`` for each friction state, shape (..., 4).

        The state's friction at the wheel's load and, for x, in the direction of its slip
        (:meth:`~tire_eucb.models.brush_tire.BrushTire.longitudinal_direction_factor`).
        """
        x = np.asarray(states, dtype=np.float64)
        c = context
        mu_x = x[..., self.layout.wheel_mu_x] * c.load_factor_x * self.tire.longitudinal_direction_factor(c.slips.sx)
        mu_y = x[..., self.layout.wheel_mu_y] * c.load_factor_y
        return mu_x, mu_y

    def wheel_moments(self, states: ArrayLike, context: StepContext, moment: MomentModel, a: float) -> FloatArray:
        """Each wheel's aligning moment [N m] with the friction of :meth:`wheel_friction`, shape (..., 4).

        Parameters
        ----------
        states : array_like
            States of the layout, shape (..., n_states); the friction states alone (the first block) suffice.
        context : StepContext
            From :meth:`prepare`.
        moment : MomentModel
            The force model's aligning moment.
        a : float
            The tyre's half contact length [m].
        """
        c = context
        mu_x, mu_y = self.wheel_friction(states, context)
        return moment(c.slips, c.fz, BrushCoefficients.constant(c.kx, c.ky, mu_x, mu_y), a)

    def predict(self, states: ArrayLike, context: StepContext) -> FloatArray:
        """Predicted measurement for each state.

        Parameters
        ----------
        states : array_like
            States of the layout, shape (..., n_states) (e.g. the sigma points): the friction
            states and, if the layout has them, the errors of the measured (v_x, v_y) [m/s]
            (module docstring; without them the measured velocities are taken as exact).
        context : StepContext
            From :meth:`prepare`.

        Returns
        -------
        ndarray
            Shape (..., len(context.z)): a_x, a_y [m/s^2] and, if measured, the
            yaw acceleration [rad/s^2], in :class:`Channel` order.
        """
        c, layout = context, self.layout
        x = np.asarray(states, dtype=np.float64)
        if c.to_channels is None:
            raise ValueError("a context prepared for forces alone cannot predict the measurement")
        slips, kx, ky = self.calibrated(x, c, velocity_errors=True)
        fx, fy = self._forces(x, c._replace(slips=slips), kx, ky)
        predicted = fx @ c.to_channels[0] + fy @ c.to_channels[1]
        if layout.steer_offset.size:
            turn = self._front * x[..., layout.steer_offset]  # the front wheels' d_0, (..., 4)
            predicted += (fx * turn) @ c.to_channels[1] - (fy * turn) @ c.to_channels[0]
        predicted[..., Channel.AX] += c.drag / self.vehicle.mass
        if layout.accel_biases.size:
            predicted[..., : len(layout.accel_biases)] += x[..., layout.accel_biases]
        typed: FloatArray = predicted
        return typed
