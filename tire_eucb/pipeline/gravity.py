"""Gravity in the IMU's specific force (REP-145): is it there, the residual mount tilt, the kinematic acceleration.

An accelerometer measures the specific force ``f = a - g_vec``: the body's acceleration
less gravity (``g_vec = (0, 0, -g)`` in a z-up world), so at rest ``f = (0, 0, +g)``
(REP-145). Two uses of ``f`` in the pipeline differ:

**The filter's measurement** (``a_x, a_y``): the model predicts the tyre and
aerodynamic forces over the mass, ``(sum F_tyre + F_aero) / m``, in the road plane.
That is exactly the specific force in a body frame aligned with the road: on a grade
``theta`` (nose up) Newton's law along the road is ``m a_x = sum F_x + F_aero,x - m g
sin(theta)``, and the accelerometer reads ``f_x = a_x + g sin(theta)`` (gravity's
component along x is ``-g sin(theta)``), so ``m f_x = sum F_x + F_aero,x``: the
tyres carry ``m f_x``, not ``m a_x``. After the mount rotation (:mod:`.imu_frame`),
``f_x, f_y`` are used as they are, gravity included, and that is right on any grade and
bank. What gravity does corrupt is a tilt of the IMU relative to the road: a mount
pitch ``delta`` reads ``f_x cos(delta) - g sin(delta)``, 0.68 m/s^2 per 4 degrees. The
mount rotation parameters remove a known tilt; :class:`Gravity` can estimate the
residual one (``imu.level_time`` > 0): in straight, steady driving the road-plane
specific force averages to about 0 and the grade averages out over a long drive,
so the long-run mean of ``f`` points along the road's normal: its roll and pitch from
``+z`` are the mount's (a mean grade that does not average out ends up in them too).

**Moving the odometry's velocity** to the wheel-speed stamp (``_velocity_at`` of
:mod:`.pipeline`) needs the kinematic acceleration ``a = f - g R_wb^T e_z`` (``R_wb``
the base frame's orientation in the world), which on a grade differs from ``f`` by
``g sin(theta)``. :meth:`Gravity.kinematic` gives, in this order: with the IMU's
orientation (``orientation_covariance[0] != -1``), ``f`` less gravity rotated by it;
else ``f`` less a low-passed estimate of gravity's road-plane components (``imu.grade_time``),
``f - (dv/dt - (r v_y, -r v_x))`` between two odometry messages, the IMU averaged over
the same interval; else ``f`` as it is. That last leaves ``g sin(theta) dt``: on a 4 %
grade and 20 Hz odometry (dt up to 50 ms), 0.02 m/s, 0.1 % of slip at 20 m/s.

Whether ``f`` holds gravity is judged from its mean over :data:`MEAN_TIME`:
``f_z`` within 20 % of ``+g``: present; ``f_z`` within 0.2 g of 0 and the road-plane mean
below 0.5 g: absent (a gravity-free acceleration, as the project's simulator gives, or no
a_z at all): ``f`` is then the kinematic acceleration, used as the pipeline always has;
anything else: the IMU is mounted turned (gravity along x or y, or upside down) or its
rotation is wrong, a warning and a WARN in ``/diagnostics``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from tire_eucb.pipeline.imu_frame import rotate, rotation_quaternion, rotation_rpy
from tire_eucb.pipeline.inputs import ImuInput, OdometryInput

FloatArray = NDArray[np.float64]

G = 9.80665
"""Standard gravity [m/s^2]."""

MEAN_TIME = 5.0
"""Time constant of the mean specific force that decides whether gravity is in it [s]."""

JUDGE_AFTER = 1.0
"""IMU time before the first judgement [s]."""

MAX_GAP = 0.5
"""A longer gap between two samples (or two odometry messages) restarts the averages' step [s]."""

STRAIGHT_YAW_RATE = 0.02
"""Largest |r| of straight driving for the mount levelling [rad/s] (a 1 km radius at 20 m/s)."""

