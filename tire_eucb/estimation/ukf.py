"""Online friction estimation: an unscented Kalman filter over the friction coefficients.

State and model
---------------
The filter is three pieces, each in its module: the state layout
(:mod:`.state`: one entry per state, its prior, bounds, process noise and, for a
friction state, its axis, road and wheels), the process model
(:mod:`.process_model`) and the measurement model (:mod:`.measurement_model`).
The state is (mu_x, mu_y), or one pair per axle, random walks
(:attr:`EstimatorSettings.mu_random_walk`) started from a mid-range road
(:data:`.settings.PRIOR_MU`, not the dry tyre file's friction) with correlated
states (:attr:`EstimatorSettings.mu_correlation`). After them, unless
``velocity_correlation`` is 0, two nuisance states: the errors of the measured
v_x and v_y (:data:`.state.VELOCITY_ERRORS`), first-order Gauss-Markov processes of
standard deviations ``vx_std``, ``vy_std`` and correlation time
``velocity_correlation``. They are what an INS's slow velocity
error looks like, and a friction filter that has them explains a force error in
the linear range (where friction cannot) by them, not by mu; ``mu``, ``std``
and the report hold the friction states only (:attr:`FrictionEstimator.velocity_error`). The measurement is the
accelerometer's (a_x, a_y) and, when given, the yaw acceleration, predicted by
:class:`.measurement_model.MeasurementModel` from the measured motion, the
quasi-static loads and the tyre model. The mathematics is filterpy's: the sigma
points of ``MerweScaledSigmaPoints`` (alpha = 1, beta = 2, kappa = 0: the points
at ``sqrt(n)`` standard deviations, all weights non-negative, so the
transformed covariances are positive semi-definite by construction) and its
``unscented_transform``. The filter holds x, P and the sigma points itself and writes
the predict and update out, because it must (1) evaluate the model for all sigma
points in one vectorised call, not one by one, (2) gate the innovation before
committing, and (3) update only the excited states; without the gate and the
excitation rule its prediction and update are filterpy's
``UnscentedKalmanFilter.predict`` and ``update`` (``test/estimation/test_filterpy_equality.py``).

Rules, in the order a step applies them
---------------------------------------
1. **Input hygiene.** A non-finite time or measurement value: the step is
   ignored with the reason and the filter's clock stays, so the next good
   step predicts over the whole gap (as robot_localization does with bad
   messages: never let one poison the state).
2. **Time.** ``t`` earlier than the last step's: a bag looped or a simulator
   restarted; the past estimate belongs to another run, so the filter is
   re-initialised and ``resets`` counted. The first step after (re)start only
   sets the clock.
3. **Predict** over ``dt`` (:mod:`.process_model`): the velocity errors decay
   by ``phi``; the friction block of P grows by ``q^2 dt`` times the
   road's correlation matrix (:attr:`.state.StateLayout.correlation`: a change of road moves
   all states together). Each variance is capped at its prior's (``initial_std^2``:
   knowing nothing is the prior, never worse), and P kept positive definite
   (:mod:`.covariance`). The state is clipped to its bounds (``[mu_min, mu_max]``) after each
   update, and the sigma points are clipped before the model sees them (a
   bounded model: no force from a negative friction).
   The tyre relaxation lags (:mod:`.relaxation`) advance over ``dt`` from the step's
   kinematic slips; the model sees the relaxed ones. The step's R is the settings'
   accelerometer noise plus what the inputs' noise and the force model's error add
   (``StepContext.noise``, :mod:`.measurement_model`).
3a. **Demonstrated friction** (:mod:`.demonstrated_friction`, ``demonstrated_friction_memory`` > 0):
   the measured accelerations over the estimated loads say how much friction the car uses
   (per axle and for the car; the force split conservatively, a noise allowance
   ``demonstrated_friction_margin`` taken off, held over the memory). That is a floor of each
   friction state: a state below it is lifted to it, the sigma points the measurement
   model sees are clipped to it and so is every update; the report's ``lower_bound`` holds
   it and ``regimes`` says ``at_lower_bound`` while a state sits on it. A wrong tyre model
   (stiffness, rolling radius) that pulls friction down cannot take it below what the
   car demonstrably uses.
3b. **Correlated model error** (``model_error_correlation`` > 0): the force model's part of R,
   ``(force_model_error z)^2``, is an error correlated over seconds, not a new draw each
   step; it is inflated by ``(1 + phi) / (1 - phi)``, ``phi = exp(-dt / tau)``, the step's share
   of the effective number of independent samples, so that a hundred steps a second do not
   count as a hundred looks at one error.
3c. **R from the innovations** (:mod:`.innovation_statistics`, ``innovation_window`` > 0): R is
   scaled per channel by covariance matching of the innovations of the steps that do not
   excite friction (where the innovation is the sensors' noise and the model's error, not
   friction's), never below the configured R, at most 100 times it: a vibrating IMU (0.9 m/s^2
   against the configured 0.3) is taken at its size.
4. **Standstill.** Speed below ``standstill_speed``: no update (slips floored,
   steady-state tyre model invalid).
5. **Excitation** (:mod:`.excitation`): the measurement's sensitivity to a state
   below ``excitation_threshold`` is not used (Schmidt's consider update: that
   state's spread stays in S as noise, its column of the statistical
   linearisation ``J`` is zeroed in the gain): in the linear tyre range model
   errors would otherwise push mu around. The observed states are updated with
   ``K = P J_obs^T S^-1``; an unobserved friction state is not moved by the gain but
   follows its road: it is multiplied by the relative change of the observed states
   of the same surface (:attr:`.state.StateLayout.road`; of any surface if none of
   its own is observed) to the power ``w``, and its row and column of P by the same
   factor. One road scales the whole friction ellipse (the similarity method,
   Pacejka 2012 ch. 4, as the simulator's truth does): braking on a wet road that
   reads mu_x from 0.7 to 0.35 halves a mu_y that nothing has read (``w = 1``). ``w`` is
   the share of its prior relative variance the state has left (``P_jj / mu_j^2`` over
   the prior's, at most 1), so a direction read a moment ago keeps what was read: a
   road's anisotropy may differ from the tyre file's. Left to the covariance, the
   unobserved state would follow only as far as P still correlates it with the
   observed one, and the combined-slip updates wear that correlation away (measured in
   ``mu_step``: from the prior's 0.8 to -0.05..-0.37 within one brake pulse), so a
   straight stop on 0.3 left mu_y wherever the last combined step had put it
   (0.05-0.7). The excitation of friction is measured
   against R plus the velocity errors' share ``J_v P_vv J_v^T`` (nuisance, noise to
   friction). No friction state above the threshold: ``frozen``, no update of
   friction; the velocity errors, observable in the linear
   range, still learn from the step (friction rows of the gain zero) if it passes
   the gate.

   *Judged where a low estimate cannot create it* (``excitation_at_prior``): the
   statistical linearisation at a low estimate is steep, its low sigma points saturate
   on any slip, so a state that fell low would read itself as observable and lock there
   (issue 18's root cause 1). With the setting the friction states' excitation is the
   central difference of the model at ``max(x, prior) +- EXCITATION_STEP`` along each
   state (four extra points in the same vectorised model call as the sigma points), and
   a state counts as excited only while the car demonstrably uses at least
   ``OBSERVED_USE`` of that friction (:mod:`.demonstrated_friction`): the measured force,
   which neither a low estimate nor a slip error of the model can create.

   *Held, and the uncertainty regrows*: a state that is not excited keeps its value
   exactly (no gain; rule 3a may lift it) while its variance grows by the random walk
   back to the prior's (``initial_std``, the cap of rule 3): a long unexcited stretch
   ends with the prior's uncertainty around the last reading.
6. **Gate.** Squared Mahalanobis distance of the innovation above the
   chi-square quantile: ``gated``, no update. After ``gate_accept_after``
   gated steps in a row the persisting innovation is a real change (a wet
   patch, not a kerb strike): the covariance re-opens to ``initial_std`` and
   the update is made (``change_accepted``); otherwise a confident filter
   would lock itself out of any friction step.
7. **Update** with the gain ``K = P_xz S^-1`` (rule 5 when a state is unexcited),
   ``P <- P - K P_xz^T - P_xz K^T + K S K^T`` (valid for any gain), then clip
   (to the bounds and rule 3a's floor) and repair.

Each step's report names each friction state's regime (:class:`.report.Regime`: updated,
frozen (held), at_lower_bound, gated, standstill, reset, rejected). Rules 3a-3c and the
excitation at the prior are each a setting (on by default since issue 18, chosen on the
real-car simulator: ``doc/real_car_estimation.md``); off, the filter is the one above, and
the measured effect of each is in ``doc/honest_friction.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, unscented_transform
from numpy.typing import NDArray
from scipy.stats import chi2

from tire_eucb.estimation.covariance import cap_variances, cholesky_lower, repair_covariance, upper_sqrt
from tire_eucb.estimation.demonstrated_friction import DemonstratedFriction
from tire_eucb.estimation.excitation import excitation, sensitivity
from tire_eucb.estimation.force_models import ForceModel
from tire_eucb.estimation.innovation_statistics import InnovationStatistics
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.estimation.measurement_model import Channel, MeasurementModel, StepContext
from tire_eucb.estimation.process_model import ProcessModel
from tire_eucb.estimation.relaxation import RelaxedSlips
from tire_eucb.estimation.report import EstimateReport, Regime
from tire_eucb.estimation.rolling_radius import (
    SETTLED_STD,
    CruiseSlip,
    free_rolling,
    radius_measurement,
    radius_update,
)
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.slip_excitation import stiffness_excited
from tire_eucb.estimation.state import VELOCITY_ERRORS, road_change, state_layout
from tire_eucb.models.brush_tire import BrushTire
from tire_eucb.models.eucb import eucb_model
from tire_eucb.vehicle.parameters import VehicleParameters

FloatArray = NDArray[np.float64]

SIGMA_ALPHA = 1.0
"""Merwe's alpha: sigma points at sqrt(n + lambda) = sqrt(n) standard deviations, spanning the slip curve's bend."""
SIGMA_BETA = 2.0
"""Merwe's beta: optimal for a Gaussian prior."""
SIGMA_KAPPA = 0.0
"""Merwe's kappa: with alpha = 1, lambda = 0 and the centre point's mean weight is 0, no weight negative."""


