"""Without its gate and excitation rules, the filter's predict and update are filterpy's UKF.

The estimator writes the unscented predict and update out (vectorised model calls, the gate,
the excitation rule, the road rule), with filterpy's sigma points and ``unscented_transform``
as its mathematics. On a run where none of its rules acts (issue 18's off, :mod:`.plain_settings`; every
state observed: threshold 0; every innovation within the gate; no variance at its cap; sigma
points within the bounds) each step must give the x and P of filterpy 2.0's ``UnscentedKalmanFilter`` with the
same sigma points, the same process model (as ``fx``), Q, measurement model (as ``hx``) and R.
"""

from dataclasses import replace

import numpy as np
import pytest
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

from tire_eucb.estimation.covariance import upper_sqrt
from tire_eucb.estimation.measurement_model import StepContext
from tire_eucb.estimation.relaxation import RelaxedSlips
from tire_eucb.estimation.ukf import SIGMA_ALPHA, SIGMA_BETA, SIGMA_KAPPA, FrictionEstimator

from .driving import CAR, SETTINGS, TIRE, manoeuvre, measure
from .plain_settings import plain

DT = 0.01
TOLERANCE = 1e-12


def _measurement_function(x: np.ndarray, est: FrictionEstimator, context: StepContext) -> np.ndarray:
    """Filterpy's ``hx(x, **hx_args)``: one sigma point through the estimator's measurement model."""
    return est.model.predict(x, context)


CALIBRATION = {
    "per_side": True, "velocity_correlation": 0.0, "vx_std": 0.0, "vy_std": 0.0, "wheel_speed_std": 0.0,
    "yaw_rate_std": 0.0, "calibration_hold": False, "calibrate_stiffness": True, "calibrate_accel_bias": True,
    "calibrate_steer_offset": True, "stiffness_scale_std": 0.05, "accel_bias_std": 0.1, "steer_offset_std": 0.002,
}  # fmt: skip
"""Per-side friction with the calibration states of the unscented update, their rules off: held never
(``calibration_hold``), the stiffness scales observable at any slip (noise-free inputs). The radius
scales' kinematic update is a linear update of its own (:mod:`tire_eucb.estimation.rolling_radius`)."""


@pytest.mark.parametrize(
    "layout",
    [{"per_axle": False}, {"per_axle": True}, {"per_axle": False, "velocity_correlation": 1.0},
     {"per_axle": True, "velocity_correlation": 1.0}, CALIBRATION],
    ids=["vehicle", "axle", "vehicle-velocity", "axle-velocity", "side-calibration"],
)  # fmt: skip
def test_predict_and_update_equal_filterpys_ukf(layout):
    settings = plain(
        SETTINGS, excitation_threshold=0.0, gate_probability=0.999999, initial_std=0.1, velocity_correlation=0.0,
        relaxation_longitudinal=0.15, relaxation_lateral=0.4,
    )  # fmt: skip
    settings = replace(settings, **layout)
    est = FrictionEstimator(CAR, TIRE, settings)
    n = est.layout.size
    points = MerweScaledSigmaPoints(n, SIGMA_ALPHA, SIGMA_BETA, SIGMA_KAPPA, sqrt_method=upper_sqrt)
    ukf = UnscentedKalmanFilter(
        dim_x=n, dim_z=2, dt=DT, hx=_measurement_function, fx=est.process.transition, points=points,
        sqrt_fn=upper_sqrt,
    )  # fmt: skip
    ukf.x, ukf.P = est.x.copy(), est.P.copy()
    relaxed = RelaxedSlips(settings.relaxation_longitudinal, settings.relaxation_lateral)
    rng = np.random.default_rng(7)
    compared = {"predict": 0, "update": 0}
    for k in range(40):
        t = k * DT
        dt = DT if k else 0.0
        standstill = k % 10 == 5  # a predict alone
        motion = manoeuvre(0.6 + t, vx=0.5 if standstill else 20.0)  # from 0.6 s on: weaving and braking
        m = measure(*motion, 0.75, 0.6, rng, 0.05)
        context = est.model.prepare(m)
        report = est.step(t, m, context)
        ukf.Q = est.process.noise(dt)
        ukf.predict(dt=dt)
        assert (ukf.P.diagonal() < est.layout.variance).all() or k == 0  # no cap acts (P0 is at the caps)
        if standstill:
            assert report.standstill
            np.testing.assert_allclose(est.sigmas, ukf.sigmas_f, rtol=0, atol=TOLERANCE)
            compared["predict"] += 1
        else:
            assert report.updated and not report.gated and report.observed.all()
            assert (ukf.sigmas_f >= est.layout.lower).all() and (ukf.sigmas_f <= est.layout.upper).all()
            r = est._noise[len(context.z)] + context.noise
            relaxed_context = context._replace(slips=relaxed.step(context.slips, dt))
            ukf.update(context.z, R=r, est=est, context=relaxed_context)
            compared["update"] += 1
        if standstill:
            relaxed.step(context.slips, dt)
        np.testing.assert_allclose(est.x, ukf.x, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(est.P, ukf.P, rtol=0, atol=TOLERANCE)
    assert compared == {"predict": 4, "update": 36}
    assert np.abs(est.x[: est.layout.n_friction] - est.layout.prior[: est.layout.n_friction]).max() > 0.01  # it moved
    calibration = est.layout.calibration
    if calibration.any():  # the calibration states took part: they moved
        assert np.abs(est.x[calibration] - est.layout.prior[calibration]).min() > 1e-4
