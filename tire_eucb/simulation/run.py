"""One simulated drive: scenario in, sensor messages and the truth out.

:func:`simulate` integrates the plant (:mod:`.vehicle_dynamics`) with the driver
(:mod:`.driver`) through a scenario (:mod:`.scenarios`), samples the sensors
(:mod:`.sensors`, or the real car's, :mod:`.real_car_sensors`) and keeps the truth at
:data:`TRUTH_RATE`.

With the real-car sensors the car also differs from its files: its wheels roll on radii
drawn around the vehicle file's and its tyre is the Magic Formula file with the slip
stiffnesses scaled (:class:`~.real_car_sensors.RealCarErrors`, kept in the result); the
estimator's files (:mod:`.estimator_files`) are still made from the vehicle file and the
unscaled tyre, as a user would make them. The ideal sensors leave the run as it was before
the real-car model existed, to the bit.

Truth friction: wheel i on road friction mu_i gets the Magic Formula scales
``mu_i / mu_ref`` (:mod:`.truth_tire`, mu_ref from the identified EUCB tyre). The
vehicle's truth is the load-weighted mean ``sum mu_i F_z,i / sum F_z,i``: the one
friction that gives the same total force limit, which is what a vehicle-wide
friction state converges to; on a uniform road it is mu itself, on split friction
it lies between the sides, nearer the more loaded.

Excitation (used by the benchmark and tests): the utilisation of the true tyres in
each direction, the mean over the wheels of ``|F_x,i| / (mu_x,i F_z,i)`` and
``|F_y,i| / (mu_y,i F_z,i)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from tire_eucb.errors import UsageError
from tire_eucb.estimation.measurement import VehicleMeasurement
from tire_eucb.models.brush_tire import BrushTire
from tire_eucb.models.magic_formula import MagicFormulaTire, read_tir
from tire_eucb.package_files import shipped_file
from tire_eucb.pipeline.inputs import PipelineInput
from tire_eucb.simulation.driver import Driver
from tire_eucb.simulation.estimator_files import SHIPPED_TIRE, identify_eucb, nominal_load, write_identified_tire
from tire_eucb.simulation.imu_model import AttitudeRecord
from tire_eucb.simulation.real_car_sensors import RealCarErrors, RealCarSensors, draw_errors, sample_real_car
from tire_eucb.simulation.road import FLAT
from tire_eucb.simulation.scenarios import Scenario
from tire_eucb.simulation.sensors import MotionRecord, SensorSettings, sample_sensors
from tire_eucb.simulation.truth_tire import TruthTire
from tire_eucb.simulation.vehicle_dynamics import ChassisParameters, Plant, body_attitude, free_rolling_state
from tire_eucb.vehicle.parameters import VehicleParameters, load_vehicle
from tire_eucb.vehicle.wheels import N_WHEELS

FloatArray = NDArray[np.float64]

EPOCH = 1_700_000_000.0
"""Stamp of t = 0 [s] (2023-11-14): stamps that look like wall-clock time."""

TRUTH_RATE = 100.0
"""Rate of the truth series [Hz]."""

MIN_DURATION = 0.1
"""Shortest simulation [s]: ten samples of each sensor."""

DEFAULT_TIRE = "config/tires/MagicFormula61_Parameters.tir"
"""The shipped MF 6.1 file, the default true tyre."""

DEFAULT_VEHICLE = "config/vehicles/passenger_car.yaml"
"""The shipped passenger car, the simulated vehicle."""


@dataclass(frozen=True)
class TruthSeries:
    """The truth at :data:`TRUTH_RATE`; per-wheel arrays (n, 4), wheel frames, others (n,)."""

    t: FloatArray
    """Time since the start [s]."""
    mu_x: FloatArray
    """Vehicle's longitudinal friction (module docstring) [-]."""
    mu_y: FloatArray
    """Vehicle's lateral friction [-]."""
    wheel_mu_x: FloatArray
    """Each wheel's road friction, longitudinal [-]."""
    wheel_mu_y: FloatArray
    """Each wheel's road friction, lateral [-]."""
    fx: FloatArray
    """Tyre longitudinal forces [N]."""
    fy: FloatArray
    """Tyre lateral forces [N]."""
    fz: FloatArray
    """Vertical loads [N]."""
    vx: FloatArray
    """Body longitudinal velocity [m/s]."""
    vy: FloatArray
    """Body lateral velocity [m/s]."""
    yaw_rate: FloatArray
    """Yaw rate [rad/s]."""
    ax: FloatArray
    """Longitudinal specific force [m/s^2]."""
    ay: FloatArray
    """Lateral specific force [m/s^2]."""
    x: FloatArray
    """Ground-frame CG position [m]."""
    y: FloatArray
    """Ground-frame CG position [m]."""
    yaw: FloatArray
    """Heading [rad]."""
    steer: FloatArray
    """Front road-wheel steer angle [rad]."""
    omega: FloatArray
    """Spin speeds [rad/s]."""
    grade: FloatArray
    """Road grade angle, positive uphill [rad] (:mod:`.road`)."""
    bank: FloatArray
    """Road bank angle, REP-103 roll, left side up positive [rad]."""
    pitch: FloatArray
    """Body pitch on the suspension, REP-103, nose down positive [rad]."""
    roll: FloatArray
    """Body roll on the suspension, REP-103, right side down positive [rad]."""

    def measurement(self, k: int) -> VehicleMeasurement:
        """The estimator's measurement at sample ``k`` with exact inputs (both front wheels at the truth's steer)."""
        steer = float(self.steer[k])
        return VehicleMeasurement(
            float(self.vx[k]), float(self.vy[k]), float(self.yaw_rate[k]), (steer, steer), self.omega[k],
            float(self.ax[k]), float(self.ay[k]),
        )  # fmt: skip

    @property
    def utilisation_x(self) -> FloatArray:
        """Mean over the wheels of ``|F_x| / (mu_x F_z)`` [-]."""
        share: FloatArray = np.mean(np.abs(self.fx) / (self.wheel_mu_x * np.maximum(self.fz, 1.0)), axis=1)
        return share

    @property
    def utilisation_y(self) -> FloatArray:
        """Mean over the wheels of ``|F_y| / (mu_y F_z)`` [-]."""
        share: FloatArray = np.mean(np.abs(self.fy) / (self.wheel_mu_y * np.maximum(self.fz, 1.0)), axis=1)
        return share