STEADY_ACCELERATION = 0.3
"""Largest |dv/dt| of the odometry, low-passed over :data:`STEADY_TIME`, in steady driving (levelling) [m/s^2]."""

STEADY_TIME = 1.0
"""Time constant of that low-pass [s]: the difference of two 20 Hz GNSS velocities of 0.02 m/s noise is 0.57 m/s^2
of noise, 0.09 m/s^2 after it."""

LEVEL_SPEED = 5.0
"""Least forward speed for the mount levelling [m/s]: below it the car stands, or idles over kerbs."""

PRESENT, ABSENT, NO_Z, TURNED, UNKNOWN = "present", "absent", "no a_z", "turned", "not judged yet"
"""The gravity verdicts."""


@dataclass(frozen=True)
class GravitySettings:
    """The parameters ``imu.grade_time`` and ``imu.level_time``."""

    grade_time: float
    """Time constant of the grade estimate from the odometry [s]; 0: none."""
    level_time: float
    """Straight, steady driving averaged for the residual mount tilt [s]; 0: not estimated."""


class Gravity:
    """Gravity in the base-frame specific force (module docstring)."""

    def __init__(self, settings: GravitySettings) -> None:
        self.settings = settings
        self.verdict = UNKNOWN
        self.mean = np.zeros(3)
        """Mean specific force over :data:`MEAN_TIME`, base frame, before levelling [m/s^2]."""
        self.offset = np.zeros(2)
        """Estimated gravity components along the base frame's x, y from the odometry [m/s^2]."""
        self.tilt: tuple[float, float] | None = None
        """The residual mount roll and pitch removed [rad], None until estimated."""
        self._time = 0.0
        self._level_mean = np.zeros(3)
        self._level_time = 0.0
        self._last_stamp: float | None = None
        self._interval = np.zeros(4)  # integrals of f_x, f_y, r and time since the last odometry message
        self._odom: OdometryInput | None = None
        self._accel: tuple[float, float] | None = None  # the last odometry interval's kinematic acceleration
        self._steady = (0.0, 0.0)  # that, low-passed over STEADY_TIME
        self._said: set[str] = set()

    def take(self, sample: ImuInput) -> tuple[ImuInput, str | None]:
        """A base-frame sample levelled by the residual mount tilt (when estimated), and a warning, or None."""
        first = self._last_stamp is None
        dt = 0.0 if self._last_stamp is None else sample.stamp - self._last_stamp
        self._last_stamp = sample.stamp
        dt = dt if 0.0 < dt <= MAX_GAP else 0.0
        f = np.array([sample.ax, sample.ay, 0.0 if math.isnan(sample.az) else sample.az])
        self._time += dt
        self.mean = f.copy() if first else self.mean + min(dt / MEAN_TIME, 1.0) * (f - self.mean)
        warning = self._judge(sample)
        if self.verdict == PRESENT and self.settings.level_time > 0.0:
            self._level(f, sample.yaw_rate, dt)
        if self.tilt is not None:
            sample = rotate(sample, rotation_rpy(self.tilt[0], self.tilt[1], 0.0), sample.frame_id)
        self._interval += np.array([sample.ax, sample.ay, sample.yaw_rate, 1.0]) * dt
        return sample, warning

    def odometry(self, odom: OdometryInput) -> None:
        """Take an odometry message: the grade estimate's step over the interval since the last one."""
        last, self._odom = self._odom, odom
        fx_dt, fy_dt, r_dt, span = self._interval
        self._interval = np.zeros(4)
        if last is None or not 0.0 < odom.stamp - last.stamp <= MAX_GAP or span < 0.5 * (odom.stamp - last.stamp):
            self._accel = None
            return
        dt = odom.stamp - last.stamp
        r = r_dt / span
        vx, vy = 0.5 * (odom.vx + last.vx), 0.5 * (odom.vy + last.vy)
        ax = (odom.vx - last.vx) / dt - r * vy  # planar kinematics in the rotating body frame
        ay = (odom.vy - last.vy) / dt + r * vx
        self._accel = (ax, ay)
        weight = dt / (STEADY_TIME + dt)
        self._steady = (
            self._steady[0] + weight * (ax - self._steady[0]),
            self._steady[1] + weight * (ay - self._steady[1]),
        )
        if self.verdict == PRESENT and self.settings.grade_time > 0.0:
            sample = np.array([fx_dt / span - ax, fy_dt / span - ay])
            self.offset += dt / (self.settings.grade_time + dt) * (sample - self.offset)

    def kinematic(self, sample: ImuInput, rotation: FloatArray) -> tuple[float, float]:
        """The kinematic acceleration ``a_x, a_y`` of a base-frame sample (module docstring).

        ``rotation`` took the sample from its frame into the base frame (for its orientation).
        """
        if self.verdict != PRESENT:
            return sample.ax, sample.ay
        if sample.orientation is not None:
            world_imu = rotation_quaternion(sample.orientation)
            if world_imu is not None:
                up = (world_imu @ rotation.T)[2]  # the world's z in the base frame: R_wb^T e_z
                if self.tilt is not None:
                    up = rotation_rpy(self.tilt[0], self.tilt[1], 0.0) @ up
                return sample.ax - G * float(up[0]), sample.ay - G * float(up[1])
        return sample.ax - float(self.offset[0]), sample.ay - float(self.offset[1])

    def _judge(self, sample: ImuInput) -> str | None:
        if math.isnan(sample.az):
            verdict = NO_Z
        elif self._time < JUDGE_AFTER:
            return None
        else:
            fz, plane = float(self.mean[2]), math.hypot(self.mean[0], self.mean[1])
            if abs(fz - G) < 0.2 * G:
                verdict = PRESENT
            elif abs(fz) < 0.2 * G and plane < 0.5 * G:
                verdict = ABSENT
            else:
                verdict = TURNED
        self.verdict = verdict
        if verdict in self._said:
            return None
        self._said.add(verdict)
        return f"imu: {self.describe()}"

    def describe(self) -> str:
        """The verdict in a sentence, for the log and ``/diagnostics``."""
        x, y, z = self.mean
        mean = f"mean specific force ({x:.2f}, {y:.2f}, {z:.2f}) m/s^2 in the base frame"
        if self.verdict == PRESENT:
            return f"gravity in the specific force (REP-145), {mean}"
        if self.verdict == ABSENT:
            return f"no gravity in the specific force, {mean}: taken as the kinematic acceleration"
        if self.verdict == NO_Z:
            return "no linear_acceleration.z: the specific force taken as the kinematic acceleration"
        if self.verdict == TURNED:
            return (
                f"{mean}, not along +z (REP-145 at rest: (0, 0, +{G:.2f})): "
                "the IMU is mounted turned, or its rotation into the base frame is wrong"
            )
        return "gravity not judged yet"

    def _level(self, f: FloatArray, yaw_rate: float, dt: float) -> None:
        """One step of the residual mount tilt's estimate (module docstring), in straight, steady driving."""
        odom, accel = self._odom, self._accel
        if odom is None or accel is None or odom.vx < LEVEL_SPEED or abs(yaw_rate) > STRAIGHT_YAW_RATE:
            return
        if math.hypot(*self._steady) > STEADY_ACCELERATION:
            return
        first = self._level_time == 0.0
        self._level_time += dt
        self._level_mean = (
            f.copy() if first else self._level_mean + dt / self.settings.level_time * (f - self._level_mean)
        )
        if self._level_time >= self.settings.level_time:
            x, y, z = self._level_mean
            self.tilt = (math.atan2(y, z), math.atan2(-x, math.hypot(y, z)))  # f = g (-s_p, s_r c_p, c_r c_p)