CAP_TOLERANCE = 1e-9
"""Relative excess of a variance over its cap that is let pass: rounding of the velocity
errors' ``phi^2 P + (1 - phi^2) cap`` at the cap, not growth."""

MEASURED_CHANNELS = (len(Channel) - 1, len(Channel))
"""Sizes of the measurement vector: (a_x, a_y) and (a_x, a_y, yaw acceleration)."""

EXCITATION_STEP = 0.1
"""Half-width of the central difference that judges the excitation at ``max(estimate, prior)``
(``excitation_at_prior``, rule 5) [-]: a local slope (mu 0.6-0.8 about the prior 0.7), so that
no evaluated point sits in the saturated range a tyre used at 0.1-0.3 of its grip reaches only at
mu 0.1-0.3."""

OBSERVED_USE = 0.15
"""Share of ``max(estimate, prior)`` the car must demonstrably use (:mod:`.demonstrated_friction`) for a
friction state to count as excited (``excitation_at_prior``, rule 5) [-]: a brush tyre's force starts to
depend on its friction at about a fifth to a third of it (:mod:`.excitation`); the demonstrated
utilisation, the allowance for noise taken off, is the measured force, which no estimate and no
error of the tyre model's slip (a wrong rolling radius: 1 % of slip reads as 0.3 of the grip) can
create."""

