"""The FMI cross-check files (fmus/cross_check.py; committed in each model's folder, assembled
into a cross-check repository on demand) against the FMUs and the cross-check rules.

(a) Each FMU, re-run with fmpy's simulate_fmu on its committed ``_in.csv`` with the ``_ref.opt``
settings, reproduces the committed ``_ref.csv`` to :data:`RELATIVE_TOLERANCE`. The expected
outputs come from the plain-Python hvfmu components, so this checks the FMI wrapping (variable
order, value references, times, step sizes, initialization).
(b) The committed files are what ``python -m fmus.cross_check`` writes today: the same names,
README and options; inputs equal to one unit of their last kept digit (they are rounded, and a
value within a last-bit difference of a rounding boundary may round either way); expected
outputs equal to the plain components' response to the committed inputs within
:data:`RELATIVE_TOLERANCE`.
(c) The tolerance is proven both ways on this machine: a perturbation of every input by a few
units of roundoff moves the outputs by at most a hundredth of it, and an output one step late
(the smallest wrapping error) by at least a hundred times it.
(d) The layout, the file names, the options and the CSV format follow the rules, checked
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
from fmus.cross_check import (
    MAX_CSV_BYTES,
    MODELS,
    RUNTIME_PACKAGES,
    experiments,
    home,
    model_folder,
    write,
)
from fmus.cross_check_experiments import INPUT_DIGITS, STEP_SIZE, Experiment
from tests.tolerances import (
    UNIT_ROUNDOFF,
    assert_columns_close,
    assert_same_bytes,
    assert_within_last_digit,
    scaled_differences,
)

RELATIVE_TOLERANCE = {"HvVehicle": 1e-12, "HvActuator": 1e-12, "HvReference": 1e-12,
                      "HvController": 1e-10, "HvGuidance": 1e-9}
"""Per model, of each output column's largest magnitude (at least 1). The committed outputs may
come from another CPU, whose kernels round differently in the last bits; through 600 steps such
differences reach about 5e-15 of the scale in the vehicle (measured between an AVX-512 and an
AVX2 machine) and 3e-14 in the controller (whose incremental law divides by its fin-effectiveness
matrix), as does the response to a perturbation of every input by 4 units of roundoff, which
test (c) re-measures on every machine against a hundredth of the tolerance. The guidance's
response to that perturbation is 8e-13 (sigma_ddot_c; measured): at the flight's start the speed
falls 1.25 m/s in 3 s while the reference's bank swings 28 deg, so the reference at the speed
index moves 0.39 rad per m/s of it, a last-bit change of V (2e-12 m/s) moves the sigma target by
7e-13 rad and the shaping's acceleration (1 rad/s natural frequency) by as much. Its gains,
designed with numpy's linear algebra, move by 9e-15 of their size under a 4-unit perturbation of
the design's Jacobians, the outputs by 1e-16: below the inputs' share. A wrapping error (an
output one step late, two variables swapped, a wrong time) moves some column by at least 5e-10
of its scale in the vehicle and the reference (their slowest-moving columns over one 5 ms step:
the longitude of a northbound flight, a bank angle at rest), 1e-4 in the controller and 1e-5 in
the guidance (alpha_dot_c), which (c) checks against a hundred times the tolerance. The
guidance's tolerance thus lies in [8e-11, 1e-7]; 1e-9 keeps a factor of 12 above the one and
100 below the other."""

MARGIN = 100.0
"""Required distance, both ways, between the tolerance and what it separates (test (c))."""

PERTURBATION = 4.0 * UNIT_ROUNDOFF
"""Relative perturbation of every input value in test (c): a few last-bit differences."""

CONSTANT_OUTPUTS = {"HvReference": {"beta_c", "beta_dot_c", "beta_ddot_c"},
                    "HvGuidance": {"beta_c", "beta_dot_c", "beta_ddot_c", "mission_complete"}}
"""Outputs the experiments leave constant: the zero sideslip commands of bank-to-turn, and the
guidance's completion flag (0 until V_f = 2300 m/s, the reference's end at 236 s; the FMU's own
test, tests/fmus/test_guidance_fmu.py, turns it with a higher final_speed)."""

_C_FLOAT = re.compile(r"^-?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?$")

def files(model: str, folder: Path | None = None) -> dict[str, Path]:
    """A model's cross-check files by role (in, ref, opt) and README (default: the committed
    ones, in the model's own folder)."""
    folder = home(model) if folder is None else folder
    return {"in": folder / f"{model}_in.csv", "ref": folder / f"{model}_ref.csv",
            "opt": folder / f"{model}_ref.opt", "readme": folder / "README.md"}  # fmt: skip


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory: pytest.TempPathFactory, fmu_path) -> Path:
    """A cross-check repository assembled today, with the session's FMUs copied in."""
    root = tmp_path_factory.mktemp("cross_check")
    write(root, {model: fmu_path(model) for model in MODELS})
    return root


