"""Parameters of the brush-model family (EUCB, AAUCB, SAUCB, DAUCB, Dugoff, COMBINATOR).

A tyre is a frozen :class:`BrushTire`, validated once on construction and read
from a YAML file by :func:`load_brush_tire`. The file's core keys are the paper's
symbols (``kx, ky, mu_x, mu_y, fz_nominal``); everything else is optional.

Optional keys
-------------
``mu_sx, mu_sy, h_x, h_y, v_mx, v_my``
    Speed-dependent friction, eq (30): static coefficients [-], shape factors [-]
    and the sliding speeds of the log-curve [m/s]. All six or none. With them,
    ``mu_x, mu_y`` are the dynamic (high sliding speed) values mu_dx, mu_dy, and the
    constant-friction models (eucb, the reference brush models, Dugoff) use the
    static ones, the friction limit.
``kx_load_exponent, ky_load_exponent`` (default 0, range [0, 1.5])
    Stiffness load dependence ``k(F_z) = k (F_z / F_z0)^n``. The brush model's
    ``k = 2 c a^2`` grows linearly with load when the contact length ``2a`` grows as
    its square root (n = 1). Measured cornering stiffnesses grow less than linearly and
    saturate at high load (n < 1); longitudinal slip stiffnesses may grow faster, as the
    contact patch lengthens faster than that at light loads: the shipped MF 6.1 file's
    ``K_x = F_z (PKX1 + PKX2 dfz) exp(PKX3 dfz)`` (Pacejka 2012 (4.E15)) grows as
    ``F_z^1.10`` to ``F_z^1.26`` from 1.5 to 5.9 kN.
``mu_x_load_sensitivity, mu_y_load_sensitivity`` (default 0, range [-2, 0])
    Friction load dependence ``mu(F_z) = mu exp(s dfz)``, ``dfz = (F_z - F_z0)/F_z0``:
    friction falls with load; to first order this is the Magic Formula's
    ``PDX2 / PDX1`` (Pacejka 2012 (4.E13)), and unlike the linear form it stays
    positive at any load. It scales static and dynamic coefficients alike.
``alpha_offset`` [rad], ``fy_offset`` [-] (default 0, magnitudes at most 0.1 and 0.2)
    Small lateral offsets of ply-steer and conicity, as the Magic Formula's shifts
    S_Hy and S_Vy (Pacejka 2012 (4.E27), (4.E29)): the models see the slip angle
    ``alpha + alpha_offset`` and add ``fy_offset F_z`` to F_y, so that a free-rolling
    tyre at zero slip angle carries a residual lateral force.
``side`` (``left`` or ``right``, default ``left``)
    The side of the car the offsets were measured on, as a ``.tir`` file's ``TYRESIDE``: a tyre
    on the other side is the mirror image, its offsets' lateral sign flipped
    (:mod:`tire_eucb.models.tyre_side`).
``mu_x_asymmetry`` [-] (default 0, magnitude at most 0.5)
    Driving and braking friction differ: a positive F_x (driving forwards, braking in
    reverse) slides at ``(1 + mu_x_asymmetry) mu_x``, a negative one at
    ``(1 - mu_x_asymmetry) mu_x``, so ``mu_x`` is their mean. This is what the Magic
    Formula's vertical shift ``S_Vx = F_z PVX1 LMUX'`` (Pacejka 2012 (4.E18)) does: it lifts
    both peaks of F_x0 by the same force, ``D + S_Vx`` and ``-D + S_Vx``, whatever the
    direction of travel, and scales with friction (``LMUX'``), so that one number holds at
    every friction. (A fit to MF curves finds more than ``S_Vx / D``: the number also takes
    up the MF's curvature asymmetry, PEX4.) Both parts of a combined-slip force use the
    friction of the direction of its ``S_x``; at ``S_x = 0`` the longitudinal force is zero
    either way, so the force is continuous.
``a`` [m] (no default, range (0, 1])
    Half the contact length ``2a`` (eq 3). The forces do not depend on it; the aligning moment
    does (:mod:`tire_eucb.models.brush_moment`), and without it the brush models give no M_z.
``v_nominal`` (default 16.7 m/s, MF-Tyre's usual LONGVL)
    Wheel-centre speed used when an input gives none (sliding speed of eq 30).
``description``
    Free text.

A file with only the core keys means load-independent parameters.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tire_eucb.errors import TireFileError
from tire_eucb.input_file import TYRE_YAML, excerpt
from tire_eucb.models.friction import speed_dependent_friction
from tire_eucb.models.tyre_side import DEFAULT_SIDE, SIDES, mirror_factor
from tire_eucb.number_check import require_number
from tire_eucb.output_file import write_atomically
from tire_eucb.yaml_file import check_keys, description_and_numbers, read_yaml

FloatArray = NDArray[np.float64]

V_NOMINAL_DEFAULT = 16.7
"""Default nominal speed [m/s] (60 km/h, the usual LONGVL of MF-Tyre files)."""

STIFFNESS_MAX = 1e8
"""Largest accepted ``kx``, ``ky`` [N per unit slip, N/rad]: a thousand times a passenger car
tyre's (about 1e5). Any bound would do for the arithmetic: the slips the kinematics give stay
below about 1e19 in magnitude (``tan(alpha)`` near 90 deg over the locked-wheel floor of
``1 + kappa``), so ``k S`` stays finite."""

FRICTION_MAX = 10.0
"""Largest accepted friction coefficient (``mu_x, mu_y, mu_sx, mu_sy``) [-]: tyre-road friction
stays below about 3 even for racing slicks on a prepared surface; the bound refuses a file
whose forces would overflow (``mu F_z``) rather than say where physics ends."""

HALF_CONTACT_LENGTH_MAX = 1.0
"""Largest accepted half contact length ``a`` [m]: a passenger car tyre's is about 0.07 to 0.13 m,
a truck tyre's about 0.2 m; a metre is beyond any road tyre and catches a length given in mm."""


