"""Playback of the reference attitude commands: C2 quintic Hermite interpolation of a trajectory.

The table (``hvfmu/data/reference_trajectory.csv``, written by :mod:`hvfmu.guidance.solve`) holds
alpha, sigma [rad], their first [rad/s] and second [rad/s^2] derivatives at its grid times [s]. On
each interval ``[t_i, t_i+1]`` of width ``h`` each angle is the quintic

    y(t_i + x) = y_i + v_i x + a_i x^2 / 2 + c3 x^3 + c4 x^4 + c5 x^5,   0 <= x <= h,

that matches the value ``y``, rate ``v`` and acceleration ``a`` at both ends; with
``D = y_i+1 - y_i - v_i h - a_i h^2 / 2``, ``E = v_i+1 - v_i - a_i h``, ``F = a_i+1 - a_i``::

    c3 = (10 D - 4 E h + F h^2 / 2) / h^3
    c4 = (-15 D + 7 E h - F h^2) / h^4
    c5 = (6 D - 3 E h + F h^2 / 2) / h^5

so the command is exact at the grid points and twice continuously differentiable (the paper's
Assumption 1). The sideslip command is zero (bank-to-turn). Before the first and after the last grid
time the command holds the end value with zero rates (at the end times it is the table's).
"""

from __future__ import annotations

import bisect
import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hvfmu.parameters import ParameterError

DEFAULT_TABLE = Path(__file__).resolve().parent.parent / "data" / "reference_trajectory.csv"
"""The packaged default solution."""

_CHANNELS = ("alpha", "sigma")
_COLUMNS = tuple(f"{c}{d}" for c in _CHANNELS for d in ("", "_dot", "_ddot"))

Coefficients = tuple[float, float, float, float, float, float]
Commands = tuple[float, float, float, float, float, float, float, float, float]


def quintic_hermite_coefficients(
    h: float, y0: float, v0: float, a0: float, y1: float, v1: float, a1: float
) -> Coefficients:
    """Coefficients c0..c5 (powers of the offset from the interval start) of the quintic matching
    value, first and second derivative at both ends of an interval of width h (module docstring)."""
    d = y1 - y0 - v0 * h - 0.5 * a0 * h * h
    e = v1 - v0 - a0 * h
    f = a1 - a0
    c3 = (10.0 * d - 4.0 * e * h + 0.5 * f * h * h) / h**3
    c4 = (-15.0 * d + 7.0 * e * h - f * h * h) / h**4
    c5 = (6.0 * d - 3.0 * e * h + 0.5 * f * h * h) / h**5
    return (y0, v0, 0.5 * a0, c3, c4, c5)


