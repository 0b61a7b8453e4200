"""The pipeline's configuration, built once from the checked parameters.

:func:`pipeline_config` turns the parameter values (:mod:`.parameters`) into the
objects the pipeline runs on: the vehicle, the tyre (read from ``tire_file``),
the estimator settings, the joint and frame names, the staleness timeouts and
the plausibility limits of the inputs. An error names the parameter, so the
node can refuse a bad update with its reason and keep the old configuration.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from tire_eucb.errors import EstimatorSettingsError, ParameterError, TireEucbError, VehicleFileError
from tire_eucb.estimation import force_models
from tire_eucb.estimation.calibration_file import Calibration, read_calibration
from tire_eucb.estimation.force_models import ForceModel
from tire_eucb.estimation.settings import EstimatorSettings, node_parameters
from tire_eucb.models.brush_tire import BrushTire, load_brush_tire
from tire_eucb.package_files import shipped_file
from tire_eucb.pipeline.gravity import GravitySettings
from tire_eucb.pipeline.imu_frame import ImuMount
from tire_eucb.pipeline.input_table import INPUTS
from tire_eucb.pipeline.parameters import ParameterValue, as_names, as_number, check_values
from tire_eucb.vehicle.parameters import VehicleParameters

DEFAULT_TIRE = "config/tires/mf61_eucb.yaml"
"""The shipped tyre of an empty ``tire_file``: EUCB identified from the shipped MF 6.1 file."""

VEHICLE_FIELDS = tuple(f.name for f in fields(VehicleParameters) if f.name not in ("description", "source"))
"""The vehicle's values that are node parameters, ``vehicle.<name>``."""


@dataclass(frozen=True)
class InputLimits:
    """Plausibility limits: a message beyond them is dropped as absurd."""

    max_speed: float
    """|v_x|, |v_y| [m/s]."""
    max_yaw_rate: float
    """|r| [rad/s]."""
    max_acceleration: float
    """|a_x|, |a_y| [m/s^2]."""
    max_wheel_speed: float
    """|omega| [rad/s]."""
    max_steer: float
    """|delta| [rad]."""


@dataclass(frozen=True)
class PipelineConfig:
    """Everything the pipeline runs on."""

    vehicle: VehicleParameters
    """The vehicle."""
    tire: BrushTire
    """The tyres (all four alike)."""
    tire_file: Path
    """Where ``tire`` was read from."""
    settings: EstimatorSettings
    """The filter's tuning."""
    calibration_file: Path | None
    """Where the calibration is read from and written to (``calibration_file``); None: nowhere."""
    calibration: Calibration | None
    """The calibration read from it; None without one (no file given, or none there yet)."""
    force_model_name: str
    """Name of the tyre model of forces and filter."""
    wheel_joints: tuple[str, ...]
    """Spin joint names, FL, FR, RL, RR."""
    steer_joints: tuple[str, ...]
    """Steer joint names, FL, FR."""
    wheel_frames: tuple[str, ...]
    """Frame names of the published forces, FL, FR, RL, RR."""
    estimator_period: float
    """Least input time between two filter steps [s]."""
    timeouts: dict[str, float]
    """Staleness timeout per input role (:data:`~.input_table.INPUTS`) [s]."""
    limits: InputLimits
    """Plausibility limits of the inputs."""
    time_jump: float
    """A stamp older than the last by more than this resets the pipeline [s]."""
    imu_mount: ImuMount
    """Where the IMU sits: base frame, the mount's frame and rotation (:mod:`.imu_frame`)."""
    gravity: GravitySettings
    """The grade estimate and the mount levelling (:mod:`.gravity`)."""
    values: dict[str, ParameterValue]
    """The checked parameter values it was built from."""

    @property
    def force_model(self) -> ForceModel:
        """The tyre model function."""
        return force_models.force_model(self.force_model_name)


