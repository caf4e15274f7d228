"""What the claims measure on one recorded flight: windowed tracking errors, whether the flight
tracks, the excursion and recovery after a fault, the fins' load shares, the terminal state.

Angles in deg, times in s. The windows are half-open, ``start <= t < stop``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reentry.flight_plots import ReferenceTable
from reentry.flight_results import FlightRecord, RecordedMetrics
from reentry.paper.cases import Flown

TRACKING_RMS_DEG = 2.0
"""Tracks: RMS alpha, beta and sigma errors below a fifth of the reference's 5-15 deg alpha
corridor; above it the vehicle no longer flies the planned trajectory."""
PRECISE_RMS_DEG = 1.0
"""Tracks precisely: RMS errors below a tenth of that corridor."""
SETTLE_S = 5.0
"""The initial transient: the initial state's attitude offset from the first command (beta 5 deg,
sigma 13 deg off) decays to below 0.2 deg within 3 s in the nominal flights; windows that judge
the steady flight start after it."""


def window(record: FlightRecord, start: float, stop: float = math.inf) -> np.ndarray:
    """Boolean mask of the samples with ``start <= t < stop``."""
    return (record.time >= start) & (record.time < stop)


def rms_errors(record: FlightRecord, start: float = -math.inf,
               stop: float = math.inf) -> np.ndarray:
    """RMS alpha, beta, sigma errors [deg] over the window (NaN without samples or errors)."""
    rows = window(record, start, stop)
    if record.errors is None or not rows.any():
        return np.full(3, np.nan)
    return np.degrees(np.sqrt(np.mean(record.errors[rows] ** 2, axis=0)))


def error_norm(record: FlightRecord) -> np.ndarray:
    """The attitude error's Euclidean norm per sample [deg]."""
    return np.degrees(np.linalg.norm(record.errors, axis=1))


def chattering(record: FlightRecord, start: float) -> float:
    """The fin commands' total variation per second, averaged over the fins [deg/s], from
    ``start`` on (the flight metric's definition, :mod:`reentry.flight_results`)."""
    metrics = RecordedMetrics(record.time, record.errors, record.fin_commands)
    return math.degrees(float(metrics.chattering(start)))


def tracks(flight: Flown, start: float = -math.inf) -> bool:
    """The flight completed inside the aerodynamic database's range with every RMS error from
    ``start`` on below :data:`TRACKING_RMS_DEG`."""
    return (flight.status == "completed" and flight.metrics.get("left_envelope_at_s") is None
            and bool(np.all(rms_errors(flight.record, start) < TRACKING_RMS_DEG)))


def covers_fault(flight: Flown) -> bool:
    """The flight has a fault and its recording reaches :data:`Recovery.EXCURSION_WINDOW_S`
    past the onset (the windows the fault measures use)."""
    return flight.fault_time is not None and float(flight.record.time[-1]) >= (
        flight.fault_time + Recovery.EXCURSION_WINDOW_S)


def fmt_angles(values: np.ndarray) -> str:
    """``a/b/s`` with three significant digits: alpha, beta, sigma."""
    return "/".join(f"{v:.3g}" for v in values)


@dataclass(frozen=True)
class Recovery:
    """The attitude error norm around a fault at ``fault_time`` [s]: its RMS over the 2 s before
    (``before``, deg), its peak within :data:`EXCURSION_WINDOW_S` after (``peak`` deg at
    ``peak_time`` s), and the time from the fault until the norm is back within 10 % of the
    excursion above ``before`` and stays there for a second (``recovery_s``; None: never)."""

    fault_time: float
    before: float
    peak: float
    peak_time: float
    recovery_s: float | None

    EXCURSION_WINDOW_S = 10.0
    HOLD_S = 1.0

    @property
    def diverges(self) -> bool:
        """The fault visibly moves the attitude: the peak is at least twice the error before."""
        return self.peak >= 2.0 * self.before

    @classmethod
    def of(cls, record: FlightRecord, fault_time: float) -> Recovery:
        norm = error_norm(record)
        before = float(np.sqrt(np.mean(norm[window(record, fault_time - 2.0, fault_time)] ** 2)))
        after = window(record, fault_time, fault_time + cls.EXCURSION_WINDOW_S)
        index = np.flatnonzero(after)
        peak_at = int(index[np.argmax(norm[index])])
        peak = float(norm[peak_at])
        settled = norm <= before + 0.1 * (peak - before)
        hold = max(1, round(cls.HOLD_S / float(np.median(np.diff(record.time)))))
        recovery = None
        for i in range(peak_at, len(norm) - hold + 1):
            if settled[i:i + hold].all():
                recovery = float(record.time[i]) - fault_time
                break
        return cls(fault_time, before, peak, float(record.time[peak_at]), recovery)


@dataclass(frozen=True)
class FinShares:
    """Mean |deflection| [deg] of each fin's actuator position over 2 s before the fault and over
    2-7 s after it (the reallocation settled); ``share_before/after``: fin 1's share of the
    elevon pair, |d1| / (|d1| + |d3|)."""

    before: np.ndarray
    after: np.ndarray

    @classmethod
    def of(cls, record: FlightRecord, fault_time: float) -> FinShares:
        fins = np.degrees(np.abs(record.fin_positions))
        return cls(fins[window(record, fault_time - 2.0, fault_time)].mean(axis=0),
                   fins[window(record, fault_time + 2.0, fault_time + 7.0)].mean(axis=0))

    @staticmethod
    def _share(fins: np.ndarray) -> float:
        with np.errstate(invalid="ignore"):  # both fins at zero: no share (NaN)
            return float(fins[0] / (fins[0] + fins[2]))

    @property
    def share_before(self) -> float:
        return self._share(self.before)

    @property
    def share_after(self) -> float:
        return self._share(self.after)


def fin_response(record: FlightRecord, fault_time: float, span: float = 0.5
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The largest change [deg] of each fin's position within ``span`` s after the fault and,
    for scale, within the ``span`` s before it (each from its window's first sample)."""
    def change(start: float) -> np.ndarray:
        rows = window(record, start, start + span)
        fins = np.degrees(record.fin_positions[rows])
        return np.abs(fins - fins[0]).max(axis=0)
    return change(fault_time), change(fault_time - span)


TERMINAL_TOLERANCE = {"h": 500.0, "V": 25.0, "gamma": 0.3, "psi": 0.5}
"""The terminal window [m, m/s, deg, deg] a flight must end in to have flown the reference
trajectory: the entry-guidance tolerances of docs/scenarios.md (1 % of the 50 km descent,
about 1 % of V_f, and a few tenths of a degree of path angle and heading)."""


def terminal_errors(flight: Flown) -> dict[str, float] | None:
    """Final h [m], V [m/s], gamma and psi [deg] minus the reference trajectory's final state
    (None without the trajectory or the reference table)."""
    reference = ReferenceTable.for_run(flight.parameters)
    if reference is None or not all(n in flight.record.trajectory for n in TERMINAL_TOLERANCE):
        return None
    out = {}
    for name in TERMINAL_TOLERANCE:
        scale = 1.0 if name in ("h", "V") else math.degrees(1.0)
        out[name] = scale * float(flight.record.trajectory[name][-1]
                                  - reference.columns[name][-1])
    return out
