"""The FMI cross-check folders (fmus/cross_check.py) against the FMUs and the cross-check rules.

(a) Each FMU, re-run with fmpy's simulate_fmu on its committed ``_in.csv`` with the ``_ref.opt``
settings, reproduces the committed ``_ref.csv``. The expected outputs come from the plain-Python
hvfmu components, so this checks the FMI wrapping (variable order, value references, times,
step sizes, initialization). Tolerance: 1e-12 of each column's largest magnitude (at least 1).
The FMU runs the same Python code on the same doubles with the same libraries in this process,
so any wrapping error (an output one step late, two variables swapped, a wrong time) shows as a
difference of the order of the signal's change over one 5 ms step, at least 1e-6 of the
column's scale here; 1e-12 leaves room only for last-bit effects (measured: 0, bit for bit).
(b) The committed files are what ``python -m fmus.cross_check`` writes today, byte for byte.
(c) The layout, the file names, the options and the CSV format follow the rules, checked
directly and with fmpy's validator of cross-check vendor repositories.
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check.validate_vendor_repo import validate_repo
from fmpy.util import read_csv, read_ref_opt_file

from fmus.build import project_version
from fmus.cross_check import DEFAULT_ROOT, MAX_CSV_BYTES, MODELS, RUNTIME_PACKAGES, model_folder, write
from fmus.cross_check_experiments import STEP_SIZE

RELATIVE_TOLERANCE = 1e-12
"""Of each output column's largest magnitude (at least 1); see the module docstring."""

CONSTANT_OUTPUTS = {"HvReference": {"beta_c", "beta_dot_c", "beta_ddot_c"}}
"""Outputs the experiments leave constant: the zero sideslip commands of bank-to-turn."""

_C_FLOAT = re.compile(r"^-?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?$")


def files(model: str, root: Path = DEFAULT_ROOT) -> dict[str, Path]:
    """A model's cross-check files by role (in, ref, opt) and README."""
    folder = model_folder(root, model)
    return {"in": folder / f"{model}_in.csv", "ref": folder / f"{model}_ref.csv",
            "opt": folder / f"{model}_ref.opt", "readme": folder / "README.md"}  # fmt: skip


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory: pytest.TempPathFactory, fmu_path) -> Path:
    """The folders written today, with the session's FMUs copied in."""
    root = tmp_path_factory.mktemp("cross_check")
    write(root, {model: fmu_path(model) for model in MODELS})
    return root


@pytest.mark.parametrize("model", MODELS)
def test_fmu_rerun_on_the_committed_inputs_matches_the_reference(model, fmu_dir):
    paths = files(model)
    options = read_ref_opt_file(str(paths["opt"]))
    reference = read_csv(str(paths["ref"]))
    names = list(reference.dtype.names[1:])
    inputs = read_csv(str(paths["in"])) if paths["in"].is_file() else None
    messages = []
    result = simulate_fmu(
        str(fmu_dir(model)), start_time=options["StartTime"], stop_time=options["StopTime"],
        output_interval=options["StepSize"], relative_tolerance=options["RelTol"], input=inputs,
        output=names, debug_logging=True,
        logger=lambda _e, _i, status, _c, text: messages.append((status, text)),
    )  # fmt: skip
    assert [text for status, text in messages if status >= 3] == []
    assert np.array_equal(result["time"], reference["time"])
    for name in names:
        scale = max(1.0, float(np.max(np.abs(reference[name]))))
        difference = float(np.max(np.abs(result[name] - reference[name])))
        assert difference <= RELATIVE_TOLERANCE * scale, f"{model}.{name}: {difference:.3g}"


@pytest.mark.parametrize("model", MODELS)
def test_the_experiment_moves_every_output_it_can(model):
    reference = read_csv(str(files(model)["ref"]))
    constant = {n for n in reference.dtype.names[1:] if np.ptp(reference[n]) == 0}
    assert constant == CONSTANT_OUTPUTS.get(model, set())


