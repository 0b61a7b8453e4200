"""Tuning of the friction estimator: a frozen, validated :class:`EstimatorSettings`.

A setting declared with :func:`setting` is also a node parameter, ``estimator.<name>``
(:func:`node_parameters`, read by :mod:`tire_eucb.pipeline.parameters`), with a one-line
description and the range the node accepts; ``config/params.yaml`` documents it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tire_eucb.errors import EstimatorSettingsError
from tire_eucb.kinematics import V_LOW_DEFAULT
from tire_eucb.number_check import require_number

FloatArray = NDArray[np.float64]

_NODE_PARAMETER = "node_parameter"
"""Key of a field's metadata that makes it a node parameter (:func:`setting`)."""

PRIOR_MU = 0.7
"""Friction the filter starts from when ``initial_mu`` is None [-]: the middle of the roads it must
tell apart (wet 0.4-0.6, dry 0.9-1.2), see :attr:`EstimatorSettings.initial_mu`."""


CALIBRATION_FLAGS = ("calibrate_radius", "calibrate_stiffness", "calibrate_accel_bias", "calibrate_steer_offset")
"""The settings that switch calibration states on (doc/calibration_states.md)."""


@dataclass(frozen=True)
class NodeParameter:
    """A setting as the node declares it, ``estimator.<name>``."""

    name: str
    """The setting's name."""
    default: float | int | bool
    """The parameter's default; its type is the parameter's type."""
    description: str
    """One line for the parameter's descriptor."""
    minimum: float | None = None
    """Smallest value the node accepts, inclusive (numbers)."""
    maximum: float | None = None
    """Largest value the node accepts, inclusive (numbers)."""
    none_value: float | None = None
    """The parameter value that stands for the setting's None (:func:`setting`'s ``node_default``)."""


def setting(
    default: float | bool | None,
    description: str,
    minimum: float | None = None,
    maximum: float | None = None,
    *,
    node_default: float | None = None,
) -> Any:
    """A field of :class:`EstimatorSettings` that is also a node parameter (module docstring).

    ``node_default`` is the parameter's value that stands for a default of None (a ROS
    parameter cannot be None).
    """
    return field(default=default, metadata={_NODE_PARAMETER: (description, minimum, maximum, node_default)})


