"""``python -m fmus.cross_check [--out DIR]``: the FMI cross-check files of the five FMUs.

Each model's cross-check files live in its own folder (``fmus/<model>/``, in the manner of the
Modelica Reference-FMUs), following the FMI cross-check rules (modelica/fmi-cross-check,
FMI-CROSS-CHECK-RULES.md, version 4.1)::

    fmus/<model>/
        <Model>_in.csv     input signals at every communication point (not for HvReference)
        <Model>_ref.opt    StartTime, StopTime, StepSize, RelTol
        <Model>_ref.csv    the expected outputs
        README.md          the model, the experiment, what a host needs
        experiment.py      the experiment that writes them

``python -m fmus.cross_check`` rewrites them there; with ``--out DIR`` it also builds the FMUs
(:func:`fmus.build.build`) and assembles a cross-check repository under ``DIR`` (default
``fmus/dist/cross-check``), one folder per FMU with the FMU itself::

    DIR/fmus/2.0/cs/linux64/hvfmu/<project version>/<Model>/   the files above and <Model>.fmu

(the repository's ``fmus/{FMI_Version}/{FMI_Type}/{Platform}/{Tool_Name}/{Tool_Version}/
{Model_Name}``). The expected outputs come from plain-Python hvfmu, not from the FMU
(:mod:`fmus.cross_check_experiments`, each model's ``experiment.py``). CSV files follow the
rules' appendix: comma separated, the quoted variable names of modelDescription.xml in the first
line, "time" first, then one row per communication point of unquoted C floating literals
(Python's shortest round-trip ``repr``, so a reader gets the exact doubles back), at most 1 MB.
The same sources give byte-identical files on one machine. On another CPU the ``_in.csv`` files
are the same (their inputs are rounded, :data:`fmus.cross_check_experiments.INPUT_DIGITS`) and
the ``_ref.csv`` values differ in their last bits (floating-point kernels differ), which is why
the tests compare the files as numbers.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path

import pythonfmu

from fmus.actuator.experiment import actuator
from fmus.build import DIST, BuildError, build, project_version
from fmus.controller.experiment import controller
from fmus.cross_check_experiments import INPUT_DIGITS, STEP_SIZE, Experiment, record
from fmus.guidance.experiment import guidance
from fmus.models import SOURCES
from fmus.reference.experiment import reference
from fmus.staging import ROOT
from fmus.vehicle.experiment import vehicle
from hvfmu.aero.database import AeroDatabase

DEFAULT_ROOT = DIST / "cross-check"
"""Where ``--out`` assembles a cross-check repository by default (git-ignored)."""

FMI_VERSION, FMI_TYPE, PLATFORM, TOOL = "2.0", "cs", "linux64", "hvfmu"
"""The folder's placeholders: the platform the expected outputs were generated and checked on."""

REL_TOL = 1e-6
"""``RelTol`` of the _ref.opt: the FMUs are fixed-step and ignore the tolerance; the value guides
the comparison (re-runs on the generating machine agree bit for bit, on other CPUs to about
1e-14 of each signal's scale)."""

MAX_CSV_BYTES = 1_000_000
"""The rules' size limit of a CSV file."""

RUNTIME_PACKAGES = {
    "HvVehicle": ("numpy", "scipy", "casadi"),
    "HvActuator": ("numpy", "scipy"),
    "HvReference": ("numpy",),
    "HvController": ("numpy", "scipy", "casadi"),
    "HvGuidance": ("numpy", "scipy", "casadi"),
}
"""The third-party packages each FMU's Python code imports (pythonfmu itself is inside the FMU)."""


MODELS = tuple(RUNTIME_PACKAGES)
"""The model identifiers with a cross-check folder."""


class CrossCheckError(Exception):
    """A cross-check folder could not be written."""


def experiments(database: AeroDatabase | None = None) -> list[Experiment]:
    """The five experiments, in fmus.build's order (HvVehicle, HvActuator, HvReference,
    HvController, HvGuidance); ``database``: the packaged aerodynamic database unless given."""
    database = database or AeroDatabase.load()
    recording = record(database)
    return [vehicle(database, recording), actuator(), reference(), controller(database, recording),
            guidance(database, recording)]


def home(model: str) -> Path:
    """The model's own folder ``fmus/<model>/``, where its cross-check files are committed."""
    source = next(s for s in SOURCES if s.model_identifier == model)
    return Path(__file__).resolve().parent / source.slave_module.split(".")[0]