@pytest.mark.parametrize("model", MODELS)
def test_committed_files_are_what_the_command_writes_today(model, regenerated):
    committed = model_folder(DEFAULT_ROOT, model)
    written = model_folder(regenerated, model)
    names = sorted(p.name for p in written.iterdir() if p.suffix != ".fmu")
    assert sorted(p.name for p in committed.iterdir() if p.suffix != ".fmu") == names
    for name in names:
        assert (committed / name).read_bytes() == (written / name).read_bytes(), name


def test_fmpy_validates_the_regenerated_tree(regenerated):
    count, results, problems = validate_repo(str(regenerated))
    assert (count, results, problems) == (len(MODELS), 0, [])


def test_fmpy_validator_rejects_a_wrong_name(regenerated, tmp_path):
    """The validator above is not vacuous: a reference column the FMU lacks is reported."""
    source = model_folder(regenerated, "HvActuator")
    target = model_folder(tmp_path, "HvActuator")
    target.mkdir(parents=True)
    for path in source.iterdir():
        target.joinpath(path.name).write_bytes(path.read_bytes())
    ref = target / "HvActuator_ref.csv"
    ref.write_text(ref.read_text().replace('"delta_1"', '"delta_9"', 1))
    _, _, problems = validate_repo(str(tmp_path))
    assert len(problems) == 1 and "delta_9" in problems[0]


@pytest.mark.parametrize("model", MODELS)
def test_layout_names_options_and_csv_follow_the_rules(model, fmu_path):
    folder = model_folder(DEFAULT_ROOT, model)
    assert folder.relative_to(DEFAULT_ROOT).parts == (
        "fmus", "2.0", "cs", "linux64", "hvfmu", project_version(), model)
    description = read_model_description(str(fmu_path(model)))
    assert description.fmiVersion == "2.0" and description.coSimulation is not None
    variables = {v.causality: [] for v in description.modelVariables}
    for v in description.modelVariables:
        variables[v.causality].append(v.name)
    paths = files(model)
    expected = {paths["ref"].name, paths["opt"].name, "README.md"}
    if variables.get("input"):
        expected.add(paths["in"].name)
    assert {p.name for p in folder.iterdir() if p.suffix != ".fmu"} == expected

    keys = [line.split(",")[0] for line in paths["opt"].read_text().splitlines()]
    assert keys == ["StartTime", "StopTime", "StepSize", "RelTol"]
    options = read_ref_opt_file(str(paths["opt"]))
    assert options["StepSize"] == STEP_SIZE == float(description.defaultExperiment.stepSize)

    columns = {"ref": variables["output"]}
    if variables.get("input"):
        columns["in"] = variables["input"]
    for role, names in columns.items():
        path = paths[role]
        assert path.stat().st_size <= MAX_CSV_BYTES
        header, *rows = path.read_text().splitlines()
        assert header == ",".join(f'"{n}"' for n in ["time", *names])
        steps = round((options["StopTime"] - options["StartTime"]) / STEP_SIZE)
        assert len(rows) == steps + 1
        times = []
        for row in rows:
            cells = row.split(",")
            assert len(cells) == len(names) + 1 and all(_C_FLOAT.match(c) for c in cells), row
            times.append(float(cells[0]))
        assert times == [options["StartTime"] + k * STEP_SIZE for k in range(steps + 1)]
        assert times[-1] == options["StopTime"]


@pytest.mark.parametrize("model", MODELS)
def test_readme_names_the_packages_the_fmu_imports(model, fmu_path):
    imported = set()
    with zipfile.ZipFile(fmu_path(model)) as archive:
        for name in archive.namelist():
            if name.startswith("resources/") and name.endswith(".py") and "/pythonfmu/" not in name:
                text = archive.read(name).decode()
                imported |= set(re.findall(r"^\s*(?:import|from) (numpy|scipy|casadi)\b", text, re.M))
    assert imported == set(RUNTIME_PACKAGES[model])
    readme = files(model)["readme"].read_text()
    assert all(f"{package} " in readme for package in imported)
