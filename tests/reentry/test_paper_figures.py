"""The paper report's figures on synthetic flights: every paper figure is drawn from the cases it
names, and a campaign's envelopes are drawn beside the single flights with the band the
dispersed flights span."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reentry.paper import figures
from reentry.paper.cases import CASES
from reentry.paper.report import FIGURES, write_figures
from tests.reentry.test_paper_claims import _flown, _record


def test_every_paper_figure_is_drawn_from_its_cases(tmp_path):
    flights = {case.key: _flown(case, _record(), fault=case.scenario.startswith("fault"))
               for case in CASES}
    written = write_figures(flights, tmp_path)
    assert written == {spec.file: None for spec in FIGURES}
    assert all((tmp_path / spec.file).stat().st_size > 10_000 for spec in FIGURES)
    missing = write_figures({}, tmp_path)
    assert all(reason.startswith("no results for") for reason in missing.values())
    assert not any((tmp_path / spec.file).exists() for spec in FIGURES)


def test_campaign_envelopes_span_the_dispersed_flights():
    nominal = [_flown(case, _record()) for case in CASES if case.scenario == "nominal"]
    times = np.arange(0.0, 40.0, 0.5)
    rows = []
    for law in ("INDI-TW", "INDI"):
        for run, offset in enumerate((-0.01, 0.0, 0.01)):  # alpha errors of -0.01, 0, 0.01 rad
            rows += [{"run": run, "variant": law, "time": t, "vehicle.alpha": 0.2 + offset,
                      "reference.alpha_c": 0.2, "vehicle.beta": 0.0, "reference.beta_c": 0.0,
                      "vehicle.sigma": 0.0, "reference.sigma_c": 0.0} for t in times]
    figure = figures.envelopes_beside_flights(nominal, pd.DataFrame(rows), "test")
    alpha = figure.axes[0]
    bands = alpha.collections
    assert len(bands) == 2  # one band per law the campaign flew, none for NDI-TW
    low, high = np.degrees(-0.01), np.degrees(0.01)
    for band in bands:
        y = band.get_paths()[0].vertices[:, 1]
        # P1 and P99 of (-a, 0, a), linearly interpolated: -/+ (1 - 0.02) a
        assert y.min() == pytest.approx(0.98 * low, rel=1e-12)
        assert y.max() == pytest.approx(0.98 * high, rel=1e-12)
