"""The vehicle as a stepped component: parameters, state, sensed outputs.

:class:`Vehicle` advances the six-degree-of-freedom equations (:mod:`hvfmu.dynamics.equations`) by one
communication step with the effective fin deflections held constant (classical RK4 with fixed sub-steps,
one expanded CasADi call per step) and senses its outputs, with optional Gaussian noise on the body rates
and angular accelerations (the paper's case D).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from hvfmu import paper
from hvfmu.aero.database import AeroDatabase
from hvfmu.dynamics.equations import DERIVED_OUTPUTS, MODEL_PARAMETERS, rate_function, step_function
from hvfmu.parameters import NON_NEGATIVE, POSITIVE, Range, check_fields, ranged, require

STATE_NAMES = ("h", "lon", "lat", "V", "gamma", "psi", "alpha", "beta", "sigma", "p", "q", "r")
"""True state order: h [m], lon, lat [rad], V [m/s], gamma, psi, alpha, beta, sigma [rad], p, q, r [rad/s]."""

OUTPUT_NAMES = (
    "h", "V", "gamma", "psi", "lon", "lat", "alpha", "beta", "sigma", "p", "q", "r",
    "p_dot", "q_dot", "r_dot", "mach", "qbar", "load_factor", "heat_flux",
)  # fmt: skip
"""Sensed output order (units as the state; p_dot..r_dot [rad/s^2], qbar [Pa], heat_flux [W/m^2])."""

_STATE_TO_OUTPUT = np.array([STATE_NAMES.index(name) for name in OUTPUT_NAMES[:12]])
_OPEN_RIGHT_ANGLES = Range(-math.pi / 2, math.pi / 2, low_open=True, high_open=True, angle=True)
"""Strictly between -90 and 90 deg (the spherical-coordinate equations are singular there)."""
_INERTIA = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")


@dataclass(frozen=True)
class VehicleParams:
    """Physical parameters, initial state and test switches of the vehicle (SI units, radians).

    Defaults are the paper's vehicle and Table I. Products of inertia follow
    :func:`hvfmu.dynamics.rotational.inertia_tensor`. ``cg_offset`` is the CG position aft of the
    aerodynamic database's moment reference point [m]. ``k_*`` multiply the true aerodynamic coefficients
    (model uncertainty; the controllers' nominal model does not see them); ``k_rho`` multiplies the US76
    density (atmosphere uncertainty: loads, dynamic pressure, heat flux; not the speed of sound). ``d_bar`` is
    the disturbance magnitude [rad/s^2]. Noise std devs: body rates [rad/s], angular accelerations [rad/s^2].
    """

    mass: float = ranged(paper.MASS, POSITIVE)
    Ixx: float = ranged(paper.IXX, POSITIVE)
    Iyy: float = ranged(paper.IYY, POSITIVE)
    Izz: float = ranged(paper.IZZ, POSITIVE)
    Ixy: float = 0.0
    Ixz: float = 0.0
    Iyz: float = 0.0
    S_ref: float = ranged(paper.S_REF, POSITIVE)
    L_ref: float = ranged(paper.L_REF, POSITIVE)
    cg_offset: float = 0.0
    h0: float = paper.H0
    V0: float = ranged(paper.V0, POSITIVE)
    gamma0: float = ranged(paper.GAMMA0, _OPEN_RIGHT_ANGLES)
    psi0: float = paper.PSI0
    lon0: float = paper.LON0
    lat0: float = ranged(paper.LAT0, _OPEN_RIGHT_ANGLES)
    alpha0: float = ranged(paper.ALPHA0, Range(-5.0 * paper.DEG, 25.0 * paper.DEG, angle=True))
    beta0: float = ranged(paper.BETA0, Range(-10.0 * paper.DEG, 10.0 * paper.DEG, angle=True))
    sigma0: float = paper.SIGMA0
    p0: float = paper.RATE0
    q0: float = paper.RATE0
    r0: float = paper.RATE0
    aero_enabled: bool = True
    d_bar: float = ranged(0.0, NON_NEGATIVE)
    k_CX: float = 1.0
    k_CY: float = 1.0
    k_CZ: float = 1.0
    k_Cl: float = 1.0
    k_Cm: float = 1.0
    k_Cn: float = 1.0
    k_damping: float = 1.0
    k_rho: float = ranged(1.0, POSITIVE)
    noise_enabled: bool = False
    noise_rate_std: float = ranged(0.001, NON_NEGATIVE)
    noise_accel_std: float = ranged(0.01, NON_NEGATIVE)
    seed: int = ranged(0, NON_NEGATIVE)
    substeps: int = ranged(1, Range(1, 100))

    def __post_init__(self) -> None:
        check_fields(self)
        inertia = self.inertia()
        require(bool(np.all(np.linalg.eigvalsh(inertia) > 0)), self, _INERTIA,
                "the inertia tensor is not positive definite")
        margin = min(inertia[0, 0] + inertia[1, 1] - inertia[2, 2],
                     inertia[1, 1] + inertia[2, 2] - inertia[0, 0],
                     inertia[0, 0] + inertia[2, 2] - inertia[1, 1])  # fmt: skip
        require(margin >= 0, self, _INERTIA[:3], "the moments of inertia violate the triangle "
                "inequality (no rigid body has them)")

    def inertia(self) -> np.ndarray:
        """Body-axes inertia tensor [kg m^2]."""
        return np.array(
            [
                [self.Ixx, -self.Ixy, -self.Ixz],
                [-self.Ixy, self.Iyy, -self.Iyz],
                [-self.Ixz, -self.Iyz, self.Izz],
            ]
        )

    def initial_state(self) -> np.ndarray:
        """The initial state in :data:`STATE_NAMES` order."""
        return np.array([getattr(self, f"{name}0") for name in STATE_NAMES], dtype=float)

    def model_vector(self) -> np.ndarray:
        """The numeric parameters in :data:`hvfmu.dynamics.equations.MODEL_PARAMETERS` order."""
        return np.array([float(getattr(self, name)) for name in MODEL_PARAMETERS])


_FUNCTIONS: dict[tuple[int, int], tuple] = {}

COMPILED_SUBSTEPS = 1
"""The sub-steps of the compiled step function (:func:`compiled_functions`); other sub-step
counts are evaluated by CasADi."""


def _functions(database: AeroDatabase, substeps: int) -> tuple:
    """The step and rate functions of a database, built once per (database, substeps)."""
    aero = database.interpolants()
    key = (id(aero), substeps)
    if key not in _FUNCTIONS:
        _FUNCTIONS[key] = (aero, step_function(aero, substeps), rate_function(aero))
    return _FUNCTIONS[key][1:]


def compiled_functions(database: AeroDatabase) -> tuple[ca.Function, ca.Function]:
    """What a compiled vehicle holds: ``vehicle_step`` with :data:`COMPILED_SUBSTEPS` sub-steps
    and ``vehicle_rate`` (:mod:`hvfmu.dynamics.equations`), of ``database``."""
    return _functions(database, COMPILED_SUBSTEPS)


class Vehicle:
    """The hypersonic vehicle stepped at the communication rate.

    ``step(time, dt, fins)`` integrates over ``[time, time + dt]`` with the effective fin deflections
    ``fins`` [rad] (paper's fin order) held constant. ``state`` is the true state, ``outputs`` the sensed
    signals in :data:`OUTPUT_NAMES` order (valid right after construction: the angular acceleration there
    is that of the initial state with zero fin deflection). ``functions`` may hold
    :func:`compiled_functions` of the same database compiled (by name); they serve the default
    sub-steps, CasADi evaluates the rest.
    """

    def __init__(self, params: VehicleParams | None = None, database: AeroDatabase | None = None,
                 functions: Mapping[str, ca.Function] | None = None) -> None:
        self.params = params or VehicleParams()
        self.database = database or AeroDatabase.load()
        if functions and self.params.substeps == COMPILED_SUBSTEPS:
            step_fn, rate_fn = functions["vehicle_step"], functions["vehicle_rate"]
        else:  # built only when evaluated (0.3 s: the interpolants and the step's graph)
            step_fn, rate_fn = _functions(self.database, self.params.substeps)
        self.time = 0.0
        self.state = self.params.initial_state()
        self.derived = np.zeros(len(DERIVED_OUTPUTS))
        self.outputs = np.zeros(len(OUTPUT_NAMES))
        self._fins = np.zeros(4)
        self._model = self.params.model_vector()
        self._t = np.zeros(1)
        self._dt = np.zeros(1)
        self._next = np.zeros(12)
        self._rng = np.random.default_rng(self.params.seed)
        self._noise_std = np.repeat([self.params.noise_rate_std, self.params.noise_accel_std], 3)
        self._step = _Bound(step_fn, (self.state, self._fins, self._t, self._dt, self._model),
                           (self._next, self.derived))
        scratch = np.zeros(12)
        _Bound(rate_fn, (self.state, self._fins, self._t, self._model), (scratch, self.derived))()
        self._sense()

    def step(self, time: float, dt: float, fins: Sequence[float]) -> None:
        """Advance from ``time`` to ``time + dt`` [s] with effective fin deflections ``fins`` [rad]."""
        self._fins[:] = fins
        self._t[0] = time
        self._dt[0] = dt
        self._step()
        self.state[:] = self._next
        self.time = time + dt
        self._sense()

    def _sense(self) -> None:
        out = self.outputs
        out[:12] = self.state[_STATE_TO_OUTPUT]
        out[12:] = self.derived
        if self.params.noise_enabled:
            out[9:15] += self._noise_std * self._rng.standard_normal(6)



class _Bound:
    """A zero-copy evaluator of a CasADi Function on fixed numpy buffers (about 0.2 us call overhead).

    The numpy arrays are bound once; calling the object evaluates the function in place.
    """

    def __init__(self, function, args: tuple[np.ndarray, ...], results: tuple[np.ndarray, ...]) -> None:
        self._arrays = (args, results)  # the buffers must outlive the evaluator
        self._buffer, self._run = function.buffer()
        for i, array in enumerate(args):
            self._buffer.set_arg(i, memoryview(array))
        for i, array in enumerate(results):
            self._buffer.set_res(i, memoryview(array))

    def __call__(self) -> None:
        self._run()
