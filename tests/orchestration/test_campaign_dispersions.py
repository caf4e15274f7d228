"""Dispersion files and the plan drawn from them: formats, one-line errors, the draws'
distributions and their independence of the number of runs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from orchestration.campaigns.dispersions import Choice, Normal, Uniform, load_dispersions
from orchestration.campaigns.plan import draw
from orchestration.errors import ScenarioError

REPO = Path(__file__).resolve().parents[2]


def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "dispersions.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_three_distributions_and_both_name_forms(tmp_path):
    read = load_dispersions(_file(tmp_path, """
description = "test"
[vehicle.k_Cm]
distribution = "normal"
mean = 1.0
std = 0.1
low = 0.8
["actuator.fault_fin"]
distribution = "choice"
values = [1, 2]
[vehicle.k_rho]
distribution = "uniform"
low = 0.9
high = 1.1
"""))
    assert read.description == "test"
    assert read.variables == {"vehicle.k_Cm": Normal(1.0, 0.1, 0.8, None),
                              "actuator.fault_fin": Choice((1, 2)),
                              "vehicle.k_rho": Uniform(0.9, 1.1)}


@pytest.mark.parametrize(("text", "expected"), [
    ('[vehicle.k_Cm]\ndistribution = "gamma"', "distribution 'gamma' is not one of normal"),
    ('[vehicle.k_Cm]\ndistribution = "normal"\nmean = 1.0', "a normal distribution needs std"),
    ('[vehicle.k_Cm]\ndistribution = "normal"\nmean = 1.0\nstd = -1.0', "std must not be"),
    ('[vehicle.k_Cm]\ndistribution = "uniform"\nlow = 2.0\nhigh = 1.0', "uniform needs low < high"),
    ('[vehicle.k_Cm]\ndistribution = "uniform"\nlow = 0.0\nhigh = 1.0\nmean = 1.0',
     "unknown key(s) mean"),
    ('[vehicle.k_Cm]\ndistribution = "choice"\nvalues = []', "'values' must be a non-empty"),
    ('[vehicle.k_Cm]\ndistribution = "normal"\nmean = "1"\nstd = 0.1', "'mean' must be a finite"),
    ('[k_Cm]\ndistribution = "normal"\nmean = 1.0\nstd = 0.1', "expected a component.variable"),
    ('description = "nothing"', "no dispersed variable"),
    ('[vehicle.k_Cm\n', "not valid TOML"),
])
def test_a_bad_file_is_one_line_naming_the_table(tmp_path, text, expected):
    with pytest.raises(ScenarioError) as caught:
        load_dispersions(_file(tmp_path, text))
    message = str(caught.value)
    assert expected in message and "\n" not in message
    assert str(tmp_path / "dispersions.toml") in message


def test_a_missing_file_is_bad_input(tmp_path):
    with pytest.raises(ScenarioError, match="cannot read the dispersion file"):
        load_dispersions(tmp_path / "none.toml")


def test_a_truncated_normal_stays_inside_and_has_the_truncated_mean():
    rng = np.random.default_rng(11)
    half = Normal(0.0, 1.0, 0.0, None)
    values = np.array([half.draw(rng) for _ in range(20000)])
    assert values.min() >= 0.0
    # the half-normal's mean sqrt(2 / pi); 5 standard errors (std sqrt(1 - 2/pi) / sqrt(n))
    assert abs(values.mean() - math.sqrt(2 / math.pi)) < 5 * math.sqrt(1 - 2 / math.pi) / math.sqrt(
        len(values))
    tight = Normal(1.0, 0.1, 0.9, 1.1)
    assert all(0.9 <= tight.draw(rng) <= 1.1 for _ in range(2000))


def _dispersions(tmp_path):
    return load_dispersions(_file(tmp_path, """
[vehicle.k_Cm]
distribution = "normal"
mean = 1.0
std = 0.1
[actuator.fault_fin]
distribution = "choice"
values = [1, 2, 3, 4]
"""))


def test_a_run_s_values_depend_on_the_seed_and_its_index_only(tmp_path):
    dispersions = _dispersions(tmp_path)
    types = {"vehicle.k_Cm": "Real", "actuator.fault_fin": "Integer", "vehicle.seed": "Integer"}
    small = draw(dispersions, ("vehicle.seed",), types, 3, seed=5)
    large = draw(dispersions, ("vehicle.seed",), types, 10, seed=5)
    assert small.texts == large.texts[:3]
    assert len(set(large.texts)) == 10
    assert draw(dispersions, ("vehicle.seed",), types, 3, seed=6).texts != small.texts
    seeds = large.values["vehicle.seed"]
    assert all(0 <= s < 2**31 for s in seeds) and len(set(seeds)) == 10
    assert small.texts[0][1].startswith("actuator.fault_fin=") and "." not in \
        small.texts[0][1].split("=")[1]


def test_the_shipped_dispersion_files_read(tmp_path):
    files = sorted((REPO / "ssp" / "dispersions").glob("*.toml"))
    assert len(files) >= 3
    for path in files:
        assert load_dispersions(path).description