@dataclass(frozen=True)
class SimulationResult:
    """What :func:`simulate` produced."""

    scenario: Scenario
    """The scenario run."""
    duration: float
    """Simulated time [s]."""
    seed: int
    """Seed of the sensor noise."""
    vehicle: VehicleParameters
    """The simulated vehicle (also the estimator's)."""
    tire: MagicFormulaTire
    """The tyre file's tyre, unscaled (with the real-car sensors the true tyre is it with its slip
    stiffnesses scaled by ``errors.stiffness_scale``; the estimator's files are made from it)."""
    reference: BrushTire
    """The EUCB tyre identified from it: the estimator's tyre file; its mu_x, mu_y are the scale 1."""
    epoch: float
    """Stamp of t = 0 [s]."""
    samples: tuple[PipelineInput, ...]
    """Sensor messages sorted by stamp."""
    truth: TruthSeries
    """The truth."""
    errors: RealCarErrors | None = None
    """The real car's constant errors (radii, stiffness, mount, biases, steer offset); None with
    the ideal sensors."""


def default_vehicle() -> VehicleParameters:
    """The shipped passenger car."""
    return load_vehicle(shipped_file(DEFAULT_VEHICLE))


def default_tire() -> MagicFormulaTire:
    """The shipped MF 6.1 tyre."""
    return read_tir(shipped_file(DEFAULT_TIRE))


def regenerate_shipped_tire() -> BrushTire:
    """Rewrite ``config/tires/mf61_eucb.yaml`` of the checkout from the shipped car and MF 6.1 tyre."""
    return write_identified_tire(Path(__file__).resolve().parents[2] / SHIPPED_TIRE, default_vehicle(), default_tire())


