"""The estimator's files matching a simulation: vehicle YAML, EUCB tyre YAML, node parameters.

The EUCB tyre is identified from the true tyre's pure-slip curves with the
package's own fit (:func:`tire_eucb.identification.eucb_fit.fit_eucb`, as
``tire-eucb fit`` does): noise-free Magic Formula F_x(kappa) at alpha = 0 and
F_y(alpha) at kappa = 0 (:func:`mf_pure_fx`, :func:`mf_pure_fy`) at five loads
0.4-1.6 times the vehicle's mean static wheel load (what the car's wheels see from
hard braking to hard cornering), kappa and alpha up to 0.12 (about the peaks), at
20 m/s, with the lateral offsets (ply-steer, conicity). The nominal load of the result
is the mean static wheel load ``m g / 4``, so the file's mu_x, mu_y are the friction at
the load the car puts on a wheel. Deterministic (no noise, fixed starting values).

Why up to the peaks: an estimator lives below them (utilisation 0.3-0.9), where a
force error of a few percent reads as a friction error of tens of percent; past the
peak EUCB is flat and the Magic Formula falls, and fitting that part (to 0.3 and
0.25 rad) costs 5-10 % of force below the peak. With this range the EUCB forces of the
shipped MF 6.1 tyre are within -2..+2 % of the Magic Formula's for alpha in 0.02-0.15 rad
and -10..+1 % for kappa in 0.005-0.15 (the Magic Formula's F_x stays linear longer than
any brush curve); the identified mu_x, mu_y are about 0.9 and 0.98 of its peak values
at that load. That is why the simulator's truth is expressed in the EUCB friction
(:mod:`.truth_tire`).
"""

from __future__ import annotations

from dataclasses import fields, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import brentq

from tire_eucb.identification.eucb_fit import fit_eucb
from tire_eucb.identification.measurements import Measurements
from tire_eucb.models.brush_tire import BrushTire, write_brush_tire
from tire_eucb.models.magic_formula import MagicFormulaTire, mf_pure_fx, mf_pure_fy
from tire_eucb.pipeline.config import vehicle_parameters
from tire_eucb.pipeline.parameters import write_params_file
from tire_eucb.vehicle.loads import static_loads
from tire_eucb.vehicle.parameters import VehicleParameters
from tire_eucb.vehicle.wheels import Wheel

LOAD_FACTORS = (0.4, 0.7, 1.0, 1.3, 1.6)
"""Loads of the identification, in units of the mean static wheel load [-]."""
KAPPA_RANGE = 0.12
"""Largest |kappa| of the longitudinal curves [-]: about the peak of F_x."""
ALPHA_RANGE = 0.12
"""Largest |alpha| of the lateral curves [rad]: about the peak of F_y."""
SPEED = 20.0
"""Wheel-centre speed of the curves [m/s]."""
POINTS = 61
"""Points per curve."""


def nominal_load(vehicle: VehicleParameters) -> float:
    """Mean static wheel load ``m g / 4`` [N]."""
    return vehicle.weight / 4.0


@lru_cache(maxsize=8)
def identify_eucb(tire: MagicFormulaTire, fz_nominal: float) -> BrushTire:
    """EUCB tyre fitted to the pure-slip curves of ``tire`` up to their peaks (module docstring).

    Parameters
    ----------
    tire : MagicFormulaTire
        The true tyre, unscaled.
    fz_nominal : float
        Nominal load of the result [N].

    Returns
    -------
    BrushTire
        With its load laws (stiffness exponents, friction load sensitivity) and the
        lateral offsets (ply-steer, conicity).
    """
    loads = np.array(LOAD_FACTORS) * fz_nominal
    kappa = np.linspace(-KAPPA_RANGE, KAPPA_RANGE, POINTS)
    alpha = np.linspace(-ALPHA_RANGE, ALPHA_RANGE, POINTS)
    fz = np.repeat(loads, POINTS)
    kappa_all, alpha_all = np.tile(kappa, loads.size), np.tile(alpha, loads.size)
    zero, speed, no_pressure = np.zeros(fz.size), np.full(fz.size, SPEED), np.full(fz.size, np.nan)
    fx = mf_pure_fx(tire, kappa_all, fz, vx=SPEED)
    fy = mf_pure_fy(tire, alpha_all, fz, vx=SPEED)
    longitudinal = Measurements(fz, kappa_all, zero, zero, speed, no_pressure, fx, zero)
    lateral = Measurements(fz, zero, alpha_all, zero, speed, no_pressure, zero, fy)
    fit = fit_eucb(longitudinal, lateral, offsets=True, fz_nominal=fz_nominal)
    description = f"EUCB identified from the pure-slip curves of {Path(tire.source).name}"
    return replace(fit.tire, description=description, source="<identified>")


