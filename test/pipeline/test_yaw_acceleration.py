"""The yaw acceleration from the gyro: a yaw-rate ramp's slope, through its low-pass; in the filter's measurement."""

import math

import pytest

from tire_eucb.pipeline.config import pipeline_config
from tire_eucb.pipeline.inputs import ImuInput, JointStateInput, OdometryInput
from tire_eucb.pipeline.pipeline import Pipeline
from tire_eucb.pipeline.yaw_acceleration import TIME_CONSTANT, YawAcceleration


def test_a_yaw_rate_ramp_gives_its_slope_and_a_step_is_low_passed():
    yaw = YawAcceleration()
    yaw.add(0.0, 0.1)
    assert yaw.value is None
    for k in range(1, 50):
        yaw.add(0.01 * k, 0.1 + 0.3 * 0.01 * k)  # 0.3 rad/s^2
    assert yaw.value == pytest.approx(0.3, rel=1e-9)
    yaw.add(0.50, 0.1 + 0.3 * 0.49)  # the ramp stops: the derivative is 0, one step of the low-pass
    assert yaw.value == pytest.approx(0.3 * math.exp(-0.01 / TIME_CONSTANT), rel=1e-9)
    yaw.add(0.50, 5.0)  # a repeated stamp: ignored
    assert yaw.value == pytest.approx(0.3 * math.exp(-0.01 / TIME_CONSTANT), rel=1e-9)


@pytest.mark.parametrize("on", [False, True])
def test_the_filter_gets_the_yaw_acceleration_when_the_setting_says_so(on):
    pipeline = Pipeline(pipeline_config({"estimator.yaw_acceleration_channel": on}))
    names = ["wheel_fl_joint", "wheel_fr_joint", "wheel_rl_joint", "wheel_rr_joint", "steer_fl_joint",
             "steer_fr_joint"]  # fmt: skip
    for k in range(5):
        t = 100.0 + 0.01 * k
        pipeline.process(OdometryInput(t, 20.0, 0.0, 0.1 + 0.2 * 0.01 * k))
        pipeline.process(ImuInput(t, 0.0, 2.0, 0.1 + 0.2 * 0.01 * k))
        pipeline.process(JointStateInput(t, names, [0.0] * 6, [64.5] * 4 + [0.0, 0.0]))
    report = pipeline.latest_estimate
    assert report is not None
    assert report.innovation.size == (3 if on else 2)  # (a_x, a_y[, yaw acceleration])
