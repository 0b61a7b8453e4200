"""The yaw acceleration from the gyro: the yaw balance's measurement (split friction, per side).

The friction filter predicts the yaw acceleration ``M_z / I_z`` when it is measured
(:class:`tire_eucb.estimation.measurement_model.Channel`), and only the yaw balance
tells the left tyres' friction from the right's under braking (a car braking on split
friction yaws towards the high side). No sensor measures it: it is the derivative of
the gyro's yaw rate, here the difference quotient of successive IMU messages through a
first-order low-pass of time constant :data:`TIME_CONSTANT` (the difference of white
gyro noise of 0.002 rad/s at 100 Hz is 0.28 rad/s^2; the low-pass takes it to about
0.1, below the filter's ``yaw_acceleration_std`` of 0.5 rad/s^2, at a lag of 20 ms that
the tyres' relaxation lag is about as long as).
"""

from __future__ import annotations

import math

TIME_CONSTANT = 0.02
"""Time constant of the low-pass [s]."""


class YawAcceleration:
    """The low-passed derivative of the yaw rate (module docstring); :attr:`value` None before two messages."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        """Forget the history."""
        self._last: tuple[float, float] | None = None
        self.value: float | None = None

    def add(self, stamp: float, yaw_rate: float) -> None:
        """One IMU message's stamp [s] and yaw rate [rad/s]."""
        last, self._last = self._last, (stamp, yaw_rate)
        if last is None or not stamp > last[0]:
            return
        dt = stamp - last[0]
        derivative = (yaw_rate - last[1]) / dt
        if self.value is None:
            self.value = derivative
        else:
            self.value += (1.0 - math.exp(-dt / TIME_CONSTANT)) * (derivative - self.value)
