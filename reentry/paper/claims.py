"""The claims of the paper's Section IV, each judged from the flights: a :class:`Verdict` with
the measured numbers, ``holds`` / ``holds partly`` / ``does not hold``, and the reason where it
does not fully hold.

Every claim is a function of the flown cases (:class:`reentry.paper.cases.Flown` by key); none
is written by hand. The thresholds that turn a number into a verdict are the constants of
:mod:`reentry.paper.measures` and of this module, each with its reason. A claim whose flights are
missing or failed is judged ``not measured``.

RMS comparisons between laws use the whole flight (as ``summary.json`` reports it); the
judgements of the steady flight (transitions, smoothness) start after the initial transient
(:data:`~reentry.paper.measures.SETTLE_S`); the fault claims use the window after the fault.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from reentry.paper.cases import LAWS, Flown
from reentry.paper.measures import (
    PRECISE_RMS_DEG,
    SETTLE_S,
    TERMINAL_TOLERANCE,
    TRACKING_RMS_DEG,
    FinShares,
    Recovery,
    chattering,
    covers_fault,
    fin_response,
    fmt_angles,
    rms_errors,
    terminal_errors,
    tracks,
    window,
)

HOLDS, PARTLY, FAILS, NOT_MEASURED = "holds", "holds partly", "does not hold", "not measured"
VERDICTS = (HOLDS, PARTLY, FAILS, NOT_MEASURED)

ALMOST_SAME = 1.5
"""'Almost the same' errors: summed RMS errors within a factor 1.5 of each other."""
SLIGHTLY = 3.0
"""'Slightly larger': larger, by less than a factor 3."""
RARELY_INFLUENCED = 1.1
"""'Rarely influenced': RMS errors within 10 % of the undisturbed flight's."""
NOT_MUCH = 1.5
"""'Not affected much' (noise): RMS errors within a factor 1.5 of the noiseless flight's."""
FIN_CHANGE_NOT_MUCH = 0.25
"""'Fin deflections not affected much': their RMS difference from the noiseless flight's within
a quarter of those deflections' RMS."""
SMOOTH_DEG_PER_S = 10.0
"""'Smooth' fin commands: total variation below a tenth of the fins' 100 deg/s rate limit."""
CHATTER_ARISES = 1.5
"""'Chattering arises': the doubled gains' chattering at least 1.5 times the single gains'."""
QUICK_RECOVERY_S = 5.0
"""'Quickly driven back': within 5 s of the fault (2 % of the flight)."""
NEAR_ZERO = 0.25
"""'delta_1 near zero': its mean |deflection| after the fault within a quarter of before."""
IMMEDIATE = 2.0
"""'Immediate response': a fin moves within 0.5 s of the fault by twice its drift over the
0.5 s before."""
TRANSITION_RATE = 0.25
"""AOA transitions: where |dalpha_c/dt| exceeds a quarter of its largest value."""


@dataclass(frozen=True)
class Verdict:
    """One claim judged: its identifier, section, the paper's words, the measured numbers, the
    verdict (one of :data:`VERDICTS`) and the reason where it is not ``holds``."""

    ident: str
    section: str
    claim: str
    measured: str
    verdict: str
    reason: str = ""


Flights = Mapping[str, Flown]


class _Missing(Exception):
    """A flight a claim needs is missing or failed."""


def _get(flights: Flights, key: str) -> Flown:
    flight = flights.get(key)
    if flight is None or flight.record.errors is None:
        raise _Missing(f"{key} left no results")
    return flight


def _scale(parts: list[bool]) -> str:
    """HOLDS when every part holds, PARTLY when some do, FAILS when none."""
    return HOLDS if all(parts) else PARTLY if any(parts) else FAILS


def _fault_time(flight: Flown) -> float:
    """The flight's fault onset [s], which its recording covers with the windows after it."""
    if flight.fault_time is None:
        raise _Missing(f"{flight.case.key} has no fault")
    if not covers_fault(flight):
        raise _Missing(f"{flight.case.key} ends before {Recovery.EXCURSION_WINDOW_S:g} s after "
                       "its fault")
    return flight.fault_time


