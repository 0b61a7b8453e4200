"""The estimator's files matching a simulation: vehicle YAML, EUCB tyre YAML, node parameters.

The EUCB tyre is identified from the true tyre's pure-slip curves in two stages.

1. The package's own fit (:func:`tire_eucb.identification.eucb_fit.fit_eucb`, as
   ``tire-eucb fit`` does): noise-free Magic Formula F_x(kappa) at alpha = 0 and
   F_y(alpha) at kappa = 0 (:func:`mf_pure_fx`, :func:`mf_pure_fy`) at five loads
   0.4-1.6 times the vehicle's mean static wheel load (what the car's wheels see from
   hard braking to hard cornering), kappa and alpha up to 0.12 (about the peaks), at
   20 m/s, with the offsets: the lateral ones (ply-steer, conicity) and the driving/braking
   asymmetry of the longitudinal friction (the Magic Formula's S_Vx). The nominal load of the result
   is the mean static wheel load ``m g / 4``, so the file's mu_x, mu_y are the friction at
   the load the car puts on a wheel. Past the peak EUCB is flat and the Magic Formula
   falls; fitting that part costs 5-10 % of force below the peak.
2. The lateral parameters (k_y, its load exponent, mu_y, its load sensitivity) refitted for
   friction estimation (:func:`refit_lateral_for_friction`): the force error the filter
   reads as friction, not the force error itself, is minimised over the band where
   friction is observable.

Why the second stage. A parabolic brush cannot follow the Magic Formula's shape: the
force fit leaves EUCB 5-7 % above the Magic Formula's F_y at utilisation 0.2-0.4 and
about 1 % below it at 0.6-0.8. A filter holding the curve reads a force ratio error
``r - 1`` as a friction error ``(r - 1) / e``, ``e = (mu / F) dF/dmu`` the friction
elasticity of the force, which is small below the peak (parabolic brush: 0.12 at
u = 0.3, 0.22 at 0.5, 0.62 at 0.9): 4 % of force at u = 0.3 is a third of mu. The refit
weights each residual by ``1 / (e F)``, so that its square is that friction error's, on
points spaced evenly in utilisation from :data:`FRICTION_BAND` to the peak. ``e`` is
the Magic Formula's own, from the similarity method (:mod:`.truth_tire`):
``F(s; lambda) = lambda F(s / lambda; 1)`` gives ``e = 1 - s F'(s) / F(s)`` at
lambda = 1, a property of the measured curve, not of the model being fitted. The
longitudinal channel keeps the force fit: its friction-equivalent refit was measured
worse (``mu_step`` and ``brake_low_mu``, measured while the brush's load exponent was
bounded at 1: the Magic Formula's K_x grows as F_z^1.17, so the refit traded load against
utilisation).

With the refit, the friction a filter reads from a pure-slip point of the shipped MF 6.1
tyre is within -12..+9 % of the truth for utilisation 0.4-1 of the peak at loads 0.4-1.3
(the force fit's: -18..+5 %); below 0.4 it reads low (the filter is frozen there,
:mod:`tire_eucb.estimation.excitation`). In force, EUCB F_y is then within -2..+4 % of the
Magic Formula's for alpha 0.02-0.08 rad and up to 8 % above it at the peak: there e ~ 1 and
8 % of force is about 6 % of friction, whereas 1-2 % of force at u = 0.4 was 8-13 %. The
identified mu_x (the mean of driving and braking) and mu_y are 0.99 and 1.04 of the Magic
Formula's peak values at the nominal load (driving 1.02, braking 0.97 of its peak in that
direction; the symmetric fit's mu_x was 0.91 of the driving peak and 1.01 of the braking one).
That is why the simulator's
truth is expressed in the EUCB friction (:mod:`.truth_tire`). Deterministic (no noise,
fixed starting values).
"""

from __future__ import annotations

from dataclasses import fields, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray
from scipy.optimize import brentq, least_squares

from tire_eucb.identification.eucb_fit import channel_parameters, fit_eucb
from tire_eucb.identification.measurements import Measurements
from tire_eucb.models.brush_tire import BrushTire, write_brush_tire
from tire_eucb.models.eucb import eucb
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
FRICTION_BAND = 0.4
"""Lowest utilisation of the lateral refit, as a share of the Magic Formula's peak at the load [-].

Where the loaded wheels of a car that excites the filter run (the vehicle's mean
utilisation is then about the excitation threshold's 0.3, :mod:`tire_eucb.estimation.excitation`,
and the outer wheels carry most of the force and the information). Lower, the refit
chases friction-equivalent errors where ``e`` < 0.15 and bends the curve off the peak
region: measured, from 0.3 the filter's reading of the double lane change is 17 % high;
0.4 and 0.45 give 1.0-1.04 and 0.131 / 0.081 RMSE (seeds 0, 1), 0.5 0.152 / 0.102."""
REFIT_GRID = 3000
"""Slip points of each curve from which the refit's points are picked [-]."""
REFIT_POINTS = 200
"""Points of the refit per curve, evenly spaced in utilisation [-]."""
REFIT_SLIP = 0.3
"""Largest |alpha| searched for the Magic Formula's peak [rad]."""