def vehicle_parameters(vehicle: VehicleParameters) -> dict[str, object]:
    """The node's ``vehicle.*`` parameters of ``vehicle``, what :func:`pipeline_config` reads back."""
    return {f"vehicle.{name}": getattr(vehicle, name) for name in VEHICLE_FIELDS}


def pipeline_config(values: Mapping[str, Any], source: str = "parameters") -> PipelineConfig:
    """Build and validate the configuration.

    Parameters
    ----------
    values : mapping
        Parameter name to value; missing ones take their defaults.
    source : str
        Where the values came from, for messages.

    Returns
    -------
    PipelineConfig

    Raises
    ------
    ParameterError
        On an unknown or invalid parameter, an unreadable or invalid tyre file,
        or an inconsistent combination (``mu_max <= mu_min``, ``time_jump`` not above every
        input timeout); the message names it.
    """
    v = check_values(values, source)
    try:
        numbers: dict[str, Any] = {k: as_number(v[f"vehicle.{k}"]) for k in VEHICLE_FIELDS}
        vehicle = VehicleParameters(**numbers, source=source)
    except VehicleFileError as err:
        raise ParameterError(str(err).replace("key '", "parameter 'vehicle.")) from None
    tire_file = Path(str(v["tire_file"])) if v["tire_file"] else shipped_file(DEFAULT_TIRE)
    try:
        tire = load_brush_tire(tire_file)
    except TireEucbError as err:
        raise ParameterError(f"parameter 'tire_file': {err}") from None
    timeouts = {spec.role: as_number(v[spec.timeout_parameter]) for spec in INPUTS}
    slowest = max(timeouts, key=timeouts.__getitem__)
    if as_number(v["time_jump"]) <= timeouts[slowest]:
        raise ParameterError(
            f"parameter 'time_jump' ({v['time_jump']}) must exceed every input timeout "
            f"(timeouts.{slowest} is {timeouts[slowest]}): after a jump the inputs from before it must be stale"
        )
    if not v["frames.base"]:
        raise ParameterError("parameter 'frames.base' must name the vehicle's base frame, got ''")
    # each value checked against its ParameterSpec; EstimatorSettings checks the set again
    settings_values: dict[str, Any] = {}
    for p in node_parameters():
        value = v[f"estimator.{p.name}"]
        settings_values[p.name] = None if p.none_value is not None and value == p.none_value else value
    try:
        settings = EstimatorSettings(**settings_values)
    except EstimatorSettingsError as err:
        raise ParameterError(str(err).replace("setting '", "parameter 'estimator.")) from None
    calibration_file = Path(str(v["calibration_file"])) if v["calibration_file"] else None
    calibration = None
    if calibration_file is not None and (calibration_file.exists() or calibration_file.is_symlink()):
        try:
            calibration = read_calibration(calibration_file, vehicle, tire)
        except TireEucbError as err:
            raise ParameterError(f"parameter 'calibration_file': {err}") from None
    return PipelineConfig(
        vehicle=vehicle,
        tire=tire,
        tire_file=tire_file,
        settings=settings,
        calibration_file=calibration_file,
        calibration=calibration,
        force_model_name=str(v["force_model"]),
        wheel_joints=as_names(v["joints.wheels"]),
        steer_joints=as_names(v["joints.steer"]),
        wheel_frames=as_names(v["frames.wheels"]),
        estimator_period=1.0 / as_number(v["estimator.rate"]),
        timeouts=timeouts,
        limits=InputLimits(**{f.name: as_number(v[f"limits.{f.name}"]) for f in fields(InputLimits)}),
        time_jump=as_number(v["time_jump"]),
        imu_mount=ImuMount(
            base_frame=str(v["frames.base"]),
            imu_frame=str(v["imu.frame"]),
            roll=as_number(v["imu.mount_roll"]),
            pitch=as_number(v["imu.mount_pitch"]),
            yaw=as_number(v["imu.mount_yaw"]),
        ),
        gravity=GravitySettings(grade_time=as_number(v["imu.grade_time"]), level_time=as_number(v["imu.level_time"])),
        values=v,
    )
