"""The tyre models by name: the one table the command line, the fit and the filter read.

Each entry is a :class:`~tire_eucb.models.tire_model.TireModel`: a brush-family kernel of
the one signature ``(slips, fz, c) -> (fx, fy)`` and what it needs, or, for a model that is
no brush kernel, its own evaluation per kind of tyre file. With a tyre YAML
(:class:`BrushTire`) the brush family uses its parameters. With a ``.tir`` file the Magic
Formula is evaluated as such (``mf``), COMBINATOR reads its pure-slip curves from it, and
the other brush-family models use the Magic Formula's stiffness and friction at each point
(:func:`~tire_eucb.models.magic_formula.brush_equivalent.brush_equivalent`).
``eucb-dynamic`` needs the speed-dependent friction keys of a YAML file.

Adding a model: a module with its kernel (see :class:`~tire_eucb.models.tire_model.ForceKernel`),
and one line in :data:`MODELS` (doc/tyre_models.md). ``tire-eucb eval --model``, the ``force_model`` parameter
(with ``estimator=True``) and ``tire-eucb fit --model`` (with ``fitted_as``) offer it from here.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from tire_eucb.errors import UsageError
from tire_eucb.models.brush import aaucb_model, daucb_model, saucb_model
from tire_eucb.models.brush_moment import eucb_dynamic_moment_model, eucb_moment_model
from tire_eucb.models.brush_tire import BrushTire, load_brush_tire
from tire_eucb.models.combinator import combinator, combinator_forces
from tire_eucb.models.dugoff import dugoff_model, dugoff_modified_model
from tire_eucb.models.eucb import eucb_dynamic_model, eucb_model
from tire_eucb.models.magic_formula import (
    MagicFormulaTire,
    mf_aligning_moment,
    mf_forces,
    mf_pure_fx,
    mf_pure_fy,
    read_tir,
)
from tire_eucb.models.tire_model import FloatArray, Forces, OperatingPoints, Tire, TireModel

__all__ = [
    "MODELS",
    "TIRE_FILE_SUFFIXES",
    "OperatingPoints",
    "Tire",
    "TireModel",
    "aligning_moment",
    "aligning_moment_unavailable",
    "estimator_model_names",
    "evaluate",
    "fit_model_names",
    "load_tire",
    "model_names",
    "tire_model",
]


def _mf(tire: MagicFormulaTire, p: OperatingPoints) -> Forces:
    return mf_forces(tire, p.kappa, p.alpha, p.fz, gamma=p.gamma, vx=p.vx, pressure=p.pressure)


def _mf_mz(tire: MagicFormulaTire, p: OperatingPoints) -> FloatArray:
    return mf_aligning_moment(tire, p.kappa, p.alpha, p.fz, gamma=p.gamma, vx=p.vx, pressure=p.pressure)


def _combinator_brush(tire: BrushTire, p: OperatingPoints) -> Forces:
    return combinator(tire, p.kappa, p.alpha, p.fz, p.vx)


def _combinator_mf(tire: MagicFormulaTire, p: OperatingPoints) -> Forces:
    return combinator_forces(
        p.kappa,
        p.alpha,
        lambda k: mf_pure_fx(tire, k, p.fz, gamma=p.gamma, vx=p.vx, pressure=p.pressure),
        lambda a: mf_pure_fy(tire, a, p.fz, gamma=p.gamma, vx=p.vx, pressure=p.pressure),
    )


MODELS: dict[str, TireModel] = {
    m.name: m
    for m in (
        TireModel("eucb", eucb_model, eucb_moment_model, estimator=True, fitted_as=BrushTire),
        TireModel("eucb-dynamic", eucb_dynamic_model, eucb_dynamic_moment_model, speed_dependent=True,
                  fitted_as=BrushTire),
        TireModel("aaucb", aaucb_model),
        TireModel("saucb", saucb_model),
        TireModel("daucb", daucb_model, estimator=True),
        TireModel("combinator", on_yaml=_combinator_brush, on_tir=_combinator_mf),
        TireModel("dugoff", dugoff_model, estimator=True),
        TireModel("dugoff-modified", dugoff_modified_model),
        TireModel("mf", on_tir=_mf, moment_on_tir=_mf_mz, fitted_as=MagicFormulaTire),  # M_z: (4.E71), MFeval 4.3.1
    )
}  # fmt: skip
"""Every tyre model by name, in the order the command line lists them. ``eval`` and ``fit`` read their
``--model`` choices from it when their parser is built, the ``force_model`` parameter when
:mod:`tire_eucb.pipeline.parameters` is imported, and the filter looks its model up here."""

TIRE_FILE_SUFFIXES: dict[type[BrushTire] | type[MagicFormulaTire], tuple[str, ...]] = {
    BrushTire: (".yaml", ".yml"),
    MagicFormulaTire: (".tir",),
}
"""The file names of each kind of tyre file (what ``tire-eucb fit`` writes; :func:`load_tire` reads ``.tir``)."""


def model_names() -> tuple[str, ...]:
    """Every model name of ``tire-eucb eval --model``."""
    return tuple(MODELS)


def estimator_model_names() -> tuple[str, ...]:
    """The models the filter may use as its measurement model: the ``force_model`` parameter's choices."""
    return tuple(name for name, m in MODELS.items() if m.estimator)