def free_rolling_slip(tire: MagicFormulaTire, fz: float) -> float:
    """The slip ratio kappa_0 at which the pure longitudinal force vanishes, at load ``fz`` [N].

    The Magic Formula's shifts S_Hx, S_Vx (4.E17), (4.E18) put the zero of F_x0 off
    kappa = 0. Solved by ``scipy.optimize.brentq`` in ``|kappa| <= 0.05``.
    """
    return float(brentq(lambda k: float(mf_pure_fx(tire, k, fz, vx=SPEED)), -0.05, 0.05, xtol=1e-12))


def estimator_vehicle(vehicle: VehicleParameters, tire: MagicFormulaTire) -> VehicleParameters:
    """The simulated vehicle as the estimator should know it: rolling radii of free rolling.

    A wheel rolls freely (F_x = 0) at ``Omega R_e = V (1 + kappa_0)``
    (:func:`free_rolling_slip` at the axle's static wheel load), so the radius that makes
    free rolling read as zero slip is ``R_e / (1 + kappa_0)``: what a rolling-radius
    calibration on a straight cruise measures, as production systems do.
    """
    loads = static_loads(vehicle)
    front = vehicle.wheel_radius_front / (1.0 + free_rolling_slip(tire, float(loads[Wheel.FL])))
    rear = vehicle.wheel_radius_rear / (1.0 + free_rolling_slip(tire, float(loads[Wheel.RL])))
    return replace(vehicle, wheel_radius_front=front, wheel_radius_rear=rear)


def tire_header(tire: MagicFormulaTire, vehicle: VehicleParameters) -> str:
    """Comment header of an identified tyre file: how it was made."""
    return (
        f"EUCB tyre identified from {Path(tire.source).name} by tire_eucb.simulation.estimator_files:\n"
        f"fit_eucb on noise-free Magic Formula pure-slip curves at loads {', '.join(map(str, LOAD_FACTORS))} x "
        f"{nominal_load(vehicle):.1f} N,\n"
        f"|kappa| <= {KAPPA_RANGE}, |alpha| <= {ALPHA_RANGE} rad, {SPEED} m/s, with the lateral offsets.\n"
        f"Vehicle: {vehicle.description or vehicle.source}. Regenerate rather than edit\n"
        "(the shipped file: tire_eucb.simulation.run.regenerate_shipped_tire())."
    )


def write_vehicle_file(vehicle: VehicleParameters, path: str | Path) -> None:
    """Write ``vehicle`` as a vehicle YAML that :func:`tire_eucb.vehicle.parameters.load_vehicle` reads back."""
    values = {f.name: getattr(vehicle, f.name) for f in fields(vehicle) if f.name != "source"}
    Path(path).write_text(yaml.safe_dump(values, sort_keys=False), encoding="utf-8")


def write_estimator_files(folder: str | Path, vehicle: VehicleParameters, tire: MagicFormulaTire) -> BrushTire:
    """Write ``vehicle.yaml``, ``tire.yaml`` and ``params.yaml`` (node parameters) into ``folder``.

    Parameters
    ----------
    folder : str or Path
        An existing folder (the bag's).
    vehicle : VehicleParameters
        The simulated vehicle (written with the free-rolling radii, :func:`estimator_vehicle`).
    tire : MagicFormulaTire
        The true tyre.

    Returns
    -------
    BrushTire
        The identified tyre written to ``tire.yaml``.
    """
    folder = Path(folder)
    eucb = write_identified_tire(folder / "tire.yaml", vehicle, tire)
    known = estimator_vehicle(vehicle, tire)
    write_vehicle_file(known, folder / "vehicle.yaml")
    write_params_file(folder / "params.yaml", {"tire_file": "tire.yaml", **vehicle_parameters(known)})
    return eucb


SHIPPED_TIRE = "config/tires/mf61_eucb.yaml"
"""The node's default tyre: EUCB identified from the shipped MF 6.1 file for the shipped passenger car."""


def write_identified_tire(path: str | Path, vehicle: VehicleParameters, tire: MagicFormulaTire) -> BrushTire:
    """Write the EUCB tyre identified from ``tire`` for ``vehicle`` (as ``config/tires/mf61_eucb.yaml`` is made).

    ``config/tires/mf61_eucb.yaml`` is regenerated, from the checkout, by::

        python -c "from tire_eucb.simulation.run import regenerate_shipped_tire; regenerate_shipped_tire()"
    """
    eucb = identify_eucb(tire, nominal_load(vehicle))
    write_brush_tire(eucb, path, header=tire_header(tire, vehicle))
    return eucb