def committed_inputs(model: str) -> dict[str, list[float]]:
    """The committed ``_in.csv`` by input name (empty for a model without inputs)."""
    path = files(model)["in"]
    if not path.is_file():
        return {}
    table = read_csv(str(path))
    return {name: table[name].tolist() for name in table.dtype.names[1:]}


def committed_outputs(model: str) -> dict[str, np.ndarray]:
    """The committed ``_ref.csv`` by output name (time left out)."""
    table = read_csv(str(files(model)["ref"]))
    return {name: table[name] for name in table.dtype.names[1:]}


@pytest.fixture(scope="module")
def today() -> dict[str, Experiment]:
    """The experiments as this machine computes them, by model."""
    return {e.model: e for e in experiments()}


def by_name(experiment: Experiment, rows: list[list[float]]) -> dict[str, np.ndarray]:
    """Output rows as columns by output name."""
    return dict(zip(experiment.outputs, np.array(rows).T, strict=True))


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
    assert np.array_equal(result["time"], reference["time"])  # t_k = start + k h: exact
    assert_columns_close({n: result[n] for n in names}, {n: reference[n] for n in names},
                         RELATIVE_TOLERANCE[model], f"{model} FMU re-run")


@pytest.mark.parametrize("model", MODELS)
def test_the_experiment_moves_every_output_it_can(model):
    reference = read_csv(str(files(model)["ref"]))
    constant = {n for n in reference.dtype.names[1:] if np.ptp(reference[n]) == 0}
    assert constant == CONSTANT_OUTPUTS.get(model, set())


@pytest.mark.parametrize("model", MODELS)
def test_committed_files_are_what_the_command_writes_today(model, regenerated, today):
    committed = home(model)
    written = model_folder(regenerated, model)
    names = sorted(p.name for p in written.iterdir() if p.suffix != ".fmu")
    for name in names:  # the model's folder holds its code besides
        assert (committed / name).is_file(), name
    for name in ("README.md", f"{model}_ref.opt"):  # text of exact values: equal everywhere
        assert_same_bytes((written / name).read_bytes(), (committed / name).read_bytes(), name)
    experiment = today[model]
    inputs = committed_inputs(model)
    assert list(inputs) == list(experiment.inputs)
    for name, values in experiment.inputs.items():
        assert_within_last_digit(values, inputs[name], INPUT_DIGITS, f"{model}_in.csv {name}")
    assert_columns_close(by_name(experiment, experiment.respond(inputs)), committed_outputs(model),
                         RELATIVE_TOLERANCE[model], f"{model}_ref.csv against today's components")


@pytest.mark.parametrize("model", MODELS)
def test_the_tolerance_lies_between_roundoff_and_a_one_step_delay(model, today):
    experiment = today[model]
    inputs = committed_inputs(model)
    exact = by_name(experiment, experiment.respond(inputs))
    rng = np.random.default_rng(11)
    perturbed = {name: (np.asarray(values) * (1.0 + PERTURBATION * rng.choice([-1.0, 1.0],
                                                                             len(values)))).tolist()
                 for name, values in inputs.items()}  # fmt: skip
    spread = scaled_differences(by_name(experiment, experiment.respond(perturbed)), exact)
    assert max(size for size, _ in spread.values()) <= RELATIVE_TOLERANCE[model] / MARGIN, spread
    late = {name: np.concatenate([column[:1], column[:-1]]) for name, column in exact.items()}
    delays = [size for size, _ in scaled_differences(late, exact).values() if size > 0]
    assert min(delays) >= MARGIN * RELATIVE_TOLERANCE[model], min(delays)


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
def test_layout_names_options_and_csv_follow_the_rules(model, fmu_path, regenerated):
    folder = model_folder(regenerated, model)
    assert folder.relative_to(regenerated).parts == (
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
