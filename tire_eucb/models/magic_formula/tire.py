"""The Magic Formula parameter set: an immutable, validated tyre."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from tire_eucb.errors import TireFileError
from tire_eucb.models.magic_formula.coefficients import (
    COEFFICIENTS,
    DEFAULTS,
    ESSENTIAL,
    FITTING_TYPES,
    KAPPA_INDUCED_PEAK,
    KAPPA_INDUCED_SHAPE,
    POSITIVE,
    RANGES,
    SI_UNITS,
    neutral_value,
    pressure_terms,
)
from tire_eucb.models.magic_formula.limits import OperatingPoint
from tire_eucb.models.magic_formula.pure import load_terms, pure_lateral, pure_longitudinal
from tire_eucb.models.tyre_side import DEFAULT_SIDE, SIDES

_FORCE_OF_SECTION = {
    "LONGITUDINAL_COEFFICIENTS": "F_x",
    "LATERAL_COEFFICIENTS": "F_y",
    "ALIGNING_COEFFICIENTS": "M_z",
}


@dataclass(frozen=True)
class TirOrigin:
    """Where the entries of a tyre came from, for messages and for writing.

    Parameters
    ----------
    path : str or None
        The ``.tir`` file read, or None for a tyre built in code.
    numeric : Mapping[str, tuple[str, int]]
        Numeric key -> (section, line number); line 0 means "set in code".
    text : Mapping[str, tuple[str, int]]
        Text key -> (section, line number).
    sections : frozenset of str
        Names of the sections the file has (upper case); empty for a tyre built in code.
    """

    path: str | None = None
    numeric: Mapping[str, tuple[str, int]] = field(default_factory=dict)
    text: Mapping[str, tuple[str, int]] = field(default_factory=dict)
    sections: frozenset[str] = frozenset()


@dataclass(frozen=True, repr=False)
class MagicFormulaTire:
    """A Magic Formula 5.2 / 6.1 / 6.2 tyre property set, validated once.

    Build one with :func:`~tire_eucb.models.magic_formula.read_tir`, or directly
    from numeric entries. Two tyres are equal when their entries are equal;
    where they were read from does not matter.

    Parameters
    ----------
    values : Mapping[str, float]
        Numeric entries as given (keys in any case; stored upper case). Keys the
        model does not use are kept. Missing optional coefficients take
        MFeval's defaults (see :mod:`.coefficients`).
    texts : Mapping[str, str], optional
        Text entries (FILE_TYPE, units, TYRESIDE, ...), kept for writing.
    origin : TirOrigin, optional
        File, sections and line numbers of the entries.
    blank : frozenset of str, optional
        Numeric keys the file gives with a blank value (``PRESMIN =``) and no
        value elsewhere. What a blank means is decided per key
        (doc/tir_files.md): a blank range limits nothing, a blank INFLPRES
        means NOMPRES, a blank VXLOW turns the low-speed reduction off, a
        blank coefficient with a neutral value (0 for a shift or variation, 1
        for a scaling factor) takes it, and any other blank key the forces use
        is refused.

    Raises
    ------
    TireFileError
        One error listing every problem: a missing essential key (FITTYP,
        FNOMIN, UNLOADED_RADIUS), an unsupported FITTYP, a non-finite value,
        a non-positive FNOMIN, UNLOADED_RADIUS, INFLPRES,
        NOMPRES, LFZO, FZMAX or LONGVL, a force of the wrong sign at FNOMIN
        (peak D_x or D_y <= 0, C D <= 0, slip stiffness K_xk <= 0 or cornering
        stiffness K_ya >= 0, ISO-W), a negative VXLOW,
        an inverted range, a blank key the forces need, or a non-SI unit.
    """

    values: Mapping[str, float]
    texts: Mapping[str, str] = field(default_factory=dict)
    origin: TirOrigin | None = field(default=None, compare=False)
    blank: frozenset[str] = frozenset()
    _resolved: Mapping[str, float] = field(init=False, compare=False)

    def __post_init__(self) -> None:
        """Normalise the keys, validate, and resolve the defaults once."""
        origin = self.origin if self.origin is not None else TirOrigin()
        problems: list[str] = []
        values: dict[str, float] = {}
        for key, value in self.values.items():
            name = str(key).strip().upper()
            try:
                number = float(value)
            except (TypeError, ValueError):
                problems.append(_where(origin, name) + f"{value!r} is not a number")
                continue
            if not math.isfinite(number):
                problems.append(_where(origin, name) + f"{value!r} is not finite")
            values[name] = number
        texts = {str(k).strip().upper(): str(v) for k, v in self.texts.items()}
        blank = frozenset(str(k).strip().upper() for k in self.blank).difference(values)
        problems += check_entries(values, texts, origin, blank)
        if problems:
            # Each message names the file already (see _where); a tyre set in code has none.
            prefix = "" if origin.path is not None else "(tyre set in code): "
            raise TireFileError(f"invalid Magic Formula tyre: {prefix}" + "; ".join(problems))
        object.__setattr__(self, "values", MappingProxyType(values))
        object.__setattr__(self, "texts", MappingProxyType(texts))
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "blank", blank)
        object.__setattr__(self, "_resolved", MappingProxyType(resolve(values, blank)))

    def __hash__(self) -> int:
        """Hash of the entries (consistent with ``==``)."""
        return hash((tuple(sorted(self.values.items())), tuple(sorted(self.texts.items())), self.blank))

    def __reduce__(
        self,
    ) -> tuple[type[MagicFormulaTire], tuple[dict[str, float], dict[str, str], TirOrigin, frozenset[str]]]:
        """Pickle support (the read-only mapping views are not picklable)."""
        origin = self.origin if self.origin is not None else TirOrigin()
        return (type(self), (dict(self.values), dict(self.texts), origin, self.blank))

    def __repr__(self) -> str:
        """Short form: version, nominal load, radius and file."""
        return (
            f"MagicFormulaTire(fitting_type={self.fitting_type!r}, "
            f"fnomin={self.fnomin!r}, unloaded_radius={self.unloaded_radius!r}, "
            f"path={self.origin.path if self.origin else None!r})"
        )

    @property
    def fitting_type(self) -> str:
        """Magic Formula version, ``"5.2"``, ``"6.1"`` or ``"6.2"``."""
        return FITTING_TYPES[int(self._resolved["FITTYP"])]

    @property
    def is_mf52(self) -> bool:
        """True for an MF 5.2 file (FITTYP 6 or 21)."""
        return self.fitting_type == "5.2"

    @property
    def source(self) -> str:
        """Where the tyre came from (the file path), for messages."""
        path = self.origin.path if self.origin is not None else None
        return "(tyre set in code)" if path is None else str(path)

    @property
    def side(self) -> str:
        """``left`` or ``right``: the side the file describes, its TYRESIDE (absent or blank: LEFT, MFeval's readTIR).

        A tyre on the other side is the mirror image (:mod:`tire_eucb.models.tyre_side`).
        """
        return self.texts.get("TYRESIDE", "").strip().lower() or DEFAULT_SIDE

    @property
    def fnomin(self) -> float:
        """Nominal wheel load FNOMIN [N]."""
        return self._resolved["FNOMIN"]

    @property
    def longvl(self) -> float:
        """Reference speed LONGVL [m/s], the default ``vx`` of the force functions."""
        return self._resolved["LONGVL"]

    @property
    def unloaded_radius(self) -> float:
        """Free tyre radius UNLOADED_RADIUS [m]."""
        return self._resolved["UNLOADED_RADIUS"]

    @property
    def resolved(self) -> Mapping[str, float]:
        """Every numeric coefficient: the file's entries over MFeval's defaults, blanks decided."""
        return self._resolved

    @property
    def default_pressure(self) -> float | None:
        """The pressure of a point given without one [Pa]: INFLPRES, else NOMPRES; None if neither has a value.

        With None the forces are evaluated at the nominal pressure (dpi = 0, (4.E2b)).
        """
        return self.values.get("INFLPRES", self.values.get("NOMPRES"))

    @property
    def has_pressure_terms(self) -> bool:
        """True when a pressure coefficient (PPX1 .. PPZ2, (4.E2b)) is not 0: a given pressure changes something."""
        return any(self._resolved[key] != 0.0 for key in pressure_terms())

    @property
    def pressure_note(self) -> str | None:
        """A one-line note when the file gives no default pressure and its pressure terms are not 0, else None."""
        if self.default_pressure is not None:
            return None
        used = [key for key in pressure_terms() if self._resolved[key] != 0.0]
        if not used:
            return None
        return (
            f"{self.source}: neither INFLPRES nor NOMPRES has a value, so a point without its own pressure "
            f"is evaluated at the nominal pressure (no effect of {', '.join(used)}); a given pressure is "
            f"taken relative to NOMPRES = {self._resolved['NOMPRES']:g} Pa"
        )

    def coefficient(self, name: str) -> float:
        """Value of one coefficient, the default if the file leaves it out.

        Parameters
        ----------
        name : str
            Key, any case (``"PDX1"``, ``"lmux"``).

        Returns
        -------
        float
            The value, in the file's (SI) units.

        Raises
        ------
        KeyError
            If the key is neither in the file nor a coefficient of the model.
        """
        key = name.strip().upper()
        try:
            return self._resolved[key]
        except KeyError:
            raise KeyError(
                f"{name!r} is neither in this tyre's file nor a coefficient of the Magic Formula force model"
            ) from None

    def with_coefficients(self, **changes: float) -> MagicFormulaTire:
        """Return a new tyre with some coefficients replaced or added.

        Parameters
        ----------
        **changes : float
            ``KEY=value`` pairs, any case (``LMUX=0.9``, ``pdx1=1.2``).

        Returns
        -------
        MagicFormulaTire
            A validated copy; this tyre is unchanged.

        Raises
        ------
        TireFileError
            If the changed set is invalid (see the class).
        """
        upper = {key.upper(): value for key, value in changes.items()}
        values = {**self.values, **upper}
        origin = self.origin if self.origin is not None else TirOrigin()
        numeric = dict(origin.numeric)
        for key in upper:
            section = numeric[key][0] if key in numeric else ""
            numeric[key] = (section, 0)
        new_origin = TirOrigin(path=origin.path, numeric=numeric, text=origin.text, sections=origin.sections)
        return MagicFormulaTire(values=values, texts=self.texts, origin=new_origin, blank=self.blank.difference(upper))


def _where(origin: TirOrigin, key: str, *, text: bool = False) -> str:
    """Prefix naming file, line and key for a message."""
    entries = origin.text if text else origin.numeric
    line = entries.get(key, ("", -1))[1]
    path = origin.path if origin.path is not None else "(set in code)"
    if line > 0:
        place = f"line {line}"
    elif line == 0 or origin.path is None:
        place = "set in code"
    else:
        place = "no line"
    return f"{path}, {place}: {key}: "


_LOWER_LIMITS = frozenset(low for low, _ in RANGES)
_UPPER_LIMITS = frozenset(high for _, high in RANGES)


def resolve(values: Mapping[str, float], blank: frozenset[str] = frozenset()) -> dict[str, float]:
    """Every coefficient the model reads: the entries over MFeval's defaults, blanks decided.

    A blank range limit is no limit (MFeval reads it as NaN, and no comparison with NaN
    saturates); a blank VXLOW turns the low-speed reduction off (the same reason); INFLPRES
    is the file's INFLPRES, else its NOMPRES (blank or absent INFLPRES: no pressure effect).
    A blank NOMPRES (allowed only when every pressure term is 0) is set to that pressure.
    Other blank keys keep their default, which :func:`check_entries` allows only where it is
    neutral.

    Parameters
    ----------
    values : Mapping[str, float]
        Numeric entries, upper-case keys.
    blank : frozenset of str
        Keys given blank.

    Returns
    -------
    dict[str, float]
        Key -> value.
    """
    resolved = dict(DEFAULTS)
    for key in blank:
        if key in _LOWER_LIMITS:
            resolved[key] = -math.inf
        elif key in _UPPER_LIMITS:
            resolved[key] = math.inf
        elif key == "VXLOW":
            resolved[key] = 0.0
    resolved.update(values)
    default_pressure = values.get("INFLPRES", values.get("NOMPRES"))
    if "NOMPRES" in blank and "NOMPRES" not in values and default_pressure is not None:
        resolved["NOMPRES"] = default_pressure
    resolved["INFLPRES"] = resolved["NOMPRES"] if default_pressure is None else default_pressure
    return resolved


def _blank_problem(key: str, resolved: Mapping[str, float]) -> str | None:
    """Why a blank key cannot be used, or None if a blank is fine (module-level rules in :func:`resolve`)."""
    if key in ESSENTIAL or key in _LOWER_LIMITS or key in _UPPER_LIMITS or key in ("INFLPRES", "VXLOW"):
        return None  # essential keys are reported as missing or blank
    if key == "LONGVL":
        return "blank, but it is the speed of every point given without one (MFeval reads a blank as NaN)"
    if key == "NOMPRES":
        used = [name for name in pressure_terms() if resolved[name] != 0.0]
        return f"blank, but {', '.join(used)} need it as the reference pressure (4.E2b)" if used else None
    row = COEFFICIENTS.get(key)
    if row is None or neutral_value(key) is not None:
        return None
    if key in KAPPA_INDUCED_SHAPE and all(resolved[name] == 0.0 for name in KAPPA_INDUCED_PEAK):
        return None
    force = _FORCE_OF_SECTION.get(row.section, "the forces")
    return (
        f"blank, but it enters {force} and has no neutral value "
        f"(MFeval reads a blank as NaN; its default for a missing key is {row.default:g})"
    )


def check_entries(
    values: dict[str, float], texts: dict[str, str], origin: TirOrigin, blank: frozenset[str] = frozenset()
) -> list[str]:
    """Every problem of a set of numeric and text entries, one message each.

    Parameters
    ----------
    values : dict[str, float]
        Numeric entries, upper-case keys, finite.
    texts : dict[str, str]
        Text entries, upper-case keys.
    origin : TirOrigin
        Where they came from, to name file and line.
    blank : frozenset of str, optional
        Keys given blank (and not given a value elsewhere).

    Returns
    -------
    list[str]
        Messages ``"<file>, line <n>: <KEY>: <problem>"``; empty if valid.
    """
    problems = [_where(origin, key) + "essential key missing or blank" for key in ESSENTIAL if key not in values]
    resolved = resolve(values, blank)
    for key in sorted(blank, key=lambda name: origin.numeric.get(name, ("", 0))[1]):
        reason = _blank_problem(key, resolved)
        if reason is not None:
            problems.append(_where(origin, key) + reason)
    fittyp = values.get("FITTYP")
    if fittyp is not None and (not fittyp.is_integer() or int(fittyp) not in FITTING_TYPES):
        shown = int(fittyp) if fittyp.is_integer() else fittyp
        problems.append(
            _where(origin, "FITTYP") + f"value {shown} is not supported (6 or 21 = MF 5.2, 61 = MF 6.1, 62 = MF 6.2)"
        )
    problems += [
        _where(origin, key) + f"must be > 0, got {resolved[key]!r}"
        for key in POSITIVE
        if key in resolved and math.isfinite(resolved[key]) and resolved[key] <= 0
    ]
    problems += _sign_problems(resolved, origin)
    if resolved["VXLOW"] < 0:
        problems.append(_where(origin, "VXLOW") + f"must be >= 0, got {resolved['VXLOW']!r}")
    problems += [
        _where(origin, high) + f"{low} = {resolved[low]!r} > {high} = {resolved[high]!r}"
        for low, high in RANGES
        if resolved[low] > resolved[high]
    ]
    side = texts.get("TYRESIDE")
    if side is not None and side.strip() and side.strip().lower() not in SIDES:  # a blank one: not given
        problems.append(
            _where(origin, "TYRESIDE", text=True)
            + f"{side!r} is not a side: 'LEFT' or 'RIGHT' (the side the file describes; doc/tir_files.md)"
        )
    for key, accepted in SI_UNITS.items():
        unit = texts.get(key)
        if unit is not None and unit.strip().lower() not in accepted:
            problems.append(
                _where(origin, key, text=True)
                + f"unit {unit!r} is not supported: SI units only ({key} = {accepted[0]!r})"
            )
    return problems


def _sign_problems(resolved: Mapping[str, float], origin: TirOrigin) -> list[str]:
    """The signs the forces depend on, at FNOMIN, dpi = 0, gamma = 0, kappa = alpha = 0 (ISO-W).

    A single coefficient's sign decides nothing: sin and atan are odd, so flipping PKY1 and
    PKY2 together leaves K_ya (4.E25) unchanged, and D sin(C atan(B x)) with B = K / (C D)
    (4.E16, 4.E26) is unchanged when C and D flip together. What is checked is what the signs
    control, with the package's own formulas (scaling factors included): the peaks D_x, D_y > 0
    (4.E12, 4.E22; the normalisation of every real file), C D > 0 (the curve keeps the sign of
    its slope up to the peak), K_xk > 0 (4.E15: F_x pushes forward at positive slip) and
    K_ya < 0 (4.E25: in ISO-W, F_y opposes a positive slip angle).
    """
    fnomin, lfzo = resolved.get("FNOMIN", math.nan), resolved["LFZO"]
    if not (fnomin > 0 and lfzo > 0):
        return []  # reported as missing or not positive
    zero = np.zeros(())
    point = OperatingPoint(
        kappa=zero,
        alpha=zero,
        gamma=zero,
        fz=np.asarray(fnomin),
        dpi=zero,
        vx=np.asarray(resolved["LONGVL"]),
        low_speed=None,
        invalid=np.zeros((), dtype=np.bool_),
        lifted=np.zeros((), dtype=np.bool_),
        shape=(),
    )
    with np.errstate(all="ignore"):
        load = load_terms(resolved, point)
        x = pure_longitudinal(resolved, point, load)
        y = pure_lateral(resolved, point, load, mf52=resolved.get("FITTYP") in (6.0, 21.0))
    d_x, d_y = float(x.mu_x) * fnomin, float(y.mu_y) * fnomin  # (4.E12), (4.E22)
    c_x, c_y = resolved["PCX1"] * resolved["LCX"], y.c_y  # (4.E11), (4.E21)
    # LMUX = 0 or LMUY = 0 switches that force off (D = 0, the force 0): its peak is not checked;
    # C D is checked where the peak is right (then its sign is the sign of C).
    on_x, on_y = resolved["LMUX"] != 0.0, resolved["LMUY"] != 0.0
    checks = (
        ("PDX1", "peak D_x = mu_x FNOMIN (PDX1, LMUX)", d_x, d_x > 0 or not on_x, "> 0"),
        ("PCX1", "C_x D_x (C_x = PCX1 LCX)", c_x * d_x, c_x * d_x > 0 or not (on_x and d_x > 0), "> 0"),
        ("PKX1", "slip stiffness K_xk (PKX1, LKX)", float(x.k_xk), float(x.k_xk) > 0, "> 0"),
        ("PDY1", "peak D_y = mu_y FNOMIN (PDY1, LMUY)", d_y, d_y > 0 or not on_y, "> 0"),
        ("PCY1", "C_y D_y (C_y = PCY1 LCY)", c_y * d_y, c_y * d_y > 0 or not (on_y and d_y > 0), "> 0"),
        ("PKY2", "PKY2, which divides Fz in K_ya (4.E25),", resolved["PKY2"], resolved["PKY2"] != 0, "!= 0"),
        ("PKY1", "cornering stiffness K_ya (PKY1, PKY2, PKY4, LKY)", float(y.k_ya), float(y.k_ya) < 0, "< 0"),
    )
    return [
        _where(origin, key) + f"{what} at FNOMIN is {value:.6g}, must be {bound} (ISO-W; doc/tir_files.md)"
        for key, what, value, good, bound in checks
        if not good
    ]
