"""The paper report's measures and verdicts on synthetic flights whose answers are known in
closed form: the verdicts follow the numbers (change the flights, the verdict changes), a missing
flight is 'not measured', and the recovery, fin-share and response measures give their closed
forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from reentry.flight_results import FlightRecord
from reentry.paper.cases import CASES, Case, Flown
from reentry.paper.claims import (
    CLAIMS,
    FAILS,
    HOLDS,
    NOT_MEASURED,
    PARTLY,
    VERDICTS,
    judge_all,
)
from reentry.paper.measures import FinShares, Recovery, fin_response, rms_errors, tracks

DT = 0.005
DURATION = 40.0
FAULT = 10.0


def _record(errors_deg: tuple[float, float, float] = (0.1, 0.1, 0.1),
            fins: np.ndarray | None = None, excursion: tuple[float, float] | None = None
            ) -> FlightRecord:
    """A flight whose attitude errors are square waves of the given RMS [deg] (sign flipping
    every sample: RMS = amplitude exactly), optionally plus an excursion (amplitude [deg], time
    constant [s]) on alpha from the fault on; commands a slow alpha ramp."""
    t = DT * np.arange(round(DURATION / DT) + 1)
    n = len(t)
    sign = (-1.0) ** np.arange(n)
    errors = np.radians(np.outer(sign, errors_deg))
    if excursion is not None:
        amplitude, tau = excursion
        errors[:, 0] = np.radians(errors_deg[0]) + np.where(
            t >= FAULT, np.radians(amplitude) * np.exp(-(t - FAULT) / tau), 0.0)
        errors[:, 1:] = 0.0
    commands = np.column_stack([np.radians(10 + 0.01 * t), np.zeros(n), np.zeros(n)])
    fin_positions = np.zeros((n, 4)) if fins is None else fins
    return FlightRecord(time=t, attitude=commands + errors, commands=commands,
                        fin_commands=fin_positions, fin_positions=fin_positions,
                        fin_effective=fin_positions, residual_norm=np.full(n, 0.1),
                        trajectory={"mach": np.full(n, 10.0)})


def _flown(case: Case, record: FlightRecord, fault: bool = False, residual: float = 0.1,
           status: str = "completed") -> Flown:
    parameters = {"actuator.fault_fin": 1, "actuator.fault_type": 1,
                  "actuator.fault_time": FAULT} if fault else {}
    summary = {"status": status, "settings": {"parameters": parameters},
               "flight": {"left_envelope_at_s": None,
                          "residual_norm_rad_per_s2": {"rms": residual}}}
    return Flown(case, record, summary)


def _case(key: str) -> Case:
    return next(case for case in CASES if case.key == key)


def test_every_claim_is_judged_and_missing_flights_are_not_measured():
    verdicts = judge_all({})
    assert [v.ident for v in verdicts] == [c[0] for c in CLAIMS]
    assert {v.verdict for v in verdicts} == {NOT_MEASURED}
    assert all("left no results" in v.reason for v in verdicts)


@pytest.mark.parametrize(("indi_tw", "verdict"), [
    ((0.1, 0.1, 0.1), HOLDS),     # NDI-TW 0.12: ratio 1.2, "almost the same"
    ((0.05, 0.05, 0.05), PARTLY),  # ratio 2.4: within 3, not within 1.5
    ((0.01, 0.01, 0.01), FAILS),   # ratio 12
])
def test_almost_the_same_follows_the_ratio_of_the_flights(indi_tw, verdict):
    flights = {
        "nominal/NDI-TW": _flown(_case("nominal/NDI-TW"), _record((0.12, 0.12, 0.12))),
        "nominal/INDI-TW": _flown(_case("nominal/INDI-TW"), _record(indi_tw)),
    }
    n3 = next(v for v in judge_all(flights) if v.ident == "N3")
    assert n3.verdict == verdict
    assert f"{0.36 / sum(indi_tw):.3g}" in n3.measured


def test_the_fault_claims_follow_which_law_tracks():
    def fault(law: str, rms: float) -> Flown:
        return _flown(_case(f"fault/{law}"), _record((rms, rms, rms)), fault=True)

    flights = {"fault/NDI-TW": fault("NDI-TW", 5.0), "fault/INDI": fault("INDI", 0.3),
               "fault/INDI-TW": fault("INDI-TW", 0.2)}
    verdicts = {v.ident: v.verdict for v in judge_all(flights)}
    assert (verdicts["F1"], verdicts["F2"], verdicts["F3"]) == (HOLDS, HOLDS, HOLDS)
    flights["fault/NDI-TW"] = fault("NDI-TW", 0.5)   # NDI-TW now tracks: F1 does not hold
    flights["fault/INDI"] = fault("INDI", 0.1)       # and INDI beats INDI-TW: F3 neither
    verdicts = {v.ident: v for v in judge_all(flights)}
    assert verdicts["F1"].verdict == FAILS and "keeps tracking" in verdicts["F1"].reason
    assert verdicts["F3"].verdict == FAILS and verdicts["F3"].reason


def test_a_failed_flight_does_not_track_whatever_its_errors():
    record = _record((0.1, 0.1, 0.1))
    assert tracks(_flown(_case("nominal/INDI"), record))
    assert not tracks(_flown(_case("nominal/INDI"), record, status="failed"))


def test_square_wave_errors_have_their_rms():
    record = _record((0.1, 0.2, 0.3))
    assert rms_errors(record) == pytest.approx([0.1, 0.2, 0.3], rel=1e-12)


def test_recovery_of_an_exponential_excursion_takes_tau_ln_10():
    amplitude, tau, base = 2.0, 0.8, 0.1
    record = _record((base, 0.0, 0.0), excursion=(amplitude, tau))
    rec = Recovery.of(record, FAULT)
    assert rec.before == pytest.approx(base, rel=1e-12)
    assert rec.peak == pytest.approx(base + amplitude, rel=1e-12)
    assert rec.peak_time == pytest.approx(FAULT)
    assert rec.diverges
    # within 10 % of the excursion once exp(-x / tau) <= 0.1: x = tau ln 10, to one sample
    assert rec.recovery_s == pytest.approx(tau * math.log(10), abs=DT)


def test_fin_shares_and_the_response_to_the_fault():
    t = DT * np.arange(round(DURATION / DT) + 1)
    after = t >= FAULT
    fins = np.radians(np.column_stack([
        np.where(after, 1.0, 4.0),                            # fin 1: 4 deg, then 1 deg
        np.where(after, 3.0 * np.minimum(t - FAULT, 0.2) / 0.2, 0.0),  # fin 2 ramps by 3 deg
        np.full_like(t, -4.0),                                # fin 3 holds -4 deg
        np.zeros_like(t)]))
    record = _record(fins=fins)
    shares = FinShares.of(record, FAULT)
    assert shares.share_before == pytest.approx(0.5)
    assert shares.share_after == pytest.approx(1 / 5)
    moved, drift = fin_response(record, FAULT)
    assert moved[1] == pytest.approx(3.0) and drift[1] == 0.0
    assert moved[2] == 0.0


def test_verdicts_are_the_declared_ones():
    flights = {case.key: _flown(case, _record(), fault=case.scenario.startswith("fault"))
               for case in CASES}
    for verdict in judge_all(flights):
        assert verdict.verdict in VERDICTS
        assert verdict.verdict == NOT_MEASURED or verdict.measured
