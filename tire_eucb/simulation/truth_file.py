"""The truth of a simulated drive as files beside its bag: ``truth.csv`` and the real car's constants.

``truth.csv`` (:func:`write_truth_csv`), one row per truth sample (:data:`.run.TRUTH_RATE`):
``t`` [s] since the start; ``mu_x``, ``mu_y`` the vehicle's friction and ``mu_fl`` ... ``mu_rr``
each wheel's road friction; ``vx``, ``vy`` [m/s], ``yaw_rate`` [rad/s]; ``ax``, ``ay`` [m/s^2] the
specific force in the road plane; ``grade``, ``bank`` [rad] the road's (:mod:`.road`: grade
positive uphill, bank REP-103 roll, left side up); ``pitch``, ``roll`` [rad] the body's on its
suspension (REP-103); ``fx_fl`` ... ``fz_rr`` [N] the tyre forces in the wheel frames.

:func:`calibration_truth`: the constants a calibration should recover, for ``simulation.yaml``
(None with the ideal sensors): each wheel's rolling-radius scale (true radius over the vehicle
file's), the slip-stiffness ratio filter/truth, the mount rotation (roll, pitch, yaw in degrees
and the quaternion x, y, z, w of base_link -> imu_link), the accelerometer and gyro biases in
imu_link, the steering offset.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from tire_eucb.simulation.run import SimulationResult
from tire_eucb.vehicle.wheels import WHEEL_NAMES

TRUTH_CSV = "truth.csv"
"""File name of the truth series in a simulated bag's folder."""


def write_truth_csv(result: SimulationResult, path: str | Path) -> None:
    """Write ``truth.csv`` (module docstring) to ``path``."""
    truth = result.truth
    columns: dict[str, np.ndarray] = {"t": truth.t, "mu_x": truth.mu_x, "mu_y": truth.mu_y}
    columns.update({f"mu_{name}": truth.wheel_mu_x[:, i] for i, name in enumerate(WHEEL_NAMES)})
    for name in ("vx", "vy", "yaw_rate", "ax", "ay", "grade", "bank", "pitch", "roll"):
        columns[name] = getattr(truth, name)
    for component in ("fx", "fy", "fz"):
        values = getattr(truth, component)
        columns.update({f"{component}_{name}": values[:, i] for i, name in enumerate(WHEEL_NAMES)})
    with Path(path).open("w", newline="", encoding="utf-8") as file:
        writer = csv.writer(file)
        writer.writerow(columns)
        writer.writerows(zip(*(map(repr, map(float, c)) for c in columns.values()), strict=True))


def calibration_truth(result: SimulationResult) -> dict[str, object] | None:
    """The real car's constants (module docstring) as plain YAML values; None with the ideal sensors."""
    errors = result.errors
    if errors is None:
        return None
    x, y, z, w = (float(q) for q in errors.mount.as_quat())
    return {
        "rolling_radius_scale": {name: float(errors.radius_scale[i]) for i, name in enumerate(WHEEL_NAMES)},
        "stiffness_ratio_filter_over_truth": 1.0 / errors.stiffness_scale,
        "mount_rpy_deg": [float(np.degrees(a)) for a in errors.mount_rpy],
        "mount_quaternion_xyzw": [x, y, z, w],
        "accel_bias_imu": [float(b) for b in errors.accel_bias],
        "gyro_bias_imu": [float(b) for b in errors.gyro_bias],
        "steer_offset_rad": errors.steer_offset,
    }