def fit_model_names() -> tuple[str, ...]:
    """The models ``tire-eucb fit --model`` identifies."""
    return tuple(name for name, m in MODELS.items() if m.fitted_as is not None)


def tire_model(name: str) -> TireModel:
    """The model of this name.

    Raises
    ------
    UsageError
        For an unknown name; the message lists the known ones.
    """
    model = MODELS.get(name)
    if model is None:
        raise UsageError(f"unknown model {name!r} (choose from {', '.join(MODELS)})")
    return model


def load_tire(path: str | Path) -> Tire:
    """Read a tyre file: a ``.tir`` Magic Formula file, otherwise a brush-family YAML.

    Parameters
    ----------
    path : str or Path
        The tyre file.

    Returns
    -------
    BrushTire or MagicFormulaTire

    Raises
    ------
    TireFileError
        If the file is missing or invalid.
    """
    path = Path(path)
    return read_tir(path) if path.suffix.lower() == ".tir" else load_brush_tire(path)


def evaluate(model: str, tire: Tire, points: OperatingPoints, side: str | None = None) -> Forces:
    """Forces of the named model at the operating points.

    Parameters
    ----------
    model : str
        One of :func:`model_names`.
    tire : BrushTire or MagicFormulaTire
        The tyre; the model must accept its kind.
    points : OperatingPoints
        Where to evaluate.
    side : str, optional
        ``left`` or ``right``: the side of the car the tyre is mounted on; on the other side than
        its file's (``tire.side``) it is the mirror image (:mod:`tire_eucb.models.tyre_side`).
        None: the file's own side.

    Returns
    -------
    fx, fy : ndarray
        Forces [N], ISO-W.

    Raises
    ------
    UsageError
        For an unknown model name, or a model that cannot use this kind of tyre file.
    """
    points, sign = _mounted(tire, points, side)
    fx, fy = tire_model(model).forces(tire, points)
    return fx, fy if sign > 0 else -fy


def _mounted(tire: Tire, points: OperatingPoints, side: str | None) -> tuple[OperatingPoints, float]:
    """The points the file's tyre sees, and the sign of F_y and M_z: mirrored on the other side (tyre_side)."""
    if side is None or side == tire.side:
        return points, 1.0
    mirrored = -np.asarray(points.alpha, dtype=np.float64), -np.asarray(points.gamma, dtype=np.float64)
    return replace(points, alpha=mirrored[0], gamma=mirrored[1]), -1.0


def aligning_moment_unavailable(model: str, tire: Tire) -> str | None:
    """Why a model that can give M_z gives none with this tyre (a note for the user), else None."""
    entry = tire_model(model)
    if isinstance(tire, BrushTire) and entry.moment is not None and tire.a is None:
        return f"no mz: {tire.source} has no half contact length 'a' [m], which the aligning moment of {model} needs"
    if isinstance(tire, MagicFormulaTire) and entry.moment is not None and entry.moment_on_tir is None:
        return f"no mz: the aligning moment of {model} needs a tyre YAML with 'a'; with a .tir only mf gives one"
    return None


def aligning_moment(model: str, tire: Tire, points: OperatingPoints, side: str | None = None) -> FloatArray | None:
    """Aligning moment M_z of the named model at the operating points, where it gives one.

    Parameters
    ----------
    model : str
        One of :func:`model_names`.
    tire : BrushTire or MagicFormulaTire
        The tyre.
    points : OperatingPoints
        Where to evaluate.
    side : str, optional
        The side of the car the tyre is mounted on, as in :func:`evaluate`.

    Returns
    -------
    ndarray or None
        M_z [N m], ISO-W; None when this model gives no aligning moment with this kind of tyre file.
    """
    points, sign = _mounted(tire, points, side)
    mz = tire_model(model).aligning_moment(tire, points)
    return mz if mz is None or sign > 0 else -mz
