"""R adapted from the innovation statistics: covariance matching, bounded below by the configured R.

A consistent filter's innovations ``y = z - h(x)`` have the covariance it predicts,
``S = H P H^T + R``. The configured R is a guess (0.3 m/s^2 of accelerometer noise and
model error); a real car's IMU vibrates by 0.56-0.9 m/s^2, and a filter that takes that
for 0.3 trusts each step three times too much. Covariance matching (Mehra 1972, IEEE
TAC 17(5); Mohamed and Schwarz 1999, J. Geodesy 73, eq 20) estimates R from the
innovations themselves:

``R_hat = C_y - H P H^T``, ``C_y`` the mean of ``y y^T`` over a window,

here per channel (the diagonal: the channels' own noise, as :mod:`.excitation` reads
R), with ``H P H^T = S - R`` the state's share of the predicted covariance, and the
means exponentially weighted over ``window`` seconds (the memory of a first-order
low-pass, ``alpha = 1 - exp(-dt / window)``). The filter scales its R by

``s_k = clip((C_yk - mean(S_kk - R_kk)) / mean(R_kk), 1, MAX_SCALE)``,

never below the configured R (the scale is at least 1: an innovation smaller than
predicted says the model fits, not that the sensor got better) and at most
:data:`MAX_SCALE` times it. Each channel's scale multiplies its row and column of R by
``sqrt(s_k)``, so the correlations R holds are kept.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

MAX_SCALE = 100.0
"""Largest factor on a channel's variance [-]: a standard deviation ten times the configured one
(3 m/s^2 on the default 0.3), beyond any vibration; a larger mismatch is a fault, not noise."""


class InnovationStatistics:
    """Covariance matching of the innovations, per channel (module docstring).

    Parameters
    ----------
    window : float
        Memory of the exponentially weighted means [s], > 0.
    """

    def __init__(self, window: float) -> None:
        self.window = float(window)
        self.reset()

    def reset(self) -> None:
        """Forget the innovations seen: scale 1 until new ones come."""
        self._means: dict[int, FloatArray] = {}  # per number of channels: (C_y, mean(S - R), mean(R)) rows
        self._counts: dict[int, int] = {}

    def scale(self, n_channels: int) -> FloatArray:
        """Factor on each channel's variance, shape (n_channels,), in ``[1, MAX_SCALE]``."""
        means = self._means.get(n_channels)
        if means is None:
            return np.ones(n_channels)
        innovation, state_share, configured = means
        scale: FloatArray = np.clip((innovation - state_share) / configured, 1.0, MAX_SCALE)
        return scale

    def add(
        self, dt: float, innovation: FloatArray, covariance: FloatArray, noise: FloatArray, configured: FloatArray
    ) -> None:
        """Take one step's innovation into the means.

        Until a window's worth of steps has come, the means are the plain means of the steps
        so far (weight ``1 / k`` for the k-th), so that the first seconds are matched as well
        as the later ones; then the exponential weight.

        Parameters
        ----------
        dt : float
            Time since the last step [s].
        innovation : ndarray
            ``y``, shape (n,).
        covariance : ndarray
            Its predicted covariance S, shape (n, n).
        noise : ndarray
            The R in that S (the scaled one), shape (n, n).
        configured : ndarray
            The configured R of the step, before the scale, shape (n, n).
        """
        state_share = covariance.diagonal() - noise.diagonal()
        sample = np.array([innovation * innovation, state_share, configured.diagonal()])
        n = len(innovation)
        count = self._counts[n] = self._counts.get(n, 0) + 1
        means = self._means.setdefault(n, sample)
        means += max(1.0 - math.exp(-dt / self.window), 1.0 / count) * (sample - means)
