"""The success criteria of a reentry campaign's flight, stated once, evaluated on runs.parquet.

A flight succeeds when it completed inside the aerodynamic database and meets every
criterion that applies to it:

- tracking: the RMS alpha, beta and sigma errors over the whole flight each at most
  :data:`TRACKING_RMS_DEG` (the nominal flights of the three laws: 0.16 to 0.29 deg);
- path limits: the peaks of dynamic pressure, load factor and heat flux at most the reference
  trajectory's limits (:class:`hvfmu.guidance.problem.ReentryProblem`: 120 kPa, 5 g,
  1300 kW/m^2) plus :data:`PATH_ALLOWANCE` (the minimum-time reference rides the heat-flux
  limit, and the nominal flights peak at 0.999 to 1.035 of it);
- terminal state (only when the flights fly the whole trajectory): final altitude, speed,
  flight-path angle and heading within :data:`TERMINAL` of the trajectory's terminal
  conditions. Flown open loop (the reference's commands), these errors measure how far the
  dispersions carry the vehicle, not a guidance law's accuracy.

A guided campaign (the commands from the closed-loop guidance, which ends each flight at V_f)
is held to the guidance's own requirements instead (:data:`GUIDED`): path peaks within 3 % of
the limits, at V_f the altitude within 500 m, the flight-path angle within 0.3 deg and the
heading within 0.5 deg (``docs/guidance.md``).

Each criterion gives, per flight, the ratio of its value to its limit (<= 1 passes), which
ranks the worst flights.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from hvfmu.guidance.problem import ReentryProblem

TRACKING_RMS_DEG = 1.0
PATH_ALLOWANCE = 0.05
_PROBLEM = ReentryProblem()
TERMINAL = {"h_m": 2000.0, "V_m_per_s": 150.0, "gamma_deg": 1.0, "psi_deg": 5.0}
"""Allowed terminal errors: altitude [m], speed [m/s], flight-path angle and heading [deg]."""


@dataclass(frozen=True)
class Requirements:
    """How far a flight may go: ``path_allowance`` over the path limits [1] and the allowed
    ``terminal`` errors (the units of :data:`TERMINAL`); ``commands`` says how the attitude
    commands were flown (for the report)."""

    path_allowance: float
    terminal: dict[str, float]
    commands: str


OPEN_LOOP = Requirements(PATH_ALLOWANCE, TERMINAL,
                         "the attitude commands are flown open loop (no guidance)")
GUIDED = Requirements(0.03, {"h_m": 500.0, "V_m_per_s": 150.0, "gamma_deg": 0.3,
                             "psi_deg": 0.5},
                      "the commands come from the closed-loop guidance, held to its goals")
"""A guided flight's requirements (the speed error: the flight must reach V_f, where the
guidance ends it)."""
TARGET = {"h_m": _PROBLEM.hf, "V_m_per_s": _PROBLEM.Vf, "gamma_deg": math.degrees(_PROBLEM.gammaf),
          "psi_deg": math.degrees(_PROBLEM.psif)}
"""The reference trajectory's terminal conditions, in the units of the final-state metrics."""

PATH_LIMITS = {"qbar_Pa": _PROBLEM.qbar_max, "load_factor_g": _PROBLEM.load_factor_max,
               "heat_flux_W_per_m2": _PROBLEM.heat_flux_max}


@dataclass(frozen=True)
class Criterion:
    """``column`` (a runs.parquet metric, or ``terminal.*`` from :func:`terminal_errors`)
    against ``limit``: the flight passes when |value| / limit <= 1."""

    group: str
    label: str
    column: str
    limit: float
    unit: str

    def ratio(self, runs: pd.DataFrame) -> pd.Series:
        values = pd.to_numeric(runs[self.column], errors="coerce").abs()
        return values / self.limit


def terminal_errors(runs: pd.DataFrame) -> pd.DataFrame:
    """``terminal.<name>``: final state minus the trajectory's terminal condition."""
    columns = {f"terminal.{name}": pd.to_numeric(runs[f"flight.final.{name}"], errors="coerce")
               - target for name, target in TARGET.items() if f"flight.final.{name}" in runs}
    return pd.DataFrame(columns, index=runs.index)


def criteria(runs: pd.DataFrame, whole_flight: bool,
             required: Requirements = OPEN_LOOP) -> list[Criterion]:
    """The criteria whose metrics the runs hold (terminal ones for whole flights only), under
    ``required``."""
    found = [Criterion("tracking", f"RMS {angle} error", f"flight.overall.rms_error_deg.{angle}",
                       TRACKING_RMS_DEG, "deg") for angle in ("alpha", "beta", "sigma")]
    labels = {"qbar_Pa": ("peak dynamic pressure", "Pa"), "load_factor_g": ("peak load factor", "g"),
              "heat_flux_W_per_m2": ("peak heat flux", "W/m^2")}
    found += [Criterion("path", labels[name][0], f"flight.peak.{name}",
                        limit * (1 + required.path_allowance), labels[name][1])
              for name, limit in PATH_LIMITS.items()]
    if whole_flight:
        found += [Criterion("terminal", f"terminal {name.split('_')[0]} error", f"terminal.{name}",
                            allowed, name.split("_", 1)[1].replace("_per_", "/"))
                  for name, allowed in required.terminal.items()]
    return [c for c in found if c.column in runs]


@dataclass(frozen=True)
class Verdicts:
    """Per flight: success, the worst ratio over the criteria and which criterion it is."""

    success: pd.Series
    worst_ratio: pd.Series
    worst_criterion: pd.Series
    passes: dict[str, pd.Series]


def judge(runs: pd.DataFrame, found: list[Criterion]) -> Verdicts:
    """Every flight against the criteria (a flight not completed, or that left the database,
    fails with ratio infinity)."""
    ratios = pd.DataFrame({c.label: c.ratio(runs) for c in found}, index=runs.index)
    flown = runs["status"] == "completed"
    if "flight.left_envelope_at_s" in runs:
        flown &= runs["flight.left_envelope_at_s"].isna()
    passes = {label: flown & (ratios[label] <= 1.0) for label in ratios}
    success = flown & (ratios <= 1.0).all(axis=1)
    if ratios.columns.empty:
        return Verdicts(success, pd.Series(0.0, index=runs.index).where(flown, np.inf),
                        runs["status"].where(~flown, ""), passes)
    filled = ratios.fillna(-np.inf)
    worst = filled.max(axis=1).where(flown, np.inf)
    which = filled.idxmax(axis=1).where(flown, runs["status"])
    return Verdicts(success, worst, which, passes)
