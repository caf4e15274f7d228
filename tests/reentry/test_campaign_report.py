"""The reentry campaign report on a synthetic campaign: the criteria's verdicts, the success
rates, the worst flights and their replay commands, the figures."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from hvfmu.control.laws import law_named
from orchestration.campaigns.application import installed_application
from orchestration.campaigns.results import FLIGHT_COLUMNS, Campaign
from orchestration.campaigns.stats import clopper_pearson
from reentry.campaign import HISTORY, NOISE_SEEDS, variant
from reentry.campaign.criteria import GUIDED, TARGET, criteria, judge, terminal_errors
from reentry.campaign.report import write_report

VARIANTS = ("NDI-TW", "INDI-TW")


def _row(run: int, law: str, rms: float, heat: float, status: str = "completed") -> dict:
    row = {"run": run, "variant": law, "status": status, "message": "" if status == "completed"
           else "t = 3.0 s, component 'vehicle': output h is nan", "steps": 10,
           "planned_steps": 10, "end_time_s": 236.3, "wall_time_s": 1.0, "worker": "w:1",
           "sets": [f"vehicle.k_Cm={1 + run / 100!r}", f"controller.law={law}"],
           "vehicle.k_Cm": 1 + run / 100}
    for angle in ("alpha", "beta", "sigma"):
        row[f"flight.overall.rms_error_deg.{angle}"] = rms
    row |= {"flight.peak.qbar_Pa": 9e4, "flight.peak.load_factor_g": 4.7,
            "flight.peak.heat_flux_W_per_m2": heat, "flight.left_envelope_at_s": None,
            "flight.overall.chattering_deg_per_s": 0.4}
    row |= {f"flight.final.{name}": target + 1.0 for name, target in TARGET.items()}
    return row


def _campaign(tmp_path, source: str = "reference") -> Campaign:
    rows = []
    for run in range(20):
        rows.append(_row(run, "NDI-TW", 0.2 + run * 0.05, 1.3e6))  # runs >= 17 over 1 deg
        rows.append(_row(run, "INDI-TW", 0.3, 1.3e6 if run != 4 else 1.5e6,
                         "failed" if run == 7 else "completed"))
    runs = pd.DataFrame(rows)
    times = np.arange(0.0, 5.0, 0.5)
    histories = pd.DataFrame([{"run": r["run"], "variant": r["variant"], "time": t,
                               **{f"vehicle.{a}": 0.1 * t for a in ("alpha", "beta", "sigma")},
                               **{f"{source}.{a}_c": 0.1 * t - 0.01 * r["run"]
                                  for a in ("alpha", "beta", "sigma")},
                               "vehicle.qbar": 1e4 * t, "vehicle.load_factor": t,
                               "vehicle.heat_flux": 2e5 * t} for r in rows for t in times])
    manifest = {"scenario": "ssp/nominal.ssp", "stop_time": None, "seed": 1, "runs": 20,
                "dispersions": "d.toml", "noise_seeds": [], "variants": list(VARIANTS),
                "command": ["python", "orchestration/campaign.py", "ssp/nominal.ssp"]}
    metrics = tuple(c for c in runs.columns if c not in FLIGHT_COLUMNS and c != "vehicle.k_Cm")
    return Campaign(tmp_path, runs, histories, manifest, ("vehicle.k_Cm",), metrics, VARIANTS)


def test_the_verdicts_follow_the_stated_limits(tmp_path):
    campaign = _campaign(tmp_path)
    runs = pd.concat([campaign.runs, terminal_errors(campaign.runs)], axis=1)
    found = criteria(runs, whole_flight=True)
    assert {c.group for c in found} == {"tracking", "path", "terminal"}
    verdicts = judge(runs, found)
    ndi = runs["variant"] == "NDI-TW"
    # RMS 0.2 + 0.05 run <= 1 deg for runs 0..16
    assert list(verdicts.success[ndi]) == [r <= 16 for r in range(20)]
    indi = runs[~ndi]
    failing = set(indi.loc[~verdicts.success[~ndi], "run"])
    assert failing == {4, 7}  # heat flux 1500 kW/m^2 > 1.05 x 1300; a failed flight
    assert verdicts.worst_ratio[indi.index[7]] == math.inf
    assert verdicts.worst_criterion[indi.index[4]] == "peak heat flux"
    assert criteria(runs, whole_flight=False) == [c for c in found if c.group != "terminal"]


def test_a_guided_campaign_is_held_to_the_guidance_goals(tmp_path):
    """Histories with the guidance's commands: the report's terminal and path limits are the
    guidance's (500 m, 0.3 deg, 0.5 deg; 3 %), and a flight 1 deg off in flight-path angle at
    V_f fails them where the open-loop box (1 deg) lets it pass."""
    campaign = _campaign(tmp_path, "guidance")
    write_report(tmp_path, campaign)
    report = (tmp_path / "report.md").read_text()
    assert "| terminal | \\|terminal gamma error\\| | 0.3 deg |" in report
    assert "| path | \\|peak heat flux\\| | 1.339e+06 W/m^2 |" in report  # 1300 kW/m^2 + 3 %
    assert "held to its goals" in report
    runs = pd.concat([campaign.runs, terminal_errors(campaign.runs)], axis=1)
    assert not judge(runs, criteria(runs, True, GUIDED)).success.any()  # every final gamma +1
    assert judge(runs, criteria(runs, True)).success.any()


def test_the_report_states_rates_intervals_and_replays_the_worst(tmp_path):
    campaign = _campaign(tmp_path)
    files = write_report(tmp_path, campaign)
    assert files[0] == "report.md"
    assert {"fig-envelope-errors.png", "fig-envelope-loads.png", "fig-cdf.png",
            "fig-terminal.png"} <= set(files)
    assert all((tmp_path / name).stat().st_size > 0 for name in files)
    text = (tmp_path / "report.md").read_text(encoding="utf-8")
    low, high = clopper_pearson(17, 20)
    assert f"| NDI-TW | 20 | 17 | 0.850 | [{low:.3f}, {high:.3f}] |" in text
    assert "| INDI-TW | 20 | 18 | 0.900 |" in text
    # the failed flight ranks first, its replay command sets its values
    worst = text.split("## The ten worst flights")[1]
    assert worst.index("| INDI-TW | 7 | failed |") < worst.index("| NDI-TW | 19 |")
    assert "python orchestration/run.py ssp/nominal.ssp --set vehicle.k_Cm=1.07 --set " \
           "controller.law=INDI-TW" in worst
    assert "`vehicle.k_Cm`" in text.split("## Sensitivities")[1]


def test_a_variant_is_the_law_with_its_paper_gains():
    assert variant("INDI") == (f"controller.law={law_named('INDI').code}", "controller.k1=0.0",
                               "controller.k2=0.0", "controller.k3=2.2", "controller.k4=2.0")
    with pytest.raises(ValueError, match="unknown law 'PID'"):
        variant("PID")


def test_the_campaign_application_is_installed_as_an_entry_point():
    application = installed_application()
    assert application.name == "reentry" and application.write_report is write_report
    assert application.noise_seeds == NOISE_SEEDS and application.history == HISTORY
    assert application.variants(None) == {"scenario": ()}
    assert list(application.variants(["INDI-TW", "INDI"])) == ["INDI-TW", "INDI"]