NOMINAL_STEP = 0.01
"""Step assumed for the correlated model error's inflation before a step's dt is known [s] (100 Hz)."""


class _Innovation(NamedTuple):
    """The unscented transform of one measurement."""

    y: FloatArray
    """Innovation, measured minus predicted."""
    covariance: FloatArray
    """Its covariance S."""
    covariance_inv: FloatArray
    """``S^-1``."""
    pxz: FloatArray
    """Cross covariance of state and measurement."""
    jacobian: FloatArray
    """Statistical linearisation ``J = P_zx P^-1`` (:mod:`.excitation`)."""
    excitation: FloatArray
    """Per state (:mod:`.excitation`)."""
    d2: float
    """Squared Mahalanobis distance of ``y``."""
    noise: FloatArray
    """The R in S (scaled by the innovation statistics, rule 3c)."""
    configured_noise: FloatArray
    """The step's R before that scale."""


class FrictionEstimator:
    """Tyre-road friction from the vehicle's motion, step by step (module docstring).

    Parameters
    ----------
    vehicle : VehicleParameters
        The vehicle.
    tire : BrushTire
        Its tyres (all four alike); their friction is what is estimated.
    settings : EstimatorSettings, optional
        Tuning; default :class:`EstimatorSettings()`.
    force_model : ForceModel, optional
        Tyre model of the measurement function; default EUCB (eq 28).
    calibration_prior : mapping, optional
        Learned (value, std) of calibration states by name, their prior instead of the settings'
        (:mod:`.calibration_file`); default none.

    Attributes
    ----------
    layout : StateLayout
        The states (:mod:`.state`).
    process : ProcessModel
        Their motion over time (:mod:`.process_model`).
    model : MeasurementModel
        The measurement function (:mod:`.measurement_model`).
    points : MerweScaledSigmaPoints
        Filterpy's sigma points and their weights ``Wm``, ``Wc``.
    x, P : ndarray
        State and covariance, shapes (n,) and (n, n).
    sigmas : ndarray
        Sigma points drawn about x from P, shape (2n + 1, n).
    """

    def __init__(
        self,
        vehicle: VehicleParameters,
        tire: BrushTire,
        settings: EstimatorSettings | None = None,
        force_model: ForceModel = eucb_model,
        calibration_prior: Mapping[str, tuple[float, float]] | None = None,
    ) -> None:
        self.settings = settings = settings or EstimatorSettings()
        self.layout = layout = state_layout(settings, calibration_prior)
        self.process = ProcessModel(layout)
        self.model = MeasurementModel(
            vehicle, tire, layout, force_model, settings.v_low, settings.input_stds(), settings.force_model_error
        )
        self._relaxed = RelaxedSlips(settings.relaxation_longitudinal, settings.relaxation_lateral)
        n, self._n_mu = layout.size, layout.n_friction
        self._mu_x_states = tuple(layout.mu_x_states.tolist())  # the report's mu_x: the least of them
        self._mu_y_states = tuple(layout.mu_y_states.tolist())
        self._velocity_errors = layout.velocity_errors
        self._nuisance = n > self._n_mu  # states after the friction ones
        self._calibration = layout.calibration  # the calibration states among them (rule 5)
        self._arms = np.abs(vehicle.wheel_positions()[:, 0])
        self._stiffness_observable = np.ones(n, dtype=bool)
        self._lower, self._upper = layout.lower, layout.upper
        self._caps = layout.variance
        self._cap_limits = self._caps * (1.0 + CAP_TOLERANCE)
        self._prior_relative_variance = self._caps[: self._n_mu] / layout.prior[: self._n_mu] ** 2  # rule 5's w
        self.points = MerweScaledSigmaPoints(n, SIGMA_ALPHA, SIGMA_BETA, SIGMA_KAPPA, sqrt_method=upper_sqrt)
        self._sigma_scale = SIGMA_ALPHA**2 * (n + SIGMA_KAPPA)  # lambda + n of filterpy's sigma_points
        self._gates = {dim: float(chi2.ppf(settings.gate_probability, dim)) for dim in MEASURED_CHANNELS}
        self._noise = {dim: settings.measurement_covariance(dim > min(MEASURED_CHANNELS)) for dim in MEASURED_CHANNELS}
        memory, margin = settings.demonstrated_friction_memory, settings.demonstrated_friction_margin
        self._bounded = memory > 0.0  # rule 3a
        demonstrated = self._bounded or settings.excitation_at_prior
        self._demonstrated = DemonstratedFriction(vehicle, tire, layout, memory, margin) if demonstrated else None
        self._statistics = InnovationStatistics(settings.innovation_window) if settings.innovation_window else None
        self._reference = layout.prior[: self._n_mu] if settings.excitation_at_prior else None  # rule 5's
        self.resets = 0
        self.cruise_slip = CruiseSlip()
        """The free-rolling slip from the file's radius (:mod:`.rolling_radius`): a wrong radius's diagnostic."""
        self._initialise()

    def _initialise(self) -> None:
        self.x = self.layout.prior.copy()
        self._draw_sigma_points(self.layout.covariance.copy())
        self._t: float | None = None
        self._gated_in_a_row = 0
        self._relaxed.reset()
        self._floor = self._lower.copy()  # the bounds with the demonstrated friction's (rule 3a)
        self._used = np.zeros(self._n_mu)  # the demonstrated utilisation of this step (rule 5)
        self._last_dt = NOMINAL_STEP
        if self._demonstrated is not None:
            self._demonstrated.reset()
        if self._statistics is not None:
            self._statistics.reset()
        self.cruise_slip.reset()

    @property
    def mu(self) -> FloatArray:
        """Current friction estimate per state [-]."""
        return self.x[: self._n_mu].copy()

    @property
    def std(self) -> FloatArray:
        """Current standard deviation per state [-]."""
        return np.sqrt(self.P.diagonal()[: self._n_mu])

    def calibration(self) -> dict[str, tuple[float, float]]:
        """The calibration states' estimate, (value, std) by name (:mod:`.calibration_file`); empty without them."""
        idx = np.flatnonzero(self.layout.calibration)
        std = np.sqrt(self.P.diagonal())
        return {self.layout.names[i]: (float(self.x[i]), float(std[i])) for i in idx}

    @property
    def velocity_error(self) -> FloatArray:
        """Estimated error of the measured (v_x, v_y) [m/s]; zeros when they are not states."""
        if not self._velocity_errors.size:
            return np.zeros(len(VELOCITY_ERRORS))
        return self.x[self._velocity_errors]

    def step(self, t: float, measurement: VehicleMeasurement, context: StepContext | None = None) -> EstimateReport:
        """Process one measurement (the rules in the module docstring).

        Parameters
        ----------
        t : float
            Time of the measurement [s].
        measurement : VehicleMeasurement
            The vehicle's motion and accelerations at ``t``.
        context : StepContext, optional
            ``self.model.prepare(measurement)`` if the caller has it already (finite
            measurement), saving its cost.

        Returns
        -------
        EstimateReport
            The estimate after this step and what the step did.
        """
        bad = measurement.non_finite_field()
        if not math.isfinite(t):
            return self._report(t, rejected_input=f"non-finite time {t!r}")
        if bad is not None:
            return self._report(t, rejected_input=f"non-finite measurement field {bad!r}")
        reset = self._t is not None and t < self._t
        if reset:
            self.resets += 1
            self._initialise()
        dt = 0.0 if self._t is None else t - self._t
        self._predict(dt)
        self._t = t
        if context is None:
            context = self.model.prepare(measurement)
        kinematic = context
        context = context._replace(slips=self._relaxed.step(context.slips, dt))
        if self._demonstrated is not None:
            demonstrated = self._demonstrated.step(dt, context)
            self._used = demonstrated.used
            if self._bounded:
                self._lift(demonstrated.bound)
        if dt > 0.0:
            self._last_dt = dt
        if math.hypot(measurement.vx, measurement.vy) < self.settings.standstill_speed:
            return self._report(t, reset=reset, standstill=True)
        if free_rolling(measurement):
            self.cruise_slip.add(kinematic.slips.kappa, dt)
            if self.layout.radius_scales.size:
                self._free_rolling_update(measurement, kinematic)
        if self.layout.kx_scales.size:
            calibrated = context._replace(slips=self.model.calibrated(self.x, context)[0])
            self._stiffness_observable = stiffness_excited(
                self.layout, calibrated, self.settings, self.model.radii, self._arms
            )
        innovation = self._innovation(context, dt)
        if innovation is None:
            return self._report(t, reset=reset, rejected_input="measurement model gave a non-finite prediction")
        observed = self._observed(innovation)
        if not observed[: self._n_mu].any():
            if self._statistics is not None:  # R is matched where friction does not act (rule 3c)
                i = innovation
                self._statistics.add(dt, i.y, i.covariance, i.noise, i.configured_noise)
            if self._nuisance and innovation.d2 <= self._gates[len(context.z)]:
                self._update(innovation, observed, friction=False)
            return self._report(t, reset=reset, frozen=True, innovation=innovation, observed=observed)
        change = False
        if innovation.d2 > self._gates[len(context.z)]:
            self._gated_in_a_row += 1
            if self._gated_in_a_row < self.settings.gate_accept_after:
                return self._report(t, reset=reset, gated=True, innovation=innovation, observed=observed)
            change = True
            self._draw_sigma_points(self._reopened())
            reopened = self._innovation(context, 0.0)
            if reopened is not None:
                innovation = reopened
            observed = self._observed(innovation)
        self._gated_in_a_row = 0
        self._update(innovation, observed)
        return self._report(
            t, reset=reset, updated=True, change_accepted=change, innovation=innovation, observed=observed
        )

    def _predict(self, dt: float) -> None:
        """The process model over ``dt`` (:meth:`.process_model.ProcessModel.predict`), P capped, sigma points redrawn.

        Filterpy 2.0's ``UnscentedKalmanFilter.predict`` transforms the sigma points and then
        redraws them from the predicted covariance; the process model is linear, so its
        transform is done in closed form.
        """
        self.x, p = self.process.predict(self.x, self.P, dt)
        if (p.diagonal() > self._cap_limits).any():
            p = cap_variances(p, self._caps)
        self._draw_sigma_points(p)

    def _reopened(self) -> FloatArray:
        """P re-opened for a change of friction (rule 6): the friction block at its prior, uncorrelated with the rest.

        The calibration states keep what they learned: a new road is not a new car.
        """
        if not self._calibration.any():
            return self.layout.covariance.copy()
        n_mu = self._n_mu
        p = self.P.copy()
        p[:n_mu, :] = 0.0
        p[:, :n_mu] = 0.0
        p[:n_mu, :n_mu] = self.layout.covariance[:n_mu, :n_mu]
        return p

    def _free_rolling_update(self, measurement: VehicleMeasurement, context: StepContext) -> None:
        """The kinematic measurement of the radius scales (:mod:`.rolling_radius`), sigma points redrawn."""
        layout = self.layout
        kx_scale = self.x[layout.kx_scales] if layout.kx_scales.size else np.ones(2)
        bias = float(self.x[layout.accel_biases[0]]) if layout.accel_biases.size else 0.0
        z = radius_measurement(
            measurement, context, self.model.vehicle.mass, kx_scale, self.model.input_stds, self.model.radii, bias
        )
        self.x, p = radius_update(self.x, self.P, layout, z)
        self._draw_sigma_points(repair_covariance(p))

    def _draw_sigma_points(self, p: FloatArray) -> None:
        """Set P (repaired if it is not positive definite) and draw the sigma points about x from it.

        The points of filterpy's ``MerweScaledSigmaPoints.sigma_points(x, P)``, in one
        expression instead of its loop over the states: the mean, then the mean plus and
        minus each row of the upper factor ``U`` of ``(lambda + n) P`` (``U^T U``). The
        Cholesky factorisation is also the test of positive definiteness, so a P that
        fails it is repaired (:func:`.covariance.repair_covariance`) and factored again.
        """
        factor = cholesky_lower(self._sigma_scale * p)
        if factor is None:
            p = repair_covariance(p)
            factor = np.asarray(np.linalg.cholesky(self._sigma_scale * p), dtype=np.float64)
        u = factor.T
        self.P = p
        x = self.x
        self.sigmas = np.concatenate((x[None], x + u, x - u))

    def _lift(self, bound: FloatArray) -> None:
        """Rule 3a: the friction states' floor is the demonstrated friction; a state below it is lifted."""
        n_mu = self._n_mu
        self._floor[:n_mu] = np.maximum(self._lower[:n_mu], bound)
        if (self.x[:n_mu] < self._floor[:n_mu]).any():
            self.x = np.maximum(self.x, self._floor)
            self._draw_sigma_points(self.P)

    def _innovation(self, context: StepContext, dt: float) -> _Innovation | None:
        sigmas, n_mu, points = self.sigmas, self._n_mu, self.points
        reference = self._reference
        evaluated = sigmas if reference is None else np.concatenate((sigmas, self._reference_points(reference)))
        evaluated = np.minimum(np.maximum(evaluated, self._floor), self._upper)
        predicted = self.model.predict(evaluated, context)
        if not np.isfinite(predicted).all():
            return None
        predicted, at_reference = predicted[: len(sigmas)], predicted[len(sigmas) :]
        configured = self._noise[len(context.z)]
        if context.noise is not None:
            configured = configured + context.noise
        if self.settings.model_error_correlation > 0.0:
            configured = configured + np.diag(self._correlated_model_error(context.z))
        r = configured
        if self._statistics is not None:
            d = np.sqrt(self._statistics.scale(len(context.z)))
            r = configured * (d[:, None] * d)
        noise = r
        zp, covariance = unscented_transform(predicted, points.Wm, points.Wc, r)
        pxz = (points.Wc[:, None] * (sigmas - self.x)).T @ (predicted - zp)
        y = context.z - zp
        covariance_inv = np.linalg.inv(covariance)
        d2 = float(y @ covariance_inv @ y)
        jacobian = sensitivity(pxz, self.P)
        if self._nuisance:
            # for the observability of friction the nuisance states are noise: add their share
            jn = jacobian[:, n_mu:]
            r = r + jn @ self.P[n_mu:, n_mu:] @ jn.T
        excited = excitation(jacobian, r)
        if reference is not None:
            slope = self._reference_sensitivity(evaluated[len(sigmas) :], at_reference)
            used = self._used >= OBSERVED_USE * np.maximum(self.x[:n_mu], reference)
            excited[:n_mu] = excitation(slope, r) * used
        return _Innovation(y, covariance, covariance_inv, pxz, jacobian, excited, d2, noise, configured)

    def _reference_points(self, reference: FloatArray) -> FloatArray:
        """Rule 5's points: ``max(x, reference) +- EXCITATION_STEP`` along each friction state, shape (2 n_mu, n)."""
        n_mu = self._n_mu
        centre = self.x.copy()
        centre[:n_mu] = np.maximum(centre[:n_mu], reference)
        step = EXCITATION_STEP * np.eye(self.layout.size)[:n_mu]
        return np.concatenate((centre + step, centre - step))

    def _reference_sensitivity(self, points: FloatArray, predicted: FloatArray) -> FloatArray:
        """Central differences of the model at :meth:`_reference_points` (as clipped), shape (channels, n_mu)."""
        n_mu = self._n_mu
        span = (points[:n_mu] - points[n_mu:]).diagonal()
        slope: FloatArray = ((predicted[:n_mu] - predicted[n_mu:]) / span[:, None]).T
        return slope

    def _correlated_model_error(self, z: FloatArray) -> FloatArray:
        """The force model's variance per channel times ``(1 + phi) / (1 - phi) - 1`` (``model_error_correlation``).

        R already holds it once (:mod:`.measurement_model`); the rest is its inflation for an
        error correlated over ``tau``: the effective number of independent samples.
        """
        phi = math.exp(-self._last_dt / self.settings.model_error_correlation)
        inflation = (1.0 + phi) / (1.0 - phi) - 1.0
        extra: FloatArray = inflation * np.square(self.settings.force_model_error * z)
        return extra

    def _observed(self, innovation: _Innovation) -> NDArray[np.bool_]:
        """Rule 5 per state: friction by excitation, velocity errors always, calibration while friction is not.

        The velocity errors act in the linear range, where the tyre model is at its best and
        a force error is theirs to explain, not friction's. The calibration states
        (doc/calibration_states.md) are slow: learned in the linear range, where friction
        cannot explain the force, and frozen (considered: their spread stays in S, their gain
        is zero) where it can, so that the two never trade a force error between them.
        """
        observed = innovation.excitation >= self.settings.excitation_threshold
        observed[self._n_mu :] = True
        radius = self.layout.radius_scales
        if radius.size and (self.P.diagonal()[radius] > SETTLED_STD**2).any():
            observed[: self._n_mu] = False  # an unknown slip offset is a force error friction must not take
        if self.settings.calibration_hold and observed[: self._n_mu].any():
            observed[self._calibration] = False
        return observed & self._stiffness_observable  # the stiffness scales only with enough slip

    def _update(self, innovation: _Innovation, observed: NDArray[np.bool_], friction: bool = True) -> None:
        pxz, p_prior, x_prior = innovation.pxz, self.P, self.x
        lower, upper = self._floor, self._upper
        if observed.all():
            gain = pxz @ innovation.covariance_inv
        else:
            # The measurement's direct dependence on the unobserved states is dropped (their
            # columns of J = P_zx P^-1), the rest kept: the observed states (and the velocity
            # errors) are updated as if the unobserved ones were known, S keeps their spread as
            # noise; the unobserved friction states then follow their road (rule 5), never their
            # own weak, model-error dominated sensitivity.
            jacobian = innovation.jacobian * observed  # the unobserved columns zeroed
            gain = (p_prior @ jacobian.T) @ innovation.covariance_inv
        n_mu = self._n_mu
        unobserved = np.flatnonzero(~observed[:n_mu])
        if not friction:
            gain[:n_mu] = 0.0  # frozen: only the nuisance states learn from this step
        else:
            gain[unobserved] = 0.0  # they follow the observed ones instead (rule 5)
        gain[self._calibration & ~observed] = 0.0  # held: friction observed, or too little slip (rule 5)
        p = p_prior - gain @ pxz.T - pxz @ gain.T + gain @ innovation.covariance @ gain.T
        x = np.minimum(np.maximum(x_prior + gain @ innovation.y, lower), upper)
        if friction and unobserved.size:
            scale = np.ones(len(x))
            scale[unobserved] = self._road_scale(x_prior[:n_mu], x[:n_mu], observed[:n_mu], unobserved)
            x[unobserved] = np.minimum(np.maximum(x_prior[unobserved] * scale[unobserved], lower[unobserved]),
                                       upper[unobserved])  # fmt: skip
            p = p * (scale[:, None] * scale)
        self.x = x
        self.P = repair_covariance(p)

    def _road_scale(
        self, before: FloatArray, after: FloatArray, observed: NDArray[np.bool_], unobserved: NDArray[np.intp]
    ) -> FloatArray:
        """Factor of each unobserved friction state: its road's relative change to the power w (rule 5).

        ``w`` is the share of its prior relative variance the state has left,
        ``(P_jj / mu_j^2) / (P0_jj / mu0_j^2)``, capped at 1.
        """
        relative_variance = self.P.diagonal()[unobserved] / before[unobserved] ** 2
        weight = np.minimum(1.0, relative_variance / self._prior_relative_variance[unobserved])
        return np.exp(weight * road_change(self.layout, before, after, observed)[unobserved])

    def _regime(self, value: float, bound: float, i: int, updated: bool) -> Regime:
        """Friction state ``i``'s regime in a step that tried an update (:class:`.report.Regime`)."""
        if bound > 0.0 and value <= self._floor[i] * (1.0 + CAP_TOLERANCE):
            return Regime.AT_LOWER_BOUND
        return Regime.UPDATED if updated else Regime.FROZEN

    def _report(
        self,
        t: float,
        *,
        reset: bool = False,
        updated: bool = False,
        frozen: bool = False,
        gated: bool = False,
        change_accepted: bool = False,
        standstill: bool = False,
        rejected_input: str | None = None,
        innovation: _Innovation | None = None,
        observed: NDArray[np.bool_] | None = None,
    ) -> EstimateReport:
        n = self._n_mu
        mu = self.mu
        values = mu.tolist()
        seen = np.zeros(n, dtype=bool) if observed is None else observed[:n]
        bound = self._floor[:n] - self._lower[:n]  # the demonstrated friction above mu_min, 0 where it is not
        lower_bound = np.where(bound > 0.0, self._floor[:n], 0.0)
        whole_step = {Regime.REJECTED: rejected_input is not None, Regime.RESET: reset,
                      Regime.STANDSTILL: standstill, Regime.GATED: gated}  # fmt: skip
        step = next((regime for regime, applies in whole_step.items() if applies), None)
        if step is not None:
            regimes = (step,) * n
        else:
            regimes = tuple(self._regime(values[i], float(bound[i]), i, updated and bool(seen[i])) for i in range(n))
        return EstimateReport(
            t=t,
            state_names=self.layout.friction_names,
            mu_x_states=self._mu_x_states,
            mu_y_states=self._mu_y_states,
            mu=mu,
            std=self.std,
            mu_x=min(values[i] for i in self._mu_x_states),
            mu_y=min(values[i] for i in self._mu_y_states),
            excitation=np.zeros(n) if innovation is None else innovation.excitation[:n],
            observed=seen,
            updated=updated,
            frozen=frozen,
            gated=gated,
            change_accepted=change_accepted,
            standstill=standstill,
            reset=reset,
            rejected_input=rejected_input,
            innovation=np.empty(0) if innovation is None else innovation.y,
            mahalanobis=math.nan if innovation is None else math.sqrt(innovation.d2),
            resets=self.resets,
            lower_bound=lower_bound,
            regimes=regimes,
        )