@dataclass(frozen=True)
class DynamicFriction:
    """Speed-dependent friction of eq (30), one set per direction."""

    mu_sx: float
    """Static longitudinal friction coefficient [-]."""
    mu_sy: float
    """Static lateral friction coefficient [-]."""
    h_x: float
    """Longitudinal shape factor of eq (30) [-]."""
    h_y: float
    """Lateral shape factor of eq (30) [-]."""
    v_mx: float
    """Longitudinal characteristic sliding speed [m/s]."""
    v_my: float
    """Lateral characteristic sliding speed [m/s]."""


class BrushCoefficients(NamedTuple):
    """Brush parameters at an operating point (load and sliding speed), as arrays.

    A named tuple, so that the filter can build one per call for its sigma points
    at the cost of a tuple (:mod:`tire_eucb.models.tire_model`).
    """

    kx: FloatArray
    """Longitudinal slip stiffness [N per unit slip]."""
    ky: FloatArray
    """Cornering stiffness [N/rad]."""
    mu_x: FloatArray
    """Longitudinal friction coefficient of the sliding region [-]."""
    mu_y: FloatArray
    """Lateral friction coefficient of the sliding region [-]."""
    mu_sx: FloatArray
    """Static longitudinal friction coefficient [-] (mu_dx without eq 30)."""
    mu_sy: FloatArray
    """Static lateral friction coefficient [-] (mu_dy without eq 30)."""
    mu_dx: FloatArray
    """Dynamic (high sliding speed) longitudinal friction coefficient [-]."""
    mu_dy: FloatArray
    """Dynamic (high sliding speed) lateral friction coefficient [-]."""

    @classmethod
    def constant(cls, kx: FloatArray, ky: FloatArray, mu_x: FloatArray, mu_y: FloatArray) -> BrushCoefficients:
        """Coefficients of constant friction: static and dynamic friction both ``mu_x``, ``mu_y``."""
        return cls(kx, ky, mu_x, mu_y, mu_x, mu_y, mu_x, mu_y)