@dataclass(frozen=True)
class ReferenceTrajectory:
    """Attitude commands from a trajectory table; ``time_shift`` [s] delays the whole table
    (the command at simulation time t is the table's at t - time_shift)."""

    times: tuple[float, ...]
    alpha: tuple[Coefficients, ...]
    sigma: tuple[Coefficients, ...]
    end_values: tuple[tuple[float, float], tuple[float, float]]  # (alpha, sigma) at start, end
    time_shift: float = 0.0

    @classmethod
    def from_arrays(
        cls,
        times: np.ndarray,
        values: dict[str, np.ndarray],
        time_shift: float = 0.0,
    ) -> ReferenceTrajectory:
        """Build from grid times [s] and ``values`` holding alpha, sigma [rad], alpha_dot,
        sigma_dot [rad/s], alpha_ddot, sigma_ddot [rad/s^2] at those times."""
        times = np.asarray(times, dtype=float)
        if times.ndim != 1 or len(times) < 2 or np.any(np.diff(times) <= 0):
            raise ValueError("reference times must be at least two strictly increasing values")
        widths = np.diff(times)
        tables = []
        for name in _CHANNELS:
            y, v, a = (np.asarray(values[key], dtype=float) for key in _derivative_names(name))
            intervals = zip(widths, y[:-1], v[:-1], a[:-1], y[1:], v[1:], a[1:], strict=True)
            tables.append(
                tuple(quintic_hermite_coefficients(*(float(e) for e in end)) for end in intervals)
            )
        ends = (
            (float(values["alpha"][0]), float(values["sigma"][0])),
            (float(values["alpha"][-1]), float(values["sigma"][-1])),
        )
        return cls(tuple(float(t) for t in times), tables[0], tables[1], ends, float(time_shift))

    @classmethod
    def load(cls, path: str | Path | None = None, time_shift: float = 0.0) -> ReferenceTrajectory:
        """Read a trajectory CSV (columns named in its header; default: the packaged solution).
        A file that cannot be read or lacks a column, or a non-finite ``time_shift``, is a
        :class:`~hvfmu.parameters.ParameterError` of ``trajectory`` or ``time_shift``."""
        if not math.isfinite(time_shift):
            raise ParameterError("time_shift", time_shift, "must be finite")
        columns = read_table(path, _COLUMNS)
        try:
            return cls.from_arrays(columns["time"], columns, time_shift)
        except ValueError as exc:
            raise ParameterError("trajectory", str(Path(DEFAULT_TABLE if path is None else path)),
                                 f"not a trajectory table: {exc}") from None

    @property
    def duration(self) -> float:
        """Length of the table [s]."""
        return self.times[-1] - self.times[0]

    def evaluate(self, t: float) -> Commands:
        """Commands at simulation time t [s]: (alpha_c, beta_c, sigma_c) [rad], their first
        [rad/s] and second [rad/s^2] derivatives, beta_c = 0."""
        x = t - self.time_shift
        times = self.times
        if x < times[0] or x > times[-1]:
            alpha, sigma = self.end_values[0] if x < times[0] else self.end_values[1]
            return (alpha, 0.0, sigma, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        i = min(bisect.bisect_right(times, x), len(times) - 1) - 1
        x -= times[i]
        a0, a1, a2, a3, a4, a5 = self.alpha[i]
        s0, s1, s2, s3, s4, s5 = self.sigma[i]
        alpha = a0 + x * (a1 + x * (a2 + x * (a3 + x * (a4 + x * a5))))
        alpha_dot = a1 + x * (2.0 * a2 + x * (3.0 * a3 + x * (4.0 * a4 + x * 5.0 * a5)))
        alpha_ddot = 2.0 * a2 + x * (6.0 * a3 + x * (12.0 * a4 + x * 20.0 * a5))
        sigma = s0 + x * (s1 + x * (s2 + x * (s3 + x * (s4 + x * s5))))
        sigma_dot = s1 + x * (2.0 * s2 + x * (3.0 * s3 + x * (4.0 * s4 + x * 5.0 * s5)))
        sigma_ddot = 2.0 * s2 + x * (6.0 * s3 + x * (12.0 * s4 + x * 20.0 * s5))
        return (alpha, 0.0, sigma, alpha_dot, 0.0, sigma_dot, alpha_ddot, 0.0, sigma_ddot)


def read_table(path: str | Path | None, required: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The columns of a trajectory CSV by header name (default: the packaged solution), which
    must hold ``time`` and ``required``; any failure is a
    :class:`~hvfmu.parameters.ParameterError` of ``trajectory``."""
    source = Path(DEFAULT_TABLE if path is None else path)
    try:
        rows = list(csv.reader(source.read_text().splitlines()))
        header, body = rows[0], np.array(rows[1:], dtype=float)
        columns = {name: body[:, i] for i, name in enumerate(header)}
        missing = [n for n in ("time", *required) if n not in columns]
        if missing:
            raise ValueError(f"no column {missing[0]!r}")
        return columns
    except (OSError, IndexError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ParameterError("trajectory", str(source), f"not a trajectory table: "
                             f"{' '.join(reason.split())}") from None


def _derivative_names(name: str) -> tuple[str, str, str]:
    return (name, f"{name}_dot", f"{name}_ddot")
