"""``tire-eucb eval``: forces of one model at the operating points of a CSV file."""

from __future__ import annotations

import argparse
import sys

import numpy as np
from numpy.typing import NDArray

from tire_eucb.csv_table import Table, read_numeric_csv, write_csv_atomically
from tire_eucb.errors import InputDataError, UsageError
from tire_eucb.models.magic_formula import MagicFormulaTire
from tire_eucb.models.registry import (
    OperatingPoints,
    aligning_moment,
    aligning_moment_unavailable,
    evaluate,
    load_tire,
    model_names,
)
from tire_eucb.models.tyre_side import SIDES
from tire_eucb.output_rule import refuse_overwriting


def add_parser(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Register ``eval`` and its options."""
    parser = subparsers.add_parser(
        "eval",
        description="Read fz,kappa,alpha[,gamma,vx,p] (SI, ISO-W) and write the same rows with fx,fy added, "
        "and mz where the model gives an aligning moment with this tyre (mf with a .tir; eucb, eucb-dynamic with "
        "a tyre YAML that has 'a').",
    )
    parser.add_argument("--model", required=True, choices=model_names(), help="the tyre model")
    parser.add_argument("--tire", required=True, help="tyre YAML (brush family) or .tir (Magic Formula)")
    parser.add_argument(
        "--input",
        required=True,
        help="CSV with a header: fz,kappa,alpha and optionally gamma,vx,p "
        "(p: inflation pressure [Pa], Magic Formula only; default the .tir file's INFLPRES, else NOMPRES)",
    )
    parser.add_argument("--output", required=True, help="CSV to write: the input columns plus fx,fy[,mz]")
    parser.add_argument(
        "--side",
        choices=sorted(SIDES),
        help="the side of the car the tyre is mounted on; on the other side than its file describes (a .tir's "
        "TYRESIDE, a YAML's side, default left) the tyre is evaluated as its mirror image: alpha and gamma "
        "negated, fy and mz negated (default: the file's own side)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate and write the output file; raises TireEucbError on bad input or an output that is an input."""
    refuse_overwriting([("--output", args.output)], [("--input", args.input), ("--tire", args.tire)])
    table = read_numeric_csv(
        args.input, required=("fz", "kappa", "alpha"), optional=("gamma", "vx", "p"), nonnegative=("fz",)
    )
    c = table.columns
    if "p" in c and not (c["p"] > 0.0).all():
        row = int(np.argmax(c["p"] <= 0.0))
        raise InputDataError(
            f"{args.input}: line {table.lines[row]}, column 'p': {c['p'][row]:g} is not a pressure (> 0 Pa)"
        )
    tire = load_tire(args.tire)
    if "p" in c and not isinstance(tire, MagicFormulaTire):
        raise UsageError(
            f"{args.input}: column 'p' (inflation pressure) applies to a .tir tyre only, got {tire.source}"
        )
    points = OperatingPoints(
        kappa=c["kappa"],
        alpha=c["alpha"],
        fz=c["fz"],
        gamma=c.get("gamma", np.zeros_like(c["fz"])),
        vx=c.get("vx"),
        pressure=c.get("p"),
    )
    fx, fy = evaluate(args.model, tire, points, args.side)
    mz = aligning_moment(args.model, tire, points, args.side)
    results = {"fx": fx, "fy": fy} | ({} if mz is None else {"mz": np.broadcast_to(mz, fx.shape)})
    _refuse_non_finite(args.input, table, results, tire.source)
    rows = ([*row, *(f"{v:.10g}" for v in values)] for row, *values in zip(table.rows, *results.values(), strict=True))
    write_csv_atomically(args.output, [*table.header, *results], rows)
    notes = _notes_on_pressure_and_ranges(tire, table) if isinstance(tire, MagicFormulaTire) else []
    if (note := aligning_moment_unavailable(args.model, tire)) is not None:
        notes.append(note)
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    return 0


def _refuse_non_finite(path: str, table: Table, results: dict[str, NDArray[np.float64]], source: str) -> None:
    """Refuse a non-finite result at finite inputs (every input of the table is finite), naming the first."""
    for name, values in results.items():
        bad = ~np.isfinite(values)
        if bad.any():
            i = int(np.argmax(bad))
            inputs = ", ".join(f"{key} = {column[i]:g}" for key, column in table.columns.items())
            raise InputDataError(
                f"{path}: line {table.lines[i]}: {name} is {values[i]} at {inputs}: {source} gives no finite "
                f"value there (outside anything it describes; no output written)"
            )


def _notes_on_pressure_and_ranges(tire: MagicFormulaTire, table: Table) -> list[str]:
    """Notes: a p column the tyre has no terms for; points beyond a blank range (MFeval limits nothing there).

    A blank FZMAX, PRESMIN or PRESMAX limits nothing, as in MFeval, and the formulas then give
    any value, wrong signs included; the note flags loads above 3 FNOMIN and pressures outside
    0.3..3 NOMPRES (a TTC pressure in kPa, 97 for 97000 Pa, is the likely slip).
    """
    c, notes = table.columns, []
    if "p" in c and not tire.has_pressure_terms:
        notes.append(f"{tire.source} has no pressure terms (PP* all 0 or absent): the p column changes nothing")
    fnomin, nompres = tire.fnomin, tire.resolved["NOMPRES"]
    checks = [("FZMAX", "fz", c["fz"] > 3.0 * fnomin, f"above 3 FNOMIN = {3.0 * fnomin:g} N", "")]
    if "p" in c:
        checks += [
            ("PRESMIN", "p", c["p"] < 0.3 * nompres, f"below 0.3 NOMPRES = {0.3 * nompres:g} Pa", ": is it in kPa?"),
            ("PRESMAX", "p", c["p"] > 3.0 * nompres, f"above 3 NOMPRES = {3.0 * nompres:g} Pa", ""),
        ]
    for key, column, beyond, where, hint in checks:
        if key in tire.blank and beyond.any():
            i = int(np.argmax(beyond))
            notes.append(
                f"{tire.source}: {key} is blank, so nothing limits {column}: {int(beyond.sum())} point(s) {where}, "
                f"the first on line {table.lines[i]} ({column} = {c[column][i]:g}{hint}); "
                f"the forces there are the formulas unlimited, far from any fitted data"
            )
    return notes
