"""The estimator's files: the shipped identified tyre and the free-rolling radius."""

from dataclasses import fields, replace

import numpy as np
import pytest
from scipy.optimize import brentq

from tire_eucb.models.brush_tire import load_brush_tire
from tire_eucb.models.eucb import eucb
from tire_eucb.models.magic_formula import mf_pure_fx, mf_pure_fy
from tire_eucb.package_files import shipped_file
from tire_eucb.simulation.estimator_files import (
    SHIPPED_TIRE,
    estimator_vehicle,
    free_rolling_slip,
    identify_eucb,
    nominal_load,
    write_identified_tire,
)
from tire_eucb.simulation.run import default_tire, default_vehicle


def test_shipped_tire_regenerates_to_the_same_values(tmp_path):
    path = tmp_path / "mf61_eucb.yaml"
    write_identified_tire(path, default_vehicle(), default_tire())
    fresh, shipped = load_brush_tire(path), load_brush_tire(shipped_file(SHIPPED_TIRE))
    for f in fields(fresh):
        value = getattr(fresh, f.name)
        if isinstance(value, float):
            assert value == pytest.approx(getattr(shipped, f.name), rel=1e-6, abs=1e-9), f.name


def test_free_rolling_radius_gives_zero_force_at_zero_measured_slip():
    tire, car = default_tire(), default_vehicle()
    kappa0 = free_rolling_slip(tire, 4000.0)
    assert abs(float(mf_pure_fx(tire, kappa0, 4000.0, vx=20.0))) < 1e-6
    known = estimator_vehicle(car, tire)
    assert known.wheel_radius_front == pytest.approx(car.wheel_radius_front, rel=0.01)
    assert known.mass == car.mass


def _lateral_friction_reading(tire, eucb_tire, fz, utilisation):
    """The mu_y (over the file's) at which EUCB gives the Magic Formula's F_y at ``utilisation`` of its peak."""
    alpha = np.linspace(1e-4, 0.3, 3000)
    truth = np.abs(mf_pure_fy(tire, alpha, fz, vx=20.0))
    peak = int(np.argmax(truth))
    i = int(np.searchsorted(truth[: peak + 1] / truth[peak], utilisation))

    def excess(mu):
        return abs(float(eucb(replace(eucb_tire, mu_y=mu), 0.0, alpha[i], fz, 20.0)[1])) - truth[i]

    return brentq(excess, 0.05, 5.0) / eucb_tire.mu_y


def test_identified_lateral_friction_reading_is_close_in_the_observable_band():
    """The documented match: the friction read from a pure-slip point is within -12..+9 % for utilisation 0.4-1,
    and within 5 % at 0.4 for the loads of a cornering car's loaded wheels (0.7-1.3), where the force fit
    alone (stage 1) reads 8-13 % low: the refit is what this checks."""
    tire, car = default_tire(), default_vehicle()
    fz0 = nominal_load(car)
    eucb_tire = identify_eucb(tire, fz0)
    band = [
        _lateral_friction_reading(tire, eucb_tire, factor * fz0, u)
        for factor in (0.4, 0.7, 1.0, 1.3)
        for u in (0.4, 0.5, 0.7, 0.9, 0.99)
    ]
    assert min(band) > 0.87 and max(band) < 1.10
    low_end = [_lateral_friction_reading(tire, eucb_tire, factor * fz0, 0.4) for factor in (0.7, 1.0, 1.3)]
    np.testing.assert_allclose(low_end, 1.0, atol=0.05)


def test_identified_lateral_force_follows_the_magic_formula_below_the_peak():
    """The documented force match: EUCB F_y within 4 % of the Magic Formula's for alpha 0.02-0.08 rad, 8 % to 0.15."""
    tire, car = default_tire(), default_vehicle()
    eucb_tire = identify_eucb(tire, nominal_load(car))
    for alpha, tolerance in ((np.linspace(0.02, 0.08, 7), 0.04), (np.linspace(0.08, 0.15, 8), 0.08)):
        for fz in (2500.0, 3700.0, 5000.0):
            truth = mf_pure_fy(tire, alpha, fz, vx=20.0)
            model = eucb(eucb_tire, 0.0, alpha, fz, 20.0)[1]
            np.testing.assert_allclose(model, truth, rtol=tolerance)