def nominal_load(vehicle: VehicleParameters) -> float:
    """Mean static wheel load ``m g / 4`` [N]."""
    return vehicle.weight / 4.0


@lru_cache(maxsize=8)
def identify_eucb(tire: MagicFormulaTire, fz_nominal: float) -> BrushTire:
    """EUCB tyre fitted to the pure-slip curves of ``tire`` up to their peaks, lateral refitted (module docstring).

    Parameters
    ----------
    tire : MagicFormulaTire
        The true tyre, unscaled.
    fz_nominal : float
        Nominal load of the result [N].

    Returns
    -------
    BrushTire
        With its load laws (stiffness exponents, friction load sensitivity), the
        lateral offsets (ply-steer, conicity) and the longitudinal friction asymmetry.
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
    refit = refit_lateral_for_friction(tire, fit.tire)
    return replace(refit, side=tire.side, description=description, source="<identified>")  # offsets of its side


def refit_lateral_for_friction(tire: MagicFormulaTire, start: BrushTire) -> BrushTire:
    """``start`` with k_y, its load exponent, mu_y and its load sensitivity refitted for friction (module docstring).

    Residual of a point ``(F_EUCB - F_MF) / (e |F_MF|)``, the friction error a filter reads
    from it, ``e = 1 - alpha F_MF'(alpha) / F_MF(alpha)`` (similarity), on
    :data:`REFIT_POINTS` points per curve evenly spaced in ``|F_MF| / max |F_MF|`` from
    :data:`FRICTION_BAND` to the peak, both signs of alpha, at the loads of
    :data:`LOAD_FACTORS`; ``scipy.optimize.least_squares`` (trust-region reflective,
    plain least squares: the data are noise-free) within the bounds of ``fit_eucb``, from
    ``start``. The lateral offsets stay those of ``start`` (they are set by small slips).

    Parameters
    ----------
    tire : MagicFormulaTire
        The true tyre, unscaled.
    start : BrushTire
        The force fit (:func:`identify_eucb`, stage 1).

    Returns
    -------
    BrushTire
    """
    alpha, fz, force, weight = [], [], [], []
    magnitude = np.linspace(1e-4, REFIT_SLIP, REFIT_GRID)
    targets = np.linspace(FRICTION_BAND, 1.0, REFIT_POINTS)
    for load in np.array(LOAD_FACTORS) * start.fz_nominal:
        for sign in (1.0, -1.0):
            slip = sign * magnitude
            signed = mf_pure_fy(tire, slip, load, vx=SPEED)
            f = np.abs(signed)
            peak = int(np.argmax(f))
            elasticity = 1.0 - magnitude * np.gradient(f, magnitude) / f
            pick = np.unique(np.searchsorted(f[: peak + 1] / f[peak], targets).clip(0, peak))
            alpha.append(slip[pick])
            fz.append(np.full(pick.size, load))
            force.append(signed[pick])
            weight.append(1.0 / (elasticity[pick] * f[pick]))
    alpha_all, fz_all, force_all, weight_all = map(np.concatenate, (alpha, fz, force, weight))
    parameters = channel_parameters("y", dynamic=False, offsets=False)
    keys = [p.key for p in parameters]
    lower, upper = np.array([p.lower for p in parameters]), np.array([p.upper for p in parameters])

    def with_values(x: NDArray[np.float64]) -> BrushTire:
        # Any: the keys are chosen at run time, so mypy cannot match them to BrushTire's float fields
        values: dict[str, Any] = {k: float(v) for k, v in zip(keys, x, strict=True)}
        return replace(start, **values)

    def residuals(x: NDArray[np.float64]) -> NDArray[np.float64]:
        weighted: NDArray[np.float64] = (
            eucb(with_values(x), 0.0, alpha_all, fz_all, SPEED)[1] - force_all
        ) * weight_all
        return weighted

    x0 = np.clip([getattr(start, k) for k in keys], lower, upper)
    result = least_squares(residuals, x0, bounds=(lower, upper), x_scale="jac", ftol=1e-12, xtol=1e-12, gtol=1e-12)
    return with_values(result.x)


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
        f"|kappa| <= {KAPPA_RANGE}, |alpha| <= {ALPHA_RANGE} rad, {SPEED} m/s, with the offsets;\n"
        f"lateral refitted on friction-equivalent residuals, utilisation {FRICTION_BAND} to the peak.\n"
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