@dataclass(frozen=True)
class BrushTire:
    """A tyre of the brush family, validated on construction.

    Raises
    ------
    TireFileError
        On a non-positive stiffness, friction or load, or an optional value
        outside its range; the message names the key (and ``source``).
    """

    kx: float
    """Longitudinal slip stiffness k_x at fz_nominal [N per unit slip]."""
    ky: float
    """Cornering stiffness k_y at fz_nominal [N/rad]."""
    mu_x: float
    """Longitudinal friction coefficient (dynamic value when ``dynamic`` is set) [-]."""
    mu_y: float
    """Lateral friction coefficient (dynamic value when ``dynamic`` is set) [-]."""
    fz_nominal: float
    """Nominal vertical load F_z0 [N]."""
    dynamic: DynamicFriction | None = None
    """Speed-dependent friction (eq 30), or None for constant friction."""
    kx_load_exponent: float = 0.0
    """Exponent n of ``kx (F_z/F_z0)^n`` [-]."""
    ky_load_exponent: float = 0.0
    """Exponent n of ``ky (F_z/F_z0)^n`` [-]."""
    mu_x_load_sensitivity: float = 0.0
    """Slope s of ``mu_x exp(s dfz)`` [-]."""
    mu_y_load_sensitivity: float = 0.0
    """Slope s of ``mu_y exp(s dfz)`` [-]."""
    alpha_offset: float = 0.0
    """Horizontal shift of the lateral characteristic [rad] (ply-steer, conicity)."""
    fy_offset: float = 0.0
    """Vertical shift of the lateral characteristic per unit load [-]."""
    side: str = DEFAULT_SIDE
    """``left`` or ``right``: the side the offsets describe; mirrored on the other (:mod:`.tyre_side`)."""
    mu_x_asymmetry: float = 0.0
    """Relative excess of the driving over the mean longitudinal friction, and shortfall of the braking one [-]."""
    v_nominal: float = V_NOMINAL_DEFAULT
    """Wheel-centre speed used when none is given [m/s]."""
    a: float | None = None
    """Half contact length [m] (eq 3), for the aligning moment only; None: not given."""
    description: str = ""
    """Free text."""
    source: str = "<memory>"
    """Where the parameters came from (a file path), for messages."""

    def __post_init__(self) -> None:
        for key in ("kx", "ky"):
            _require(self, key, getattr(self, key), lambda v: 0 < v <= STIFFNESS_MAX, f"in (0, {STIFFNESS_MAX:g}]")
        for key in ("mu_x", "mu_y"):
            _require(self, key, getattr(self, key), lambda v: 0 < v <= FRICTION_MAX, f"in (0, {FRICTION_MAX:g}]")
        for key in ("fz_nominal", "v_nominal"):
            _require(self, key, getattr(self, key), lambda v: v > 0, "> 0")
        for key in ("kx_load_exponent", "ky_load_exponent"):
            _require(self, key, getattr(self, key), lambda v: 0 <= v <= 1.5, "in [0, 1.5]")
        for key in ("mu_x_load_sensitivity", "mu_y_load_sensitivity"):
            _require(self, key, getattr(self, key), lambda v: -2 <= v <= 0, "in [-2, 0]")
        _require(self, "alpha_offset", self.alpha_offset, lambda v: abs(v) <= 0.1, "in [-0.1, 0.1]")
        _require(self, "fy_offset", self.fy_offset, lambda v: abs(v) <= 0.2, "in [-0.2, 0.2]")
        if self.side not in SIDES:
            raise TireFileError(f"{self.source}: key 'side' must be one of {sorted(SIDES)}, got {self.side!r}")
        _require(self, "mu_x_asymmetry", self.mu_x_asymmetry, lambda v: abs(v) <= 0.5, "in [-0.5, 0.5]")
        if self.a is not None:
            _require(
                self, "a", self.a, lambda v: 0 < v <= HALF_CONTACT_LENGTH_MAX, f"in (0, {HALF_CONTACT_LENGTH_MAX:g}]"
            )
        if self.dynamic is not None:
            for f in fields(DynamicFriction):
                value = getattr(self.dynamic, f.name)
                _require(self, f.name, value, *_DYNAMIC_RANGES[f.name[:-1]])

    def alpha_offsets(self, wheel_side: ArrayLike | None = None) -> FloatArray:
        """``alpha_offset`` [rad], its sign flipped where ``wheel_side`` is not the tyre's ``side``.

        Parameters
        ----------
        wheel_side : array_like, optional
            +1 (left) or -1 (right) per wheel (:data:`~tire_eucb.vehicle.wheels.WHEEL_SIDES`);
            None: the tyre on its own side.
        """
        if wheel_side is None:
            return np.asarray(self.alpha_offset, dtype=np.float64)
        return self.alpha_offset * mirror_factor(self.side, wheel_side)

    def shifted_alpha(self, alpha: ArrayLike, wheel_side: ArrayLike | None = None) -> FloatArray:
        """The slip angle the models see, ``alpha + alpha_offset`` [rad], mirrored per wheel (:meth:`alpha_offsets`)."""
        return np.asarray(alpha, dtype=np.float64) + self.alpha_offsets(wheel_side)

    def fy_shift(self, fz: ArrayLike, wheel_side: ArrayLike | None = None) -> FloatArray:
        """The lateral force offset ``fy_offset F_z`` [N], zero for a lifted wheel, mirrored per wheel.

        ``wheel_side`` as in :meth:`alpha_offsets`.
        """
        shift = self.fy_offset * np.maximum(np.asarray(fz, dtype=np.float64), 0.0)
        return shift if wheel_side is None else shift * mirror_factor(self.side, wheel_side)

    def longitudinal_direction_factor(self, sx: ArrayLike) -> FloatArray | float:
        """``1 + mu_x_asymmetry sign(S_x)``: the longitudinal friction of the slip's direction over ``mu_x``."""
        if self.mu_x_asymmetry == 0.0:
            return 1.0
        return 1.0 + self.mu_x_asymmetry * np.sign(np.asarray(sx, dtype=np.float64))

    @property
    def is_dynamic(self) -> bool:
        """True when the tyre has speed-dependent friction (eq 30)."""
        return self.dynamic is not None

    def coefficients(
        self, fz: ArrayLike, vsx: ArrayLike | None = None, vsy: ArrayLike | None = None, sx: ArrayLike | None = None
    ) -> BrushCoefficients:
        """Brush parameters at the given loads and sliding speeds.

        Parameters
        ----------
        fz : array_like
            Vertical load [N].
        vsx, vsy : array_like, optional
            Sliding velocities [m/s] (eq 1). Given, and the tyre has
            speed-dependent friction, ``mu_x, mu_y`` follow eq (30). Not given,
            they are constant: the file's ``mu_x, mu_y``, or for a tyre with
            speed-dependent friction its static (peak) ``mu_sx, mu_sy``, the
            friction limit that a constant-friction model stands for.
        sx : array_like, optional
            Theoretical longitudinal slip (eq 1), or any slip of its sign: given, the
            longitudinal coefficients are those of its direction (``mu_x_asymmetry``);
            not given, the mean.

        Returns
        -------
        BrushCoefficients
            Arrays broadcast from the inputs.
        """
        load_ratio = np.maximum(np.asarray(fz, dtype=np.float64), 0.0) / self.fz_nominal
        dfz = load_ratio - 1.0  # as (4.E2a) of Pacejka 2012
        kx = _power_law(self.kx, load_ratio, self.kx_load_exponent)
        ky = _power_law(self.ky, load_ratio, self.ky_load_exponent)
        scale_x = _exponential(dfz, self.mu_x_load_sensitivity)
        if sx is not None:
            scale_x = scale_x * self.longitudinal_direction_factor(sx)
        scale_y = _exponential(dfz, self.mu_y_load_sensitivity)
        mu_dx = self.mu_x * scale_x
        mu_dy = self.mu_y * scale_y
        d = self.dynamic
        if d is None:
            return BrushCoefficients(kx, ky, mu_dx, mu_dy, mu_dx, mu_dy, mu_dx, mu_dy)
        mu_sx = d.mu_sx * scale_x
        mu_sy = d.mu_sy * scale_y
        if vsx is None or vsy is None:  # constant friction: the friction limit, the static value
            return BrushCoefficients(kx, ky, mu_sx, mu_sy, mu_sx, mu_sy, mu_dx, mu_dy)
        mu_x = speed_dependent_friction(mu_sx, mu_dx, d.h_x, d.v_mx, vsx)  # eq (30)
        mu_y = speed_dependent_friction(mu_sy, mu_dy, d.h_y, d.v_my, vsy)  # eq (30)
        return BrushCoefficients(kx, ky, mu_x, mu_y, mu_sx, mu_sy, mu_dx, mu_dy)