def model_folder(root: Path, model: str) -> Path:
    """``root/fmus/2.0/cs/linux64/hvfmu/<version>/<model>``."""
    return (Path(root) / "fmus" / FMI_VERSION / FMI_TYPE / PLATFORM / TOOL / project_version()
            / model)  # fmt: skip


def _number(value: float, where: str) -> str:
    if not math.isfinite(value):
        raise CrossCheckError(f"{where}: {value!r} is not a finite number")
    return repr(float(value))


def csv_text(names: Sequence[str], times: Sequence[float], columns: Sequence[Sequence[float]],
             where: str) -> str:
    """A cross-check CSV: quoted names ("time" first), then a row per time (rules, appendix B)."""
    lines = [",".join(f'"{name}"' for name in ("time", *names))]
    for k, t in enumerate(times):
        cells = [_number(t, where)] + [_number(column[k], f"{where} {name}")
                                       for name, column in zip(names, columns, strict=True)]
        lines.append(",".join(cells))
    text = "\n".join(lines) + "\n"
    if len(text.encode()) > MAX_CSV_BYTES:
        raise CrossCheckError(f"{where}: {len(text.encode())} bytes, the rules allow {MAX_CSV_BYTES}")
    return text


def opt_text(experiment: Experiment) -> str:
    """The _ref.opt: the four required keys, one ``Key, value`` per line."""
    values = {"StartTime": experiment.start, "StopTime": experiment.stop,
              "StepSize": STEP_SIZE, "RelTol": REL_TOL}  # fmt: skip
    return "".join(f"{key}, {value!r}\n" for key, value in values.items())


def _pins() -> dict[str, str]:
    """The ``==`` pins of pyproject.toml's dependencies, by package name."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    pins = {}
    for requirement in project["dependencies"]:
        name, _, version = requirement.partition("==")
        pins[name.strip()] = version.strip()
    return pins


def readme_text(experiment: Experiment, description: str) -> str:
    """The folder's README.md: the model, the experiment, the files, the host requirements."""
    model = experiment.model
    pins = _pins()
    packages = ", ".join(f"{p} {pins[p]}" for p in RUNTIME_PACKAGES[model])
    inputs = (f"`{model}_in.csv`: the {len(experiment.inputs)} inputs at every communication "
              "point" if experiment.inputs else "no `_in.csv`: the FMU has no inputs")  # fmt: skip
    count = len(experiment.outputs)
    outputs = (f"{count} outputs (more than the 10 the rules recommend, so that the check covers "
               "every output)" if count > 10 else f"{count} outputs")
    return f"""\
# {model}: FMI {FMI_VERSION} co-simulation cross-check

{description}.

Exported by `python -m fmus.build` of hvfmu {project_version()} with PythonFMU
{pythonfmu.__version__} (binaries linux64 and win64; these results: {PLATFORM}). Variables,
units and behaviour: `docs/fmus.md`; importing into Dymola, OpenModelica, OMSimulator and
Simulink: `docs/interop_import.md` (both in the hvfmu repository, where this folder,
`fmus/{home(model).name}/`, also holds the model's variable table, its slave and the experiment
that writes these files).

## Experiment

StartTime {experiment.start:g} s, StopTime {experiment.stop:g} s, fixed communication step
StepSize {STEP_SIZE:g} s ({experiment.steps} steps); parameters: the FMU's start values.

{experiment.story}

Inputs: {inputs}, `t_k = StartTime + k StepSize`, no repeated times. The doStep from t_k to
t_k+1 sees exactly the row of t_k, held over the step (the FMU does not interpolate inputs,
`canInterpolateInputs="false"`). Changes happen between two rows, so the rules' linear
interpolation between rows does not alter the values at the communication points: a master
stepping at StepSize gives the FMU exactly these values.

Outputs: `{model}_ref.csv` holds all {outputs}. The row of t_0 is read after
fmi2ExitInitializationMode, the row of t_k+1 after the doStep from t_k by t_k+1 - t_k.

The expected outputs are computed by the plain-Python hvfmu components, not by the FMU, driven
with that call sequence. The inputs are rounded to {INPUT_DIGITS} significant digits, so that
`python -m fmus.cross_check` writes the same `_in.csv` on any machine; the expected outputs
are full double precision and differ between CPUs in their last bits (about 1e-14 of each
signal's scale), so compare them with a tolerance (RelTol above is ample).
`tests/fmus/test_cross_check.py` re-runs the FMU with fmpy's simulate_fmu on these files
(measured on the generating machine: identical to the last bit).

## Host requirements

The FMU runs its Python inside the host process (pythonfmu):

- CPython 3.11 with {packages} importable;
- a host that is not itself Python (a Modelica tool, OMSimulator, a C master) must have
  libpython loaded before it loads the FMU: the binary links no libpython and resolves the
  Python C API from the process (`dlopen` fails with "undefined symbol: _Py_NoneStruct"
  otherwise). Linux: `LD_PRELOAD=<prefix>/lib/libpython3.11.so.1.0` and
  `PYTHONHOME=<prefix>`, `PYTHONPATH=<site-packages holding the packages>` for that
  interpreter (a virtual environment's site-packages on PYTHONPATH, its base interpreter as
  PYTHONHOME); Windows: the folder of `python3.dll` and `python311.dll` on `PATH`;
- Simulink: out-of-process FMU execution, model parameter
  `DebugExecutionForFMUViaOutOfProcess` = `'on'` (Configuration Parameters > Diagnostics >
  FMU Import blocks).

## Files

- `{model}.fmu`: the FMU (in a cross-check repository; in the hvfmu repository it is built by
  `python -m fmus.build`);
- {inputs};
- `{model}_ref.opt`: StartTime, StopTime, StepSize, RelTol (the FMU is fixed-step and ignores
  the tolerance);
- `{model}_ref.csv`: the expected outputs at every communication point.
"""