def simulate(
    scenario: Scenario,
    seed: int = 0,
    tire: MagicFormulaTire | str | Path | None = None,
    *,
    duration: float | None = None,
    vehicle: VehicleParameters | None = None,
    chassis: ChassisParameters | None = None,
    sensors: SensorSettings | RealCarSensors | None = None,
) -> SimulationResult:
    """Run a scenario (module docstring).

    Parameters
    ----------
    scenario : Scenario
        What to drive.
    seed : int
        Seed of the sensor noise and biases; the physics is deterministic.
    tire : MagicFormulaTire, str, Path or None
        The true tyre or its ``.tir`` file; default the shipped MF 6.1 file.
    duration : float, optional
        Simulated time [s]; default the scenario's.
    vehicle : VehicleParameters, optional
        Default the shipped passenger car.
    chassis : ChassisParameters, optional
        Wheel inertia, relaxation lengths, step.
    sensors : SensorSettings or RealCarSensors, optional
        Rates and noise of the ideal sensors (default), or the real-car model
        (:data:`~.real_car_sensors.REALISTIC_SENSORS`).

    Returns
    -------
    SimulationResult

    Raises
    ------
    UsageError
        If ``duration`` is shorter than :data:`MIN_DURATION`.
    """
    mf = default_tire() if tire is None else tire if isinstance(tire, MagicFormulaTire) else read_tir(tire)
    vehicle = vehicle or default_vehicle()
    chassis = chassis or ChassisParameters()
    reference = identify_eucb(mf, nominal_load(vehicle))
    duration = scenario.duration if duration is None else duration
    if not duration >= MIN_DURATION:
        raise UsageError(f"simulated duration must be at least {MIN_DURATION} s, got {duration!r}")
    rng = np.random.default_rng(seed)
    real = sensors if isinstance(sensors, RealCarSensors) else None
    errors = None if real is None else draw_errors(real, rng)
    radius_scale = None if errors is None else errors.radius_scale
    truth_tire = TruthTire(mf) if errors is None else TruthTire(mf, errors.stiffness_scale)
    plant = Plant(vehicle, truth_tire, chassis, radius_scale)
    driver = Driver(vehicle, chassis)
    state = free_rolling_state(vehicle, scenario.initial_speed, radius_scale)
    n = round(duration / chassis.dt) + 1
    names = ("vx", "vy", "yaw_rate", "ax", "ay", "steer", "x", "y", "yaw", "grade", "bank", "pitch", "roll")
    series = {name: np.empty(n) for name in (*names, "az")}
    wheel_series = {name: np.empty((n, N_WHEELS)) for name in ("fx", "fy", "fz", "omega", "wheel_angle", "mu")}
    for k in range(n):
        t = k * chassis.dt
        mu = scenario.friction(t)
        slope = FLAT if scenario.slope is None else scenario.slope(state.x)
        pitch, roll = body_attitude(chassis, state.load_ax, state.load_ay)
        actuation = driver.actuation(state, scenario.path, scenario.acceleration(t, state.vx), slope.grade)
        for name, value in (("vx", state.vx), ("vy", state.vy), ("yaw_rate", state.yaw_rate), ("x", state.x),
                            ("y", state.y), ("yaw", state.yaw), ("steer", actuation.steer), ("grade", slope.grade),
                            ("bank", slope.bank), ("pitch", pitch), ("roll", roll)):  # fmt: skip
            series[name][k] = value
        wheel_series["omega"][k] = state.omega
        wheel_series["wheel_angle"][k] = state.wheel_angle
        out = plant.step(state, actuation, mu / reference.mu_x, mu / reference.mu_y, slope)
        series["ax"][k], series["ay"][k], series["az"][k] = out.ax, out.ay, out.az
        wheel_series["fx"][k], wheel_series["fy"][k], wheel_series["fz"][k] = out.fx, out.fy, out.fz
        wheel_series["mu"][k] = mu
    record = MotionRecord(chassis.dt, series["vx"], series["vy"], series["yaw_rate"], series["ax"], series["ay"],
                          series["steer"], wheel_series["omega"], wheel_series["wheel_angle"])  # fmt: skip
    if real is None or errors is None:
        ideal = sensors if isinstance(sensors, SensorSettings) else SensorSettings()
        samples = sample_sensors(record, ideal, rng, EPOCH)
    else:
        attitude = AttitudeRecord(series["az"], series["grade"], series["bank"], series["pitch"], series["roll"],
                                  series["yaw"])  # fmt: skip
        samples = sample_real_car(record, attitude, real, errors, rng, EPOCH)
    every = round(1.0 / (TRUTH_RATE * chassis.dt))
    pick = np.arange(0, n, every)
    fz, mu = wheel_series["fz"][pick], wheel_series["mu"][pick]
    vehicle_mu = np.sum(mu * fz, axis=1) / np.sum(fz, axis=1)
    truth = TruthSeries(
        t=np.asarray(pick * chassis.dt, dtype=np.float64),
        mu_x=vehicle_mu,
        mu_y=vehicle_mu.copy(),
        wheel_mu_x=mu,
        wheel_mu_y=mu.copy(),
        fx=wheel_series["fx"][pick],
        fy=wheel_series["fy"][pick],
        fz=fz,
        omega=wheel_series["omega"][pick],
        **{name: series[name][pick] for name in names},
    )
    return SimulationResult(scenario, duration, seed, vehicle, mf, reference, EPOCH, tuple(samples), truth, errors)