_DYNAMIC_RANGES = {
    "mu_s": (lambda v: 0 < v <= FRICTION_MAX, f"in (0, {FRICTION_MAX:g}]"),
    "h_": (lambda v: v >= 0, ">= 0"),
    "v_m": (lambda v: v > 0, "> 0"),
}
"""Range of each key of :class:`DynamicFriction` by its name without the axis."""


def _power_law(value: float, load_ratio: FloatArray, exponent: float) -> FloatArray:
    """``value (F_z/F_z0)^n``, the plain value for n = 0 (load-independent, the common case)."""
    if exponent == 0.0:
        return np.full_like(load_ratio, value)
    return value * load_ratio**exponent


def _exponential(dfz: FloatArray, slope: float) -> FloatArray:
    """``exp(s dfz)``, ones for s = 0."""
    if slope == 0.0:
        return np.ones_like(dfz)
    return np.exp(slope * dfz)


def _require(tire: BrushTire, key: str, value: Any, ok: Any, expected: str) -> None:
    require_number(f"{tire.source}: key {key!r}", value, ok, expected, TireFileError)


_CORE_KEYS = ("kx", "ky", "mu_x", "mu_y", "fz_nominal")
_DYNAMIC_KEYS = tuple(f.name for f in fields(DynamicFriction))
_OPTIONAL_KEYS = (
    "kx_load_exponent",
    "ky_load_exponent",
    "mu_x_load_sensitivity",
    "mu_y_load_sensitivity",
    "alpha_offset",
    "fy_offset",
    "mu_x_asymmetry",
    "v_nominal",
    "a",
    "side",
    "description",
)


