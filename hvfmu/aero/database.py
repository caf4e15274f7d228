"""Tabulated aerodynamic database of the vehicle, its JSON file format and its smooth interpolants.

The database holds body-axis static force and moment coefficients (x forward, y right, z down;
moments about the moment reference point, all three normalised by ``S_ref`` and ``L_ref`` as the
paper does): the pressure coefficients of the vehicle with its fins at zero over (Mach, alpha,
beta), the skin-friction coefficients over (Mach, altitude, alpha, beta) (friction depends on
the Reynolds number, so on the altitude at a given Mach number), each fin's pressure increment
over (Mach, alpha, beta, delta), and the roll, pitch and yaw damping derivatives. Any source
(this project's geometry-derived generator, DATCOM, CFD, a wind tunnel) can supply the file; the
schema is described in ``docs/aerodynamics.md`` and checked by :meth:`AeroDatabase.load`.

Interpolation is a tensor-product cubic B-spline with not-a-knot end conditions on each grid axis:
C2 inside the grid and exact at the grid points. The B-spline coefficients are computed with
scipy (one 1-D interpolation per axis, which is separable and takes milliseconds), and the
evaluation is CasADi's ``BSpline`` node wrapped in a never-inlined function, so the same
interpolant is callable with floats, DM, MX and SX and survives ``Function.expand()``. (CasADi's
own ``interpolant(..., "bspline", ...)`` builds the same kind of spline but its fitting step takes
minutes for the 4-D fin tables.)
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

SCHEMA = "hvfmu-aero-database/2"
COEFFICIENTS = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")
DAMPING = ("Clp", "Cmq", "Cnr")
N_FINS = 4
SPLINE_DEGREE = 3
DEFAULT_PATH = Path(__file__).resolve().parent.parent / "data" / "aero_database.json"
SIGNIFICANT_DIGITS = 7
"""Significant decimal digits of every number the database file holds."""
_NUMBER_FORMAT = f".{SIGNIFICANT_DIGITS}g"


@dataclass(frozen=True)
class AeroInterpolants:
    """CasADi functions over the database grids (inputs in the grids' units: Mach [-], rad).

    ``base``: [mach, alpha, beta] (3x1) -> the six pressure coefficients (6x1), fins at zero;
    ``friction``: [mach, altitude, alpha, beta] (4x1) -> the six friction coefficients (6x1);
    ``fins[i]``: [mach, alpha, beta, delta_i] (4x1) -> fin i's increment (6x1);
    ``damping``: [mach, alpha] (2x1) -> (Clp, Cmq, Cnr) (3x1).
    The functions extrapolate the end polynomials outside the grid: the helpers
    :func:`static_coefficients` and :func:`damping_coefficients` clamp their inputs first.
    """

    base: ca.Function
    friction: ca.Function
    fins: tuple[ca.Function, ...]
    damping: ca.Function
    lower: tuple[float, float, float, float, float]
    """Grid minima (mach, alpha, beta, delta, altitude) used for clamping [-, rad, rad, rad, m]."""
    upper: tuple[float, float, float, float, float]
    """Grid maxima (mach, alpha, beta, delta, altitude) used for clamping [-, rad, rad, rad, m]."""


@dataclass(frozen=True, eq=False)
class AeroDatabase:
    """Static and damping aerodynamic coefficients on a rectangular grid.

    Attributes
    ----------
    mach : (nM,) free-stream Mach number grid [-], strictly increasing.
    alpha : (na,) angle-of-attack grid [rad], strictly increasing.
    beta : (nb,) sideslip grid [rad], strictly increasing.
    delta : (nd,) fin deflection grid [rad], strictly increasing, contains 0.
    altitude : (nh,) altitude grid of the friction table [m], strictly increasing.
    base : (6, nM, na, nb) pressure coefficients ``COEFFICIENTS`` of body plus all four fins at
        zero (Newtonian, shock-expansion, base pressure).
    friction : (6, nM, nh, na, nb) skin-friction coefficients of body plus fins at zero.
    fins : (4, 6, nM, na, nb, nd) pressure increment of fin i deflected by delta, the others at zero
        (exactly 0 at delta = 0). Fins in the paper's order: 1 left elevon, 2 upper rudder,
        3 right elevon, 4 lower rudder; positive = trailing edge down (elevons) / left (rudders).
    damping : (3, nM, na) ``DAMPING`` derivatives per nondimensional rate p L_ref/(2V),
        q L_ref/(2V), r L_ref/(2V) [1/rad].
    s_ref : reference area [m^2].
    l_ref : reference length of all three moment coefficients [m].
    x_mrp : moment reference point [m aft of the nose tip].
    description : free text: source, method, assumptions.
    """

    mach: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    delta: np.ndarray
    altitude: np.ndarray
    base: np.ndarray
    friction: np.ndarray
    fins: np.ndarray
    damping: np.ndarray
    s_ref: float
    l_ref: float
    x_mrp: float
    description: str = ""

    def __post_init__(self) -> None:
        for name in ("mach", "alpha", "beta", "delta", "altitude", "base", "friction", "fins",
                     "damping"):
            array = np.array(getattr(self, name), dtype=float)
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        _check_consistent(self)

    @classmethod
    def load(cls, path: str | Path | None = None) -> AeroDatabase:
        """Read and validate a database file (``None``: the packaged default).

        Raises ``ValueError`` with a one-line message naming the first problem found.
        """
        path = DEFAULT_PATH if path is None else Path(path)
        try:
            document = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
            raise ValueError(f"aero database {path}: cannot read JSON: {_one_line(error)}") from None
        try:
            return _from_document(document)
        except ValueError as error:
            raise ValueError(f"aero database {path}: {error}") from None

    def save(self, path: str | Path) -> None:
        """Write the database as JSON; the same data always gives byte-identical files."""
        Path(path).write_text(self.to_json(), encoding="utf-8")

    def to_json(self) -> str:
        """The file content written by :meth:`save` (7 significant digits, fixed layout)."""
        fields: list[tuple[str, Any]] = [
            ("schema", SCHEMA),
            ("description", self.description),
            ("reference", {"s_ref": self.s_ref, "l_ref": self.l_ref, "x_mrp": self.x_mrp}),
            ("coefficients", list(COEFFICIENTS)),
            ("damping_names", list(DAMPING)),
            (
                "grids",
                {
                    "mach": self.mach,
                    "alpha_deg": np.degrees(self.alpha),
                    "beta_deg": np.degrees(self.beta),
                    "delta_deg": np.degrees(self.delta),
                    "altitude_km": self.altitude / 1000.0,
                },
            ),
            ("base", self.base),
            ("friction", self.friction),
            ("fins", self.fins),
            ("damping", self.damping),
        ]
        body = ",\n".join(f"  {json.dumps(key)}: {_format(value, 1)}" for key, value in fields)
        return "{\n" + body + "\n}\n"

    def interpolants(self) -> AeroInterpolants:
        """The CasADi interpolants of this database (built on first use, then cached)."""
        return self._interpolants

    @cached_property
    def _interpolants(self) -> AeroInterpolants:
        static_grid = [self.mach, self.alpha, self.beta]
        fin_grid = [*static_grid, self.delta]
        friction_grid = [self.mach, self.altitude, self.alpha, self.beta]
        return AeroInterpolants(
            base=_bspline_function("aero_base", static_grid, self.base),
            friction=_bspline_function("aero_friction", friction_grid, self.friction),
            fins=tuple(
                _bspline_function(f"aero_fin_{i + 1}", fin_grid, self.fins[i])
                for i in range(N_FINS)
            ),
            damping=_bspline_function("aero_damping", [self.mach, self.alpha], self.damping),
            lower=(self.mach[0], self.alpha[0], self.beta[0], self.delta[0], self.altitude[0]),
            upper=(self.mach[-1], self.alpha[-1], self.beta[-1], self.delta[-1],
                   self.altitude[-1]),
        )


def static_coefficients(interp: AeroInterpolants, mach, alpha, beta, deltas, altitude):
    """Body-axis static coefficients (CX, CY, CZ, Cl, Cm, Cn) (6x1) at a flight condition.

    Pressure table, friction table and the four fin increments. ``mach`` [-], ``alpha``, ``beta``
    [rad], each of the four fin deflections ``deltas`` [rad] (a length-4 sequence or 4x1
    CasADi/numpy vector, the paper's fin order) and ``altitude`` [m] are clamped to the grid
    range, so the coefficients are held constant beyond the table (zero slope there). Works with
    floats, DM, MX and SX.
    """
    lo, hi = interp.lower, interp.upper
    mach, alpha, beta = (_clamp(mach, lo[0], hi[0]), _clamp(alpha, lo[1], hi[1]),
                         _clamp(beta, lo[2], hi[2]))  # fmt: skip
    state = ca.vertcat(mach, alpha, beta)
    coefficients = interp.base(state) + interp.friction(
        ca.vertcat(mach, _clamp(altitude, lo[4], hi[4]), alpha, beta))
    for i, fin in enumerate(interp.fins):
        coefficients = coefficients + fin(ca.vertcat(state, _clamp(deltas[i], lo[3], hi[3])))
    return coefficients


def damping_coefficients(interp: AeroInterpolants, mach, alpha):
    """Damping derivatives (Clp, Cmq, Cnr) (3x1), inputs clamped to the grid as above."""
    lo, hi = interp.lower, interp.upper
    return interp.damping(ca.vertcat(_clamp(mach, lo[0], hi[0]), _clamp(alpha, lo[1], hi[1])))


def _clamp(value, lower: float, upper: float):
    return ca.fmin(ca.fmax(value, lower), upper)


def tensor_spline(name: str, grids: Sequence[np.ndarray], values: np.ndarray) -> ca.Function:
    """Cubic not-a-knot tensor B-spline through ``values`` (n_out, n1, n2, ...) on ``grids``: the
    database's interpolation, as a bare CasADi ``BSpline`` function (MX only)."""
    # Imported here: scipy.interpolate costs 0.4-0.6 s to import, and a process that runs only
    # compiled functions (an FMU with its library) never fits a spline.
    from scipy.interpolate import make_interp_spline

    coefficients = np.asarray(values, dtype=float)
    knots = []
    for axis, grid in enumerate(grids):
        spline = make_interp_spline(grid, coefficients, k=SPLINE_DEGREE, axis=axis + 1)
        coefficients = np.moveaxis(spline.c, 0, axis + 1)
        knots.append(spline.t.tolist())
    # CasADi's BSpline takes the coefficients column-major with the output index fastest.
    return ca.Function.bspline(
        name,
        knots,
        coefficients.ravel(order="F").tolist(),
        [SPLINE_DEGREE] * len(grids),
        coefficients.shape[0],
        {},
    )


def _bspline_function(name: str, grids: list[np.ndarray], values: np.ndarray) -> ca.Function:
    """:func:`tensor_spline` wrapped in a never-inlined function (callable from SX and expandable)."""
    spline_node = tensor_spline(f"{name}_spline", grids, values)
    point = ca.MX.sym("point", len(grids))
    return ca.Function(name, [point], [spline_node(point)], {"never_inline": True})


def _from_document(document: Any) -> AeroDatabase:
    if not isinstance(document, dict):
        raise ValueError("top level is not a JSON object")
    if document.get("schema") != SCHEMA:
        raise ValueError(f"schema is {document.get('schema')!r}, expected {SCHEMA!r}")
    for key in ("reference", "coefficients", "damping_names", "grids", "base", "friction", "fins",
                "damping"):
        if key not in document:
            raise ValueError(f"missing key {key!r}")
    if document["coefficients"] != list(COEFFICIENTS):
        raise ValueError(f"coefficients must be {list(COEFFICIENTS)}")
    if document["damping_names"] != list(DAMPING):
        raise ValueError(f"damping_names must be {list(DAMPING)}")
    reference = _require_dict(document["reference"], "reference")
    grids = _require_dict(document["grids"], "grids")
    description = document.get("description", "")
    if not isinstance(description, str):
        raise ValueError("description is not a string")
    return AeroDatabase(
        mach=_numeric(grids.get("mach"), "grids.mach"),
        alpha=np.radians(_numeric(grids.get("alpha_deg"), "grids.alpha_deg")),
        beta=np.radians(_numeric(grids.get("beta_deg"), "grids.beta_deg")),
        delta=np.radians(_numeric(grids.get("delta_deg"), "grids.delta_deg")),
        altitude=1000.0 * _numeric(grids.get("altitude_km"), "grids.altitude_km"),
        base=_numeric(document["base"], "base"),
        friction=_numeric(document["friction"], "friction"),
        fins=_numeric(document["fins"], "fins"),
        damping=_numeric(document["damping"], "damping"),
        s_ref=_reference_value(reference, "s_ref"),
        l_ref=_reference_value(reference, "l_ref"),
        x_mrp=_reference_value(reference, "x_mrp"),
        description=description,
    )


def _require_dict(value: Any, name: str) -> dict:
    if not isinstance(value, dict):
        raise ValueError(f"{name} is not a JSON object")
    return value


def _reference_value(reference: dict, key: str) -> float:
    value = reference.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"reference.{key} is not a finite number")
    return float(value)


def _numeric(value: Any, name: str) -> np.ndarray:
    if value is None:
        raise ValueError(f"missing {name}")
    try:
        array = np.array(value, dtype=float)
    except (ValueError, TypeError):
        raise ValueError(f"{name} is not a rectangular array of numbers") from None
    return array


def _check_consistent(db: AeroDatabase) -> None:
    """Raise ValueError (one line) unless shapes, grids and reference values are consistent."""
    grids = {"mach": db.mach, "alpha": db.alpha, "beta": db.beta, "delta": db.delta,
             "altitude": db.altitude}
    for name, grid in grids.items():
        if grid.ndim != 1 or grid.size < SPLINE_DEGREE + 1:
            raise ValueError(f"grid {name} must be a list of at least {SPLINE_DEGREE + 1} numbers")
        if not np.all(np.isfinite(grid)):
            raise ValueError(f"grid {name} has a non-finite value")
        if not np.all(np.diff(grid) > 0.0):
            raise ValueError(f"grid {name} is not strictly increasing")
    zero = np.flatnonzero(db.delta == 0.0)
    if zero.size != 1:
        raise ValueError("grid delta must contain 0")
    n = (db.mach.size, db.alpha.size, db.beta.size)
    expected = {
        "base": (len(COEFFICIENTS), *n),
        "friction": (len(COEFFICIENTS), n[0], db.altitude.size, n[1], n[2]),
        "fins": (N_FINS, len(COEFFICIENTS), *n, db.delta.size),
        "damping": (len(DAMPING), n[0], n[1]),
    }
    for name, shape in expected.items():
        table = getattr(db, name)
        if table.shape != shape:
            raise ValueError(f"{name} has shape {table.shape}, expected {shape}")
        if not np.all(np.isfinite(table)):
            raise ValueError(f"{name} has a non-finite value")
    if np.any(db.fins[..., zero[0]] != 0.0):
        raise ValueError("fins increments must be exactly 0 at delta = 0")
    for name in ("s_ref", "l_ref"):
        value = getattr(db, name)
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a positive finite number")
    if not math.isfinite(db.x_mrp):
        raise ValueError("x_mrp must be a finite number")


def _format(value: Any, depth: int) -> str:
    """Deterministic JSON text: arrays nest one level per line, innermost lists on one line."""
    if isinstance(value, dict):
        inner = ", ".join(f"{json.dumps(k)}: {_format(v, depth + 1)}" for k, v in value.items())
        return "{" + inner + "}"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list) and all(isinstance(item, str) for item in value):
        return json.dumps(value)
    if isinstance(value, np.ndarray):
        if value.ndim == 1:
            return "[" + ", ".join(_number(x) for x in value) + "]"
        pad = "  " * (depth + 1)
        rows = f",\n{pad}".join(_format(row, depth + 1) for row in value)
        return f"[\n{pad}{rows}\n{'  ' * depth}]"
    return _number(value)


def _number(value: float) -> str:
    value = float(value)
    if not math.isfinite(value):
        raise ValueError("cannot save a non-finite number")
    text = format(value, _NUMBER_FORMAT)
    return "0" if text == "-0" else text


def _one_line(error: Exception) -> str:
    return " ".join(str(error).split())
