"""The paper report (``python -m reentry.paper``) from full flights through the FMUs: its
structure (every figure drawn and linked, every claim judged from the flights) and the paper's
findings this project reproduces, read from the report's own verdicts (docs/scenarios.md, "The
paper, figure by figure").

The verdicts' definitions and thresholds are in :mod:`reentry.paper.claims`; their logic is tested
on synthetic flights in tests/reentry/test_paper_claims.py. Here the real flights decide.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from reentry.paper.cases import CASES
from reentry.paper.claims import CLAIMS, HOLDS, NOT_MEASURED, VERDICTS
from reentry.paper.report import FIGURES
from tests.e2e.e2e_support import PAPER, run_cli

pytestmark = pytest.mark.slow

REPORT_TIMEOUT = 3600.0
"""17 full flights, two at a time, on a loaded 2-core machine."""


@pytest.fixture(scope="module")
def report(archives, tmp_path_factory) -> Path:
    """The report's folder, flown once from the session's archives."""
    out = tmp_path_factory.mktemp("paper")
    folder = next(iter(archives.values())).parent
    done = run_cli(PAPER, "--scenarios", folder, "--no-build", "--jobs", 2, "--quiet",
                   "--out", out, timeout=REPORT_TIMEOUT)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def verdicts(report) -> dict[str, dict]:
    claims = json.loads((report / "claims.json").read_text(encoding="utf-8"))
    return {claim["ident"]: claim for claim in claims}


def test_every_figure_is_drawn_and_linked_and_every_flight_reported(report):
    text = (report / "report.md").read_text(encoding="utf-8")
    for figure in FIGURES:
        assert (report / figure.file).stat().st_size > 10_000, figure.file
        assert f"]({figure.file})" in text
    for case in CASES:
        assert f"| {case.key} | completed |" in text


def test_every_claim_is_judged_from_the_flights(verdicts, report):
    text = (report / "report.md").read_text(encoding="utf-8")
    assert list(verdicts) == [ident for ident, *_ in CLAIMS]
    for ident, claim in verdicts.items():
        assert claim["verdict"] in VERDICTS and claim["verdict"] != NOT_MEASURED, ident
        assert claim["measured"], ident
        assert claim["verdict"] == HOLDS or claim["reason"], ident
        assert f"| {ident} |" in text


REPRODUCED = ("N1", "N2", "N3", "N4", "N5", "D2", "D3", "D5", "F1", "F2", "F3", "F4", "F6",
              "F7", "Z1")
"""The paper's findings this project reproduces (docs/scenarios.md lists the others and why)."""


@pytest.mark.parametrize("ident", REPRODUCED)
def test_the_paper_finding_holds(verdicts, ident):
    claim = verdicts[ident]
    assert claim["verdict"] == HOLDS, f"{ident}: {claim['measured']} ({claim['reason']})"


@pytest.mark.xfail(strict=True, reason="our NDI-TW stays bounded at d_bar = 0.1 (larger errors "
                   "than INDI-TW, still inside the tracking bound): see docs/scenarios.md")
def test_with_d_bar_0_1_ndi_tw_fails_to_track(verdicts):
    assert verdicts["D4"]["verdict"] == HOLDS