def brush_tire_from_mapping(data: Any, source: str = "<memory>") -> BrushTire:
    """Build a :class:`BrushTire` from a mapping of the YAML keys.

    Parameters
    ----------
    data : mapping
        Key to value, as read from a tyre YAML file.
    source : str
        Name used in error messages (the file path).

    Returns
    -------
    BrushTire

    Raises
    ------
    TireFileError
        On an unknown key, a missing core key, an incomplete dynamic set, a
        non-number or a value out of range; the message names key and source.
    """
    check_keys(data, source, "tyre", _CORE_KEYS, (*_CORE_KEYS, *_DYNAMIC_KEYS, *_OPTIONAL_KEYS), TireFileError)
    given_dynamic = [k for k in _DYNAMIC_KEYS if k in data]
    if given_dynamic and len(given_dynamic) != len(_DYNAMIC_KEYS):
        missing = [k for k in _DYNAMIC_KEYS if k not in data]
        raise TireFileError(f"{source}: dynamic friction needs all of {list(_DYNAMIC_KEYS)}; missing {missing}")
    side = data.get("side", DEFAULT_SIDE)
    if not isinstance(side, str):
        raise TireFileError(f"{source}: key 'side' must be text ({' or '.join(SIDES)}), got {excerpt(side)}")
    description, numbers = description_and_numbers(
        {k: v for k, v in data.items() if k != "side"}, source, TireFileError
    )
    dynamic = DynamicFriction(**{k: numbers[k] for k in _DYNAMIC_KEYS}) if given_dynamic else None
    optional = {k: numbers[k] for k in _OPTIONAL_KEYS if k in numbers}
    return BrushTire(
        **{k: numbers[k] for k in _CORE_KEYS},
        **optional,
        dynamic=dynamic,
        side=side.strip().lower(),
        description=description,
        source=source,
    )


def load_brush_tire(path: str | Path) -> BrushTire:
    """Read and validate a brush-family tyre YAML file.

    Parameters
    ----------
    path : str or Path
        The YAML file (keys in the module docstring).

    Returns
    -------
    BrushTire

    Raises
    ------
    TireFileError
        If the file is missing, is not YAML, or its content is invalid.
    """
    data = read_yaml(path, TYRE_YAML, TireFileError)
    return brush_tire_from_mapping(data, source=str(path))


def brush_tire_to_mapping(tire: BrushTire) -> dict[str, float | str]:
    """The YAML keys of a tyre, the inverse of :func:`brush_tire_from_mapping`.

    Optional keys at their default value are left out.
    """
    out: dict[str, float | str] = {k: float(getattr(tire, k)) for k in _CORE_KEYS}
    if tire.dynamic is not None:
        out |= {k: float(getattr(tire.dynamic, k)) for k in _DYNAMIC_KEYS}
    defaults = BrushTire(1.0, 1.0, 1.0, 1.0, 1.0)
    for key in _OPTIONAL_KEYS:
        if getattr(tire, key) != getattr(defaults, key):
            out[key] = getattr(tire, key)
    return out


def write_brush_tire(tire: BrushTire, path: str | Path, header: str = "") -> None:
    """Write a tyre YAML file that :func:`load_brush_tire` reads back to an equal tyre.

    Parameters
    ----------
    tire : BrushTire
        The tyre.
    path : str or Path
        Destination; written to a temporary file first and renamed, so it appears
        complete or not at all (:func:`~tire_eucb.output_file.write_atomically`).
    header : str
        Comment lines to put first (without ``#``).

    Raises
    ------
    OutputError
        If the file cannot be written.
    """
    lines = [f"# {line}" for line in header.splitlines()]
    lines += [
        f"{key}: {value!r}" if isinstance(value, float) else f"{key}: {json.dumps(value)}"
        for key, value in brush_tire_to_mapping(tire).items()
    ]  # fmt: skip (JSON strings are YAML)
    write_atomically(path, lambda handle: handle.write("\n".join(lines) + "\n"))