@dataclass(frozen=True)
class EstimatorSettings:
    """Noise levels, bounds and rules of the friction estimator.

    Raises
    ------
    EstimatorSettingsError
        On a value out of range; the one-line message names the setting.
    """

    mu_random_walk: float = setting(0.1, "process noise of each friction state [1/sqrt(s)]", 1e-6, 10.0)
    """Process noise of each friction state, random walk [1/sqrt(s)].

    Friction steps (dry to wet, asphalt to ice) happen within a wheelbase, far
    faster than any random walk can follow without being noisy, so steps are left
    to the gate's change rule (``gate_accept_after``); the random walk covers slow
    drift (tyre warm-up, drying) and small steps that pass the gate. 0.1 lets the
    state move by 0.1 (one standard deviation) within 1 s, so with moderate
    excitation a step is followed within about a second; without excitation the
    filter is frozen and nothing moves however long the cruise.
    """
    ax_std: float = setting(0.3, "noise of the longitudinal acceleration [m/s^2]", 1e-4, 20.0)
    """Noise of the longitudinal acceleration [m/s^2].

    An automotive IMU is good to ~0.05 m/s^2; the rest is model error: the
    tyre stiffnesses (10 % of a force of 0.3 g is 0.3 m/s^2), rolling
    resistance, drag and road grade, which the quasi-static model does not know.
    """
    ay_std: float = setting(0.3, "noise of the lateral acceleration [m/s^2]", 1e-4, 20.0)
    """Noise of the lateral acceleration [m/s^2]: as ``ax_std``, with bank angle and body roll for grade."""
    yaw_acceleration_std: float = 0.5
    """Noise of the yaw acceleration [rad/s^2]: a differentiated gyro (0.005 rad/s at 100 Hz) after
    filtering, plus 10 % uncertainty of the yaw inertia."""
    mu_min: float = setting(0.05, "lower bound of the friction estimate [-]", 0.01, 1.0)
    """Lower bound of the friction states [-]: polished wet ice is about 0.05."""
    mu_max: float = setting(1.5, "upper bound of the friction estimate [-]", 0.1, 3.0)
    """Upper bound of the friction states [-]: road tyres on dry asphalt stay below about 1.3."""
    initial_mu: float | None = setting(
        None, "initial friction [-]; 0: the mid-range prior 0.7", 0.0, 3.0, node_default=0.0
    )
    """Initial friction of every state [-]; None takes :data:`PRIOR_MU`, a mid-range road.

    Not the tyre file's mu_x, mu_y: those are the dry test road's (1.1-1.2), the top of
    the range, and a filter started there on a wet road (0.4) sees, around its estimate,
    a tyre far below its limit whose force hardly depends on mu: the sensitivity the
    update needs is smallest exactly where the error is largest. From the middle every
    road of the range is within about 1.5 standard deviations (``initial_std``)."""
    initial_std: float = setting(0.3, "initial standard deviation of the friction, also its cap [-]", 1e-3, 3.0)
    """Initial standard deviation of each state [-], also the cap it may grow back to while frozen:
    0.3 around :data:`PRIOR_MU` puts wet (0.4) and dry (1.0) asphalt at one standard deviation and
    the ends of the range (0.2, 1.2) within 1.7; the sigma points (at sqrt(n) standard deviations)
    reach 0.28 and 1.12. Wider (0.35 tried) lets the frozen cap's sigma points reach further into
    the saturated range and the estimate moved by 0.049 in one 60 s cruise."""
    mu_correlation: float = setting(0.8, "correlation of the friction states (one road scales both) [-]", 0.0, 0.99)
    """Correlation of the friction states in the initial covariance and the process noise [-].

    One road under one tyre scales the whole friction ellipse: wet asphalt lowers mu_x and
    mu_y together (the similarity method, :mod:`tire_eucb.simulation.truth_tire`), and the
    front and rear tyres run on the same surface most of the time. The anisotropy of a tyre
    (mu_x / mu_y) is a property of the tyre, nearly constant, so the two are strongly but
    not fully correlated: 0.8 leaves a standard deviation of 0.6 sigma for the difference.
    It shapes the joint update when both directions are observed; a direction that is not
    observed follows the observed one's relative change instead (:mod:`.ukf`, rule 5)."""
    gate_probability: float = setting(0.999, "chi-square probability of the outlier gate [-]", 0.5, 0.999999)
    """Probability of the chi-square quantile of the Mahalanobis gate [-]: one step in a thousand of a
    consistent filter is rejected (0.1 s in 100 s at 100 Hz); the quantile's degrees of freedom are
    the number of measured channels."""
    gate_accept_after: int = setting(10, "gated steps in a row taken as a real change of friction", 1, 10000)
    """Consecutive gated steps after which the measurement is taken as a real change [-]: 10 steps are
    0.1 s at 100 Hz, longer than a kerb strike or pothole (< 50 ms), far shorter than a wet patch.
    The filter then re-opens its covariance to ``initial_std`` and follows."""
    excitation_threshold: float = setting(1.0, "noise-normalised sensitivity below which mu is frozen", 0.0, 1000.0)
    """Sensitivity below which a state is frozen [1 per unit mu]: the predicted accelerations, in units
    of their noise, must change by at least this much for a unit change of mu
    (:mod:`tire_eucb.estimation.excitation`). With the default noise, a tyre utilised at about a third of its
    friction; below that the slip curve is linear and does not depend on mu."""
    vx_std: float = setting(0.02, "noise of the odometry's v_x [m/s]", 0.0, 5.0)
    """Noise of the measured longitudinal velocity [m/s], propagated into R
    (:mod:`.measurement_model`): a GNSS-aided INS of the RT3000 class (0.05 km/h RMS)."""
    vy_std: float = setting(0.02, "noise of the odometry's v_y [m/s]", 0.0, 5.0)
    """Noise of the measured lateral velocity [m/s], propagated into R: as ``vx_std``
    (0.15 deg of body slip at 50 km/h)."""
    velocity_correlation: float = setting(
        1.0, "correlation time of the odometry's velocity error [s]; 0: white noise", 0.0, 100.0
    )
    """Correlation time of the odometry's velocity error [s]; above 0 the errors of v_x and v_y are
    filter states (first-order Gauss-Markov of standard deviations ``vx_std``, ``vy_std``,
    :mod:`.ukf`), 0 takes them as white noise in R.

    An INS integrates its accelerometers between GNSS fixes, so its velocity error is mostly
    correlated over about a second (Groves 2013, ch. 14). As white noise the filter would
    average it away over 100 steps, but it does not average: 0.02 m/s of v_y at 20 m/s is
    1 mrad of every slip angle for a second, 3-5 % of the lateral force in a lane change,
    which a filter without the state reads as a friction error of 0.1-0.2. As a state it is
    told apart from friction by where it acts: in the linear range it changes the force,
    friction does not."""
    yaw_rate_std: float = setting(0.002, "noise of the gyro's yaw rate [rad/s]", 0.0, 1.0)
    """Noise of the yaw rate [rad/s], propagated into R: an automotive gyro."""
    wheel_speed_std: float = setting(0.15, "noise of each wheel's spin speed [rad/s]", 0.0, 10.0)
    """Noise of each wheel's spin speed [rad/s], propagated into R: an ABS sensor's tooth period
    jitter (0.05 rad/s, ~0.2 % at 25 rad/s) is not what a car's CAN bus delivers, which adds its
    quantisation (1/32 km/h), stamp jitter and the wheel's own vibration: 2-3 times that (issue 18's
    measurement on a real car). 0.15 measured best on the real-car simulator (doc/real_car_estimation.md)."""
    force_model_error: float = setting(0.05, "relative error of the tyre model's force [-]", 0.0, 1.0)
    """Relative error of the force model [-], added to R as ``(force_model_error * z)^2`` per
    channel: EUCB identified from a Magic Formula tyre differs from it by up to ~5 % of the
    force below the peak (:mod:`tire_eucb.simulation.estimator_files`), an error that grows
    with the force, not a constant one."""
    relaxation_longitudinal: float = setting(0.15, "longitudinal relaxation length [m]; 0: no lag", 0.0, 5.0)
    """Longitudinal relaxation length of the tyres [m] (:mod:`.relaxation`): 0.1-0.2 m for car
    tyres (Pacejka 2012 section 7.2); 0 turns the lag off."""
    relaxation_lateral: float = setting(0.4, "lateral relaxation length [m]; 0: no lag", 0.0, 5.0)
    """Lateral relaxation length of the tyres [m] (:mod:`.relaxation`): about the contact length
    plus half the radius, 0.3-0.6 m; 0 turns the lag off."""
    standstill_speed: float = setting(1.0, "speed below which the filter does not update [m/s]", 0.0, 20.0)
    """Speed below which no update is made [m/s]: below ~1 m/s the slips are floored (``v_low``) and
    the tyres' relaxation length (~0.5 m) makes the steady-state slip model invalid."""
    v_low: float = V_LOW_DEFAULT
    """Low-speed floor of the slip divisors [m/s] (:mod:`tire_eucb.kinematics`)."""
    per_axle: bool = setting(False, "one (mu_x, mu_y) pair per axle instead of one for the vehicle")
    """One (mu_x, mu_y) pair per axle (4 states) instead of one for the vehicle (2 states)
    (:mod:`tire_eucb.estimation.state`)."""
    demonstrated_friction_memory: float = setting(
        1.5, "memory of the demonstrated-friction lower bound [s]; 0: no bound", 0.0, 60.0
    )
    """Memory of the lower bound from the friction the car demonstrably uses [s]
    (:mod:`.demonstrated_friction`); 0 turns the bound off.

    The estimate and the sigma points the model sees never go below the largest utilisation of
    the last ``memory`` seconds: the road the car is on now, not the corner of a minute ago.
    1.5 s (measured, ``doc/honest_friction.md``) keeps a brake pulse's or a lane change's use
    through the next, and lets go of a dry corner's well within the settling time a wet patch needs."""
    demonstrated_friction_margin: float = setting(
        0.5, "acceleration allowance taken off before the demonstrated friction [m/s^2]", 0.0, 20.0
    )
    """Allowance taken off each low-passed acceleration's magnitude before it counts as used friction
    [m/s^2] (:mod:`.demonstrated_friction`): the low-passed vibration (0.14 m/s^2 of 0.9 at 100 Hz,
    2.5 sigma at a window's maximum), an accelerometer bias of 0.3 m/s^2 that nothing removes, and the drag
    model's error. 0.05 g of friction: the bound never exceeds the truth on such data."""
    excitation_at_prior: bool = setting(
        True, "judge the excitation at the larger of the estimate and the prior friction"
    )
    """Judge rule 5's excitation at ``max(estimate, prior)`` (:data:`PRIOR_MU`), not at the estimate
    (:mod:`.ukf`): a low estimate's sigma points saturate on any excess slip and make the estimate
    look observable where the tyres use a tenth of their grip, so a state that is excited only at
    its own low value would confirm itself. False: the estimate's own excitation (the filter before issue 18)."""
    model_error_correlation: float = setting(
        0.1, "correlation time of the force model's error [s]; 0: white", 0.0, 60.0
    )
    """Correlation time of the force model's error [s] (``force_model_error``); 0 takes it as white.

    EUCB's mismatch with a real tyre is a function of the operating point, which changes over
    seconds, not a new draw each step: as white noise at 100 Hz the filter takes a hundred
    independent looks a second at one error. A first-order Gauss-Markov error of correlation
    time ``tau`` sampled every ``dt`` carries the information of ``(1 - phi) / (1 + phi)`` independent
    samples per sample, ``phi = exp(-dt / tau)`` (the effective number of independent samples,
    Bayley and Hammersley 1946; Bar-Shalom, Li and Kirubarajan 2001, ch. 8 on autocorrelated measurement noise), so
    the model-error part of R is inflated by ``(1 + phi) / (1 - phi)`` (about ``2 tau / dt``)."""
    innovation_window: float = setting(
        2.0, "window of the innovation covariance matching that scales R [s]; 0: fixed R", 0.0, 600.0
    )
    """Window of the covariance matching that raises R when the innovations are larger than the
    filter predicts [s] (:mod:`.innovation_statistics`: Mehra 1972, Mohamed and Schwarz 1999);
    0 keeps the configured R. Never below the configured R, at most 100 times it."""
    per_side: bool = setting(False, "one (mu_x, mu_y) pair per side (left FL, RL; right FR, RR), for split friction")
    """One (mu_x, mu_y) pair per side (4 states): the left wheels FL, RL on one surface, the right
    FR, RR on another (split friction, :mod:`tire_eucb.estimation.state`); exclusive with ``per_axle``."""

    yaw_acceleration_channel: bool = setting(
        True, "measure the yaw acceleration (the gyro's derivative): the yaw balance"
    )
    """Give the filter the yaw acceleration, the low-passed derivative of the gyro's yaw rate
    (:mod:`tire_eucb.pipeline.yaw_acceleration`), as a third channel: the yaw balance, which alone tells
    the sides apart under split-friction braking (``per_side``) and the front from the rear."""

    # Calibration states (doc/calibration_states.md): slow nuisance states of what a real car gets wrong,
    # learned where friction is not observable and frozen where it is (:mod:`.ukf`, rule 5).
    calibration_hold: bool = setting(True, "hold the calibration states while friction is observed")
    """Hold the calibration states (a zero gain, their spread kept in S) while a friction state is
    observed (:mod:`.ukf`, rule 5), so that friction and calibration never trade a force error; false
    learns them at every step, for a drive on a road of known friction."""
    calibrate_radius: bool = setting(True, "estimate a rolling-radius scale per axle (a slip offset)")
    """Estimate each axle's rolling-radius scale ``s`` (true radius ``s R``), a slip offset
    ``kappa' = s (1 + kappa) - 1`` (:mod:`.measurement_model`)."""
    radius_scale_std: float = setting(0.015, "prior standard deviation of the rolling-radius scale [-]", 1e-5, 0.5)
    """Prior standard deviation of each rolling-radius scale [-]: CAN wheel speeds of real cars are off by
    about 1 % (tyre wear 8 mm -> 1.2 %, pressure, load)."""
    radius_scale_random_walk: float = setting(1e-4, "random walk of the rolling-radius scale [1/sqrt(s)]", 0.0, 1.0)
    """Random walk of each rolling-radius scale [1/sqrt(s)]: 0.1 % in 100 s (tyre warm-up, pressure)."""
    calibrate_stiffness: bool = setting(False, "estimate slip-stiffness scales per axle and direction")
    """Estimate a longitudinal and a lateral slip-stiffness scale per axle (multiplying the tyre file's
    k_x, k_y: pressure, wear, temperature and the tyre itself)."""
    stiffness_scale_std: float = setting(0.3, "prior standard deviation of the stiffness scales [-]", 1e-4, 2.0)
    """Prior standard deviation of each stiffness scale [-]: a real tyre's slip stiffness is known to
    about 30 % before it is measured."""
    stiffness_scale_random_walk: float = setting(1e-3, "random walk of the stiffness scales [1/sqrt(s)]", 0.0, 1.0)
    """Random walk of each stiffness scale [1/sqrt(s)]: 1 % in 100 s (warm-up)."""
    calibrate_accel_bias: bool = setting(False, "estimate the accelerometer's biases b_x, b_y")
    """Estimate biases ``b_x``, ``b_y`` added to the predicted (a_x, a_y): the IMU's own and what grade,
    bank and the mount's residue put into the specific force."""
    accel_bias_std: float = setting(0.5, "prior standard deviation of the accelerometer biases [m/s^2]", 1e-4, 10.0)
    """Prior standard deviation of each accelerometer bias [m/s^2]: 3 % grade or bank, a 3 degree mount."""
    accel_bias_random_walk: float = setting(0.01, "random walk of the accelerometer biases [m/s^2/sqrt(s)]", 0.0, 10.0)
    """Random walk of each bias [m/s^2/sqrt(s)]: 0.1 m/s^2 in 100 s, a change of grade."""
    calibrate_steer_offset: bool = setting(True, "estimate an offset of the front road-wheel angles")
    """Estimate an offset added to the front road-wheel angles (steering-sensor zero, alignment)."""
    steer_offset_std: float = setting(0.0175, "prior standard deviation of the steering offset [rad]", 1e-6, 0.2)
    """Prior standard deviation of the steering offset [rad]: 1 degree."""
    steer_offset_random_walk: float = setting(1e-5, "random walk of the steering offset [rad/sqrt(s)]", 0.0, 0.1)
    """Random walk of the steering offset [rad/sqrt(s)]: nearly a constant."""

    def __post_init__(self) -> None:
        positive = ("mu_random_walk", "ax_std", "ay_std", "yaw_acceleration_std", "initial_std", "v_low")
        for name in positive:
            self._require(name, lambda v: v > 0, "> 0")
        non_negative = ("vx_std", "vy_std", "yaw_rate_std", "wheel_speed_std", "force_model_error",
                        "velocity_correlation", "relaxation_longitudinal", "relaxation_lateral",
                        "demonstrated_friction_memory", "demonstrated_friction_margin", "model_error_correlation",
                        "innovation_window")  # fmt: skip
        for name in non_negative:
            self._require(name, lambda v: v >= 0, ">= 0")
        self._require("mu_correlation", lambda v: 0 <= v < 1, "in [0, 1)")
        self._require("mu_min", lambda v: v > 0, "> 0")
        self._require("mu_max", lambda v: v > self.mu_min, f"> mu_min ({self.mu_min})")
        if self.initial_mu is not None:
            self._require("initial_mu", lambda v: self.mu_min <= v <= self.mu_max, "in [mu_min, mu_max]")
        self._require("gate_probability", lambda v: 0 < v < 1, "in (0, 1)")
        self._require("excitation_threshold", lambda v: v >= 0, ">= 0")
        self._require("standstill_speed", lambda v: v >= 0, ">= 0")
        count = self.gate_accept_after
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise EstimatorSettingsError(f"setting 'gate_accept_after' must be an integer >= 1, got {count!r}")
        for name in ("per_axle", "excitation_at_prior"):
            if not isinstance(getattr(self, name), bool):
                raise EstimatorSettingsError(f"setting {name!r} must be true or false, got {getattr(self, name)!r}")
        for name in ("per_axle", "per_side", "yaw_acceleration_channel", "calibration_hold", *CALIBRATION_FLAGS):
            if not isinstance(getattr(self, name), bool):
                raise EstimatorSettingsError(f"setting {name!r} must be true or false, got {getattr(self, name)!r}")
        if self.per_axle and self.per_side:
            raise EstimatorSettingsError("settings 'per_axle' and 'per_side' exclude each other: choose one")
        for name in ("radius_scale_std", "stiffness_scale_std", "accel_bias_std", "steer_offset_std"):
            self._require(name, lambda v: v > 0, "> 0")
        for name in ("radius_scale_random_walk", "stiffness_scale_random_walk", "accel_bias_random_walk",
                     "steer_offset_random_walk"):  # fmt: skip
            self._require(name, lambda v: v >= 0, ">= 0")

    def _require(self, name: str, ok: Callable[[float], bool], expected: str) -> None:
        require_number(f"setting {name!r}", getattr(self, name), ok, expected, EstimatorSettingsError)

    def input_stds(self) -> tuple[float, float, float, float]:
        """White input noise (v_x, v_y, yaw rate, spin speed), as :class:`.measurement_model.MeasurementModel` wants.

        The velocities' only if they are not states (``velocity_correlation`` 0).
        """
        white = self.velocity_correlation == 0.0
        return (self.vx_std if white else 0.0, self.vy_std if white else 0.0, self.yaw_rate_std, self.wheel_speed_std)

    def measurement_covariance(self, with_yaw_acceleration: bool) -> FloatArray:
        """Measurement noise covariance R of (a_x, a_y[, yaw acceleration]), diagonal."""
        stds = [self.ax_std, self.ay_std] + ([self.yaw_acceleration_std] if with_yaw_acceleration else [])
        return np.diag(np.square(stds))


def node_parameters() -> tuple[NodeParameter, ...]:
    """The settings that are node parameters (:func:`setting`), in field order."""
    out = []
    for f in fields(EstimatorSettings):
        if _NODE_PARAMETER in f.metadata:
            description, minimum, maximum, node_default = f.metadata[_NODE_PARAMETER]
            default = f.default if node_default is None else node_default
            out.append(NodeParameter(f.name, default, description, minimum, maximum, node_default))  # type: ignore[arg-type]
    return tuple(out)