def write_model(folder: Path, experiment: Experiment, description: str,
                fmu: Path | None = None) -> Path:
    """Write one model's files into ``folder`` (with the FMU copied in when ``fmu`` is given);
    returns ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    model, times = experiment.model, experiment.times
    where = f"{model} cross-check"
    files = {f"{model}_ref.opt": opt_text(experiment),
             f"{model}_ref.csv": csv_text(experiment.outputs, times,
                                          list(zip(*experiment.expected, strict=True)),
                                          f"{where} {model}_ref.csv"),
             "README.md": readme_text(experiment, description)}  # fmt: skip
    if experiment.inputs:
        names = list(experiment.inputs)
        files[f"{model}_in.csv"] = csv_text(names, times, [experiment.inputs[n] for n in names],
                                            f"{where} {model}_in.csv")
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8", newline="\n")
    if fmu is not None:
        shutil.copyfile(fmu, folder / f"{model}.fmu")
    return folder


def _descriptions() -> dict[str, str]:
    return {s.model_identifier: s.table.description for s in SOURCES if s.model_identifier in MODELS}


def write(root: Path = DEFAULT_ROOT, fmus: Mapping[str, Path] | None = None) -> list[Path]:
    """Assemble a cross-check repository: the five folders under ``root``; ``fmus`` maps model
    identifiers to built FMUs to copy in (none copied when None). Returns the folders."""
    descriptions = _descriptions()
    return [write_model(model_folder(root, e.model), e, descriptions[e.model],
                        None if fmus is None else fmus[e.model]) for e in experiments()]


def write_homes() -> list[Path]:
    """Rewrite each model's committed files in its own folder; returns the folders."""
    descriptions = _descriptions()
    return [write_model(home(e.model), e, descriptions[e.model]) for e in experiments()]


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: rewrite the models' files; with ``--out``, build the FMUs into fmus/dist and
    assemble a cross-check repository there."""
    parser = argparse.ArgumentParser(prog="python -m fmus.cross_check",
                                     description=__doc__.split("\n")[0])  # fmt: skip
    parser.add_argument("--out", type=Path, nargs="?", const=DEFAULT_ROOT, metavar="DIR",
                        help="also assemble a cross-check repository with the FMUs under DIR "
                             f"(default {DEFAULT_ROOT})")
    args = parser.parse_args(argv)
    try:
        folders = write_homes()
        if args.out is not None:
            folders += write(args.out, build(DIST, names=MODELS))
    except (BuildError, CrossCheckError, OSError) as exc:
        print(f"fmus.cross_check: error: {exc}", file=sys.stderr)
        return 1
    for folder in folders:
        print(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