def _ratio(a: float, b: float) -> float:
    """a / b, infinite for b = 0 < a and NaN for 0 / 0 (a verdict on NaN does not hold)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return float(np.divide(a, b))


def _sum_rms(flight: Flown) -> float:
    return float(np.sum(rms_errors(flight.record)))


def _rms_text(flights: Flights, scenario: str, laws=LAWS, start: float | None = None) -> str:
    parts = []
    for law in laws:
        flight = _get(flights, f"{scenario}/{law}")
        begin = -math.inf if start is None else start
        parts.append(f"{law} {fmt_angles(rms_errors(flight.record, begin))}")
    return "RMS alpha/beta/sigma [deg]: " + "; ".join(parts)


def nominal_precise(flights: Flights) -> tuple[str, str, str]:
    rms = {law: rms_errors(_get(flights, f"nominal/{law}").record) for law in LAWS}
    tracked = {law: tracks(_get(flights, f"nominal/{law}")) for law in LAWS}
    precise = [bool(np.all(rms[law] < PRECISE_RMS_DEG)) for law in LAWS]
    verdict = HOLDS if all(precise) else PARTLY if all(tracked.values()) else FAILS
    reason = "" if verdict == HOLDS else (
        f"RMS above {PRECISE_RMS_DEG} deg for "
        f"{', '.join(law for law, p in zip(LAWS, precise, strict=True) if not p)}"
        + ("" if all(tracked.values()) else f"; not tracking (RMS >= {TRACKING_RMS_DEG} deg or "
           "left the database)"))
    return _rms_text(flights, "nominal"), verdict, reason


def nominal_transitions(flights: Flights) -> tuple[str, str, str]:
    texts, parts, reasons = [], [], []
    for law in LAWS:
        record = _get(flights, f"nominal/{law}").record
        steady = window(record, SETTLE_S)
        rate = np.abs(np.gradient(record.commands[:, 0], record.time))
        transition = rate > TRANSITION_RATE * rate[steady].max()
        if not (steady & transition).any() or not (steady & ~transition).any():
            raise _Missing(f"nominal/{law}: no AOA transitions to set against steady flight")
        error = np.degrees(np.abs(record.errors[:, 0]))
        inside = float(np.sqrt(np.mean(error[steady & transition] ** 2)))
        outside = float(np.sqrt(np.mean(error[steady & ~transition] ** 2)))
        peak = float(error[steady & transition].max())
        texts.append(f"{law} {inside:.3g} in / {outside:.3g} outside (peak {peak:.3g})")
        small, there = peak < PRECISE_RMS_DEG, inside > outside
        parts.append(small and there)
        if not there:
            reasons.append(f"{law}: errors not larger in the transitions")
        if not small:
            reasons.append(f"{law}: peak {peak:.3g} deg in a transition")
    return ("alpha RMS [deg] in the AOA transitions (|dalpha_c/dt| > "
            f"{TRANSITION_RATE:g} x max) vs outside, after {SETTLE_S:g} s: " + "; ".join(texts),
            _scale(parts), "; ".join(reasons))


def nominal_ndi_tw_like_indi_tw(flights: Flights) -> tuple[str, str, str]:
    ratio = _ratio(_sum_rms(_get(flights, "nominal/NDI-TW")),
                   _sum_rms(_get(flights, "nominal/INDI-TW")))
    near = 1 / ALMOST_SAME <= ratio <= ALMOST_SAME
    verdict = HOLDS if near else PARTLY if 1 / SLIGHTLY <= ratio <= SLIGHTLY else FAILS
    reason = "" if near else f"summed RMS errors differ by a factor {max(ratio, _ratio(1.0, ratio)):.3g}"
    return (_rms_text(flights, "nominal", ("NDI-TW", "INDI-TW"))
            + f"; summed-RMS ratio NDI-TW / INDI-TW {ratio:.3g}", verdict, reason)


def nominal_indi_slightly_worse(flights: Flights) -> tuple[str, str, str]:
    indi = _sum_rms(_get(flights, "nominal/INDI"))
    others = {law: _sum_rms(_get(flights, f"nominal/{law}")) for law in ("NDI-TW", "INDI-TW")}
    ratios = {law: _ratio(indi, value) for law, value in others.items()}
    larger = [r > 1 for r in ratios.values()]
    verdict = _scale(larger)
    reason = "" if verdict == HOLDS else "INDI not worse than " + ", ".join(
        law for law, r in ratios.items() if r <= 1)
    if verdict == HOLDS and max(ratios.values()) > SLIGHTLY:
        verdict, reason = PARTLY, f"larger, but not slightly (factor {max(ratios.values()):.3g})"
    return ("summed RMS [deg] " + ", ".join(f"{law} {v:.3g}" for law, v in
                                            {**others, "INDI": indi}.items())
            + "; INDI / others " + ", ".join(f"{r:.3g}" for r in ratios.values()),
            verdict, reason)


def nominal_smooth_commands(flights: Flights) -> tuple[str, str, str]:
    texts, parts = [], []
    for law in LAWS:
        record = _get(flights, f"nominal/{law}").record
        rate = chattering(record, SETTLE_S)
        peak = float(np.degrees(np.abs(record.fin_commands[window(record, SETTLE_S)]).max()))
        texts.append(f"{law} {rate:.3g} deg/s (peak |command| {peak:.3g} deg)")
        parts.append(rate < SMOOTH_DEG_PER_S)
    reason = "" if all(parts) else "total variation above " \
        f"{SMOOTH_DEG_PER_S:g} deg/s for " + ", ".join(
            law for law, ok in zip(LAWS, parts, strict=True) if not ok)
    return (f"fin-command total variation after {SETTLE_S:g} s: " + "; ".join(texts),
            _scale(parts), reason)


def nominal_trajectory(flights: Flights) -> tuple[str, str, str]:
    texts, parts, reasons = [], [], []
    for law in LAWS:
        errors = terminal_errors(_get(flights, f"nominal/{law}"))
        if errors is None:
            raise _Missing(f"nominal/{law} has no trajectory to compare")
        texts.append(f"{law} " + ", ".join(f"d{k} {v:+.3g}" for k, v in errors.items()))
        outside = [k for k, v in errors.items() if abs(v) > TERMINAL_TOLERANCE[k]]
        parts.append(not outside)
        if outside:
            reasons.append(f"{law}: " + ", ".join(
                f"|d{k}| > {TERMINAL_TOLERANCE[k]:g}" for k in outside))
    return ("final state minus the reference's [m, m/s, deg, deg]: " + "; ".join(texts),
            _scale(parts), "; ".join(reasons) + (
                " (open loop: nothing closes a loop on the trajectory)" if reasons else ""))


def disturbance_small_rarely_matters(flights: Flights) -> tuple[str, str, str]:
    texts, parts = [], []
    for law in LAWS:
        ratio = (rms_errors(_get(flights, f"disturbance-0.01/{law}").record)
                 / rms_errors(_get(flights, f"nominal/{law}").record))
        texts.append(f"{law} {fmt_angles(ratio)}")
        parts.append(bool(np.all(ratio <= RARELY_INFLUENCED)))
    reason = "" if all(parts) else f"an RMS error grows by more than " \
        f"{100 * (RARELY_INFLUENCED - 1):.0f} % for " + ", ".join(
            law for law, ok in zip(LAWS, parts, strict=True) if not ok)
    return ("RMS ratio d_bar 0.01 / nominal, alpha/beta/sigma: " + "; ".join(texts),
            _scale(parts), reason)


def disturbance_indi_tw_best(flights: Flights) -> tuple[str, str, str]:
    best = rms_errors(_get(flights, "disturbance-0.1/INDI-TW").record)
    parts, reasons = [], []
    for law in ("NDI-TW", "INDI"):
        worse = rms_errors(_get(flights, f"disturbance-0.1/{law}").record) > best
        parts += list(worse)
        reasons += [f"{law} not larger in {a}" for a, w in zip("alpha beta sigma".split(), worse,
                                                               strict=True) if not w]
    return _rms_text(flights, "disturbance-0.1"), _scale(parts), "; ".join(reasons)


def disturbance_indi_stable(flights: Flights) -> tuple[str, str, str]:
    parts = [tracks(_get(flights, f"disturbance-0.1/{law}")) for law in ("INDI", "INDI-TW")]
    reason = "" if all(parts) else "does not track (criterion: completed, inside the " \
        f"database, RMS < {TRACKING_RMS_DEG:g} deg)"
    return _rms_text(flights, "disturbance-0.1", ("INDI", "INDI-TW")), _scale(parts), reason


def disturbance_ndi_tw_fails(flights: Flights) -> tuple[str, str, str]:
    flight = _get(flights, "disturbance-0.1/NDI-TW")
    fails = not tracks(flight)
    reason = "" if fails else "NDI-TW stays bounded: completed inside the database with every " \
        f"RMS error below {TRACKING_RMS_DEG:g} deg (larger than INDI-TW's, see D2)"
    return _rms_text(flights, "disturbance-0.1", ("NDI-TW",)), HOLDS if fails else FAILS, reason


def high_gains_reduce_errors(flights: Flights) -> tuple[str, str, str]:
    single = rms_errors(_get(flights, "disturbance-0.1/NDI-TW").record)
    doubled = rms_errors(_get(flights, "ndi-tw-2k/NDI-TW-2K").record)
    lower = list(doubled < single)
    reason = "; ".join(f"not lower in {a}" for a, ok in zip(("alpha", "beta", "sigma"), lower,
                                                              strict=True) if not ok)
    return (f"RMS alpha/beta/sigma [deg] K {fmt_angles(single)}, 2K {fmt_angles(doubled)}",
            _scale(lower), reason)


def high_gains_chatter(flights: Flights) -> tuple[str, str, str]:
    single = chattering(_get(flights, "disturbance-0.1/NDI-TW").record, SETTLE_S)
    doubled = chattering(_get(flights, "ndi-tw-2k/NDI-TW-2K").record, SETTLE_S)
    ratio = _ratio(doubled, single)
    verdict = HOLDS if ratio >= CHATTER_ARISES else PARTLY if ratio > 1 else FAILS
    reason = "" if verdict == HOLDS else f"chattering ratio {ratio:.3g} (< {CHATTER_ARISES:g})"
    return (f"fin-command total variation after {SETTLE_S:g} s: K {single:.3g}, 2K "
            f"{doubled:.3g} deg/s (ratio {ratio:.3g})", verdict, reason)


def _after_fault(flights: Flights, scenario: str, laws=LAWS) -> str:
    fault = _fault_time(_get(flights, f"{scenario}/{laws[0]}"))
    return "after the fault, " + _rms_text(flights, scenario, laws, fault)


def fault_ndi_tw_fails(flights: Flights) -> tuple[str, str, str]:
    flight = _get(flights, "fault/NDI-TW")
    fails = not tracks(flight, _fault_time(flight))
    return (_after_fault(flights, "fault", ("NDI-TW",)), HOLDS if fails else FAILS,
            "" if fails else "NDI-TW keeps tracking after the fault")


def fault_incremental_recover(flights: Flights) -> tuple[str, str, str]:
    parts = []
    for law in ("INDI", "INDI-TW"):
        flight = _get(flights, f"fault/{law}")
        parts.append(tracks(flight, _fault_time(flight)))
    reason = "" if all(parts) else "an incremental law does not track after the fault"
    return _after_fault(flights, "fault", ("INDI", "INDI-TW")), _scale(parts), reason


def fault_indi_tw_better(flights: Flights) -> tuple[str, str, str]:
    fault = _fault_time(_get(flights, "fault/INDI-TW"))
    better = list(rms_errors(_get(flights, "fault/INDI-TW").record, fault)
                  < rms_errors(_get(flights, "fault/INDI").record, fault))
    reason = "; ".join(f"INDI-TW not smaller in {a}" for a, ok in
                       zip(("alpha", "beta", "sigma"), better, strict=True) if not ok)
    return _after_fault(flights, "fault", ("INDI-TW", "INDI")), _scale(better), reason


def _diverge_and_recover(flights: Flights, scenario: str) -> tuple[str, str, str]:
    texts, parts, reasons = [], [], []
    for law in ("INDI", "INDI-TW"):
        flight = _get(flights, f"{scenario}/{law}")
        rec = Recovery.of(flight.record, _fault_time(flight))
        recovered = rec.recovery_s is not None and rec.recovery_s <= QUICK_RECOVERY_S
        texts.append(f"{law}: |e| {rec.before:.3g} deg before, peak {rec.peak:.3g} deg at "
                     f"+{rec.peak_time - rec.fault_time:.2f} s, recovered "
                     + ("never" if rec.recovery_s is None else f"+{rec.recovery_s:.2f} s"))
        parts += [rec.diverges, recovered]
        if not rec.diverges:
            reasons.append(f"{law}: no visible excursion (peak < 2x the error before)")
        if not recovered:
            reasons.append(f"{law}: not back within {QUICK_RECOVERY_S:g} s")
    return "; ".join(texts), _scale(parts), "; ".join(reasons)


def fault_diverge_recover(flights: Flights) -> tuple[str, str, str]:
    return _diverge_and_recover(flights, "fault")


def loaded_fault_diverge_recover(flights: Flights) -> tuple[str, str, str]:
    return _diverge_and_recover(flights, "fault-loaded")


def _delta_1_reallocated(flights: Flights, scenario: str) -> tuple[str, str, str]:
    texts, parts, reasons = [], [], []
    for law in ("INDI", "INDI-TW"):
        flight = _get(flights, f"{scenario}/{law}")
        shares = FinShares.of(flight.record, _fault_time(flight))
        near_zero = shares.after[0] <= NEAR_ZERO * shares.before[0]
        less = shares.share_after < shares.share_before
        texts.append(f"{law}: mean |delta_1| {shares.before[0]:.3g} -> {shares.after[0]:.3g} "
                     f"deg, share of the elevons {shares.share_before:.2f} -> "
                     f"{shares.share_after:.2f}")
        parts += [near_zero, less]
        if not near_zero:
            reasons.append(f"{law}: delta_1 not near zero ({shares.after[0]:.3g} deg after)")
        if not less:
            reasons.append(f"{law}: fin 1's share does not drop")
    return "; ".join(texts), _scale(parts), "; ".join(reasons)


def fault_delta_1_near_zero(flights: Flights) -> tuple[str, str, str]:
    return _delta_1_reallocated(flights, "fault")


def loaded_fault_delta_1_near_zero(flights: Flights) -> tuple[str, str, str]:
    return _delta_1_reallocated(flights, "fault-loaded")


def fault_healthy_fins_respond(flights: Flights) -> tuple[str, str, str]:
    texts, parts = [], []
    for law in ("INDI", "INDI-TW"):
        flight = _get(flights, f"fault-loaded/{law}")
        after, before = fin_response(flight.record, _fault_time(flight))
        moved = list(after[1:] > IMMEDIATE * before[1:])
        parts += moved
        texts.append(f"{law}: fins 2-4 move {fmt_angles(after[1:])} deg within 0.5 s "
                     f"(drift before {fmt_angles(before[1:])})")
    reason = "" if all(parts) else "a healthy fin does not respond within 0.5 s"
    return "loaded fault; " + "; ".join(texts), _scale(parts), reason


def fault_residual_larger_for_ndi_tw(flights: Flights) -> tuple[str, str, str]:
    values = {law: _get(flights, f"fault/{law}").metrics["residual_norm_rad_per_s2"]["rms"]
              for law in ("NDI-TW", "INDI-TW")}
    larger = values["NDI-TW"] > values["INDI-TW"]
    return ("RMS residual norm [rad/s^2] " + ", ".join(f"{k} {v:.3g}" for k, v in values.items())
            + f" (ratio {_ratio(values['NDI-TW'], values['INDI-TW']):.3g})",
            HOLDS if larger else FAILS, "" if larger else "NDI-TW's residual is not larger")


def noise_still_tracks(flights: Flights) -> tuple[str, str, str]:
    flight = _get(flights, "fault-noise/INDI-TW-noise")
    fault = _fault_time(flight)
    ok = tracks(flight, fault)
    return (f"after the fault, RMS alpha/beta/sigma {fmt_angles(rms_errors(flight.record, fault))}"
            " deg", HOLDS if ok else FAILS, "" if ok else "does not track after the fault")


def noise_not_much_worse(flights: Flights) -> tuple[str, str, str]:
    noisy, clean = _get(flights, "fault-noise/INDI-TW-noise"), _get(flights, "fault/INDI-TW")
    fault = _fault_time(clean)
    ratio = rms_errors(noisy.record, fault) / rms_errors(clean.record, fault)
    rows = window(clean.record, fault)
    if noisy.record.fin_effective is None or clean.record.fin_effective is None or \
            len(noisy.record.time) != len(clean.record.time):
        raise _Missing("the noisy and noiseless flights' fins are not on one time grid")
    change = float(np.sqrt(np.mean((noisy.record.fin_effective[rows]
                                    - clean.record.fin_effective[rows]) ** 2))
                   / np.sqrt(np.mean(clean.record.fin_effective[rows] ** 2)))
    parts = [bool(np.all(ratio <= NOT_MUCH)), change <= FIN_CHANGE_NOT_MUCH]
    reasons = []
    if not parts[0]:
        reasons.append(f"an RMS error grows by more than a factor {NOT_MUCH:g}")
    if not parts[1]:
        reasons.append(f"fins differ by {change:.3g} of their RMS (> {FIN_CHANGE_NOT_MUCH:g})")
    return (f"after the fault, RMS ratio noisy / noiseless INDI-TW {fmt_angles(ratio)}; "
            f"fin deflections' RMS difference {change:.3g} of their RMS", _scale(parts),
            "; ".join(reasons))


Judge = Callable[[Flights], tuple[str, str, str]]

CLAIMS: tuple[tuple[str, str, str, Judge], ...] = (
    ("N1", "A nominal", "All the controllers can precisely track the attitude commands during "
     "the whole reentry phase (Fig. 2).", nominal_precise),
    ("N2", "A nominal", "Only small errors arise during the AOA transition intervals.",
     nominal_transitions),
    ("N3", "A nominal", "Both NDI-TW and INDI-TW have almost the same performance.",
     nominal_ndi_tw_like_indi_tw),
    ("N4", "A nominal", "INDI creates slightly larger errors.", nominal_indi_slightly_worse),
    ("N5", "A nominal", "Smooth and normal control commands are generated by all controllers "
     "(Fig. 3).", nominal_smooth_commands),
    ("N6", "A nominal", "The vehicle tracks the reference trajectory precisely with small "
     "deviations (Fig. 4).", nominal_trajectory),
    ("D1", "B disturbance", "With d_bar = 0.01 the tracking performance is rarely influenced "
     "compared to Fig. 2 (Fig. 5).", disturbance_small_rarely_matters),
    ("D2", "B disturbance", "With d_bar = 0.1, NDI-TW and INDI create larger tracking errors "
     "than INDI-TW (Fig. 6).", disturbance_indi_tw_best),
    ("D3", "B disturbance", "INDI and INDI-TW still ensure stable tracking with d_bar = 0.1.",
     disturbance_indi_stable),
    ("D4", "B disturbance", "NDI-TW cannot ensure stable tracking with d_bar = 0.1.",
     disturbance_ndi_tw_fails),
    ("D5", "B 2K gains", "The tracking errors of NDI-TW are reduced by doubled gains (Fig. 7).",
     high_gains_reduce_errors),
    ("D6", "B 2K gains", "But chattering arises with the doubled gains.", high_gains_chatter),
    ("F1", "C fault", "NDI-TW is incapable of handling the fault: the states leave the "
     "references with large errors (Figs. 8, 9).", fault_ndi_tw_fails),
    ("F2", "C fault", "INDI and INDI-TW succeed in the tracking mission.",
     fault_incremental_recover),
    ("F3", "C fault", "INDI-TW has better performance and smaller errors than INDI.",
     fault_indi_tw_better),
    ("F4", "C fault", "The attitudes under INDI and INDI-TW diverge first after the fault but "
     "are quickly driven back (fault at 10 s).", fault_diverge_recover),
    ("F4L", "C fault (loaded)", "The same, for the fault where fin 1 carries its largest load.",
     loaded_fault_diverge_recover),
    ("F5", "C fault", "delta_1 under INDI and INDI-TW is near zero after the fault, so the "
     "vehicle depends less on the left elevon (Fig. 10; fault at 10 s).",
     fault_delta_1_near_zero),
    ("F5L", "C fault (loaded)", "The same, for the fault where fin 1 carries its largest load.",
     loaded_fault_delta_1_near_zero),
    ("F6", "C fault (loaded)", "The other three actuators respond immediately to the faulty "
     "one (Fig. 10).", fault_healthy_fins_respond),
    ("F7", "C fault", "The uncertainty residual's norm under NDI-TW is greater than under "
     "INDI-TW (Fig. 11).", fault_residual_larger_for_ndi_tw),
    ("Z1", "C noise", "With sensor noise and the low-pass filter, INDI-TW's tracking errors are "
     "acceptable (Fig. 12).", noise_still_tracks),
    ("Z2", "C noise", "The tracking performance and the fin deflections are not affected much "
     "compared to noiseless INDI-TW (Figs. 12, 13 vs 8, 10).", noise_not_much_worse),
)
"""Every claim of Section IV: identifier, section, the paper's words, the judge."""


def judge_all(flights: Flights) -> list[Verdict]:
    """Every claim of :data:`CLAIMS` judged from ``flights``."""
    verdicts = []
    for ident, section, claim, judge in CLAIMS:
        try:
            with np.errstate(divide="ignore", invalid="ignore"):  # a zero RMS: ratio inf/NaN
                measured, verdict, reason = judge(flights)
        except _Missing as missing:
            measured, verdict, reason = "", NOT_MEASURED, str(missing)
        verdicts.append(Verdict(ident, section, claim, measured, verdict, reason))
    return verdicts
