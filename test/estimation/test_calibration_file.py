"""The calibration file: round trip, its prior's age, one-line errors, another car's file refused."""

import datetime as dt
from dataclasses import replace

import pytest

from tire_eucb.errors import CalibrationFileError
from tire_eucb.estimation.calibration_file import FORMAT, digest, read_calibration, write_calibration
from tire_eucb.estimation.settings import EstimatorSettings
from tire_eucb.estimation.state import state_layout

from .driving import CAR, TIRE

STATES = {"radius_scale_front": (0.9902, 0.0004), "radius_scale_rear": (0.9911, 0.0005), "accel_bias_x": (0.12, 0.03)}
LEARNED = dt.datetime(2026, 12, 18, 16, 30, tzinfo=dt.UTC)


def test_a_written_file_reads_back(tmp_path):
    path = tmp_path / "calibration.yaml"
    write_calibration(path, STATES, CAR, TIRE, LEARNED)
    text = path.read_text()
    assert text.startswith(f"format: {FORMAT}\n") and "learned: '2026-12-18T16:30:00Z'" in text
    calibration = read_calibration(path, CAR, TIRE)
    assert calibration.states == STATES
    assert calibration.learned == LEARNED
    assert (calibration.vehicle, calibration.tire) == (digest(CAR), digest(TIRE))


def test_the_prior_of_an_old_file_is_wider_by_its_random_walk(tmp_path):
    path = tmp_path / "calibration.yaml"
    write_calibration(path, STATES, CAR, TIRE, LEARNED)
    settings = EstimatorSettings(calibrate_radius=True, calibrate_accel_bias=True)
    calibration = read_calibration(path, CAR, TIRE)
    fresh = calibration.prior(settings, LEARNED)
    assert fresh == STATES
    day = calibration.prior(settings, LEARNED + dt.timedelta(hours=1))
    value, std = day["radius_scale_front"]
    assert value == 0.9902
    assert std == pytest.approx((0.0004**2 + settings.radius_scale_random_walk**2 * 3600) ** 0.5)
    year = calibration.prior(settings, LEARNED + dt.timedelta(days=365))
    assert year["accel_bias_x"][1] == settings.accel_bias_std  # capped at the settings' prior
    layout = state_layout(settings, day)
    assert layout.prior[layout.index("radius_scale_front")] == 0.9902
    assert layout.covariance[layout.index("radius_scale_front")].max() == pytest.approx(std**2)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("format: something else\n", "not a calibration file (format must be 'tire_eucb calibration 1'"),
        ("[1, 2\n", "not valid YAML"),
        (f"format: {FORMAT}\nvehicle: x\n", "missing key 'tire'"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: 2026-12-18T16:30:00Z\nstates: {{}}\nextra: 1\n",
         "unknown key 'extra'"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: yesterday\nstates: {{}}\n", "not an ISO 8601 time"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: 2026-12-18T16:30:00Z\n"
         "states: {mu_x: {value: 1, std: 1}}\n", "unknown state 'mu_x'"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: 2026-12-18T16:30:00Z\n"
         "states: {radius_scale_front: {value: .nan, std: 0.1}}\n", "value must be a finite number"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: 2026-12-18T16:30:00Z\n"
         "states: {radius_scale_front: {value: 1.0, std: 0}}\n", "std must be > 0"),
        (f"format: {FORMAT}\nvehicle: V\ntire: T\nlearned: 2026-12-18T16:30:00Z\n"
         "states: {radius_scale_front: {value: 5.0, std: 0.1}}\n", "value 5.0 is outside the state's bounds"),
    ],
)  # fmt: skip
def test_a_broken_file_is_one_line(tmp_path, text, message):
    path = tmp_path / "calibration.yaml"
    text = text.replace("vehicle: V", f"vehicle: {digest(CAR)}").replace("tire: T", f"tire: {digest(TIRE)}")
    path.write_text(text)
    with pytest.raises(CalibrationFileError) as err:
        read_calibration(path, CAR, TIRE)
    assert message in str(err.value) and str(path) in str(err.value) and "\n" not in str(err.value)


def test_another_cars_file_is_refused(tmp_path):
    path = tmp_path / "calibration.yaml"
    write_calibration(path, STATES, CAR, TIRE, LEARNED)
    with pytest.raises(CalibrationFileError, match="learned on another vehicle"):
        read_calibration(path, replace(CAR, wheel_radius_front=0.35), TIRE)
    with pytest.raises(CalibrationFileError, match="learned on another tyre"):
        read_calibration(path, CAR, replace(TIRE, kx=1.1 * TIRE.kx))
