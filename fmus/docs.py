"""``python -m fmus.docs``: writes docs/fmus.md, the FMUs' user notes and variable lists.

The variable lists are generated from the variable tables (the same tables the slaves register and
the build writes into modelDescription.xml), so the document cannot drift from the FMUs; a test
checks that the committed file is the generated one.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from fmus.models import all_sources
from fmus.runtime.component_io_fmi3 import FMI3_TYPES, TIME, TIME_DESCRIPTION
from fmus.runtime.variables import Variable, VariableTable

DOCUMENT = Path(__file__).resolve().parent.parent / "docs" / "fmus.md"

_ESCAPED_BAR = "\\|"  # a literal | inside a Markdown table cell

_NOTES = """\
# The FMUs

Five FMI 2.0 co-simulation FMUs, built with [pythonfmu](https://github.com/NTNU-IHB/PythonFMU)
0.7.0 from thin slaves over `hvfmu` (`docs/contract.md` is the contract), and the actuator bank
once more as an FMI 3.0 co-simulation FMU, built with
[pythonfmu3](https://github.com/Open-Simulation-Platform/pythonfmu3) 0.3.4:

| model identifier | folder, slave module | wraps (hvfmu) |
|---|---|---|
| `HvVehicle` | `fmus/vehicle/hv_vehicle_slave.py` | `dynamics.vehicle.Vehicle` |
| `HvActuator` | `fmus/actuator/hv_actuator_slave.py` | `actuators.ActuatorBank` |
| `HvReference` | `fmus/reference/hv_reference_slave.py` | `guidance.reference.ReferenceTrajectory` |
| `HvController` | `fmus/controller/hv_controller_slave.py` | `control.controller.AttitudeController` |
| `HvGuidance` | `fmus/guidance/hv_guidance_slave.py` | `guidance.entry_guidance.EntryGuidance` |
| `HvActuatorFmi3` (FMI 3.0) | `fmus/actuator/hv_actuator_fmi3_slave.py` | `actuators.ActuatorBank` |

Each model's folder holds its variable table (`variables.py`: the one source of its interface,
from which the slave registers its variables, the build completes modelDescription.xml and this
page lists them), its slave and a readme. Beside the folders: the runtime every FMU carries
(`fmus/runtime/`: the table types and units, the never-raising value store `slave_io.py` with its
FMI 2.0 and 3.0 bindings, the slaves' delegation base `slave.py`, the resource files), the list of
FMUs (`fmus/models.py`) and the build.

`HvActuatorFmi3` has HvActuator's variables (names, value references, causalities, units,
start values; Real as Float64, Integer as Int32) plus FMI 3.0's independent `time`, and gives
the same values bit for bit: the scenario `fault-fmi3` flies `fault` with it. Its slave module
and package copies (`hvactuatorfmi3_hvfmu`, `hvactuatorfmi3_fmus`) and the embedded `pythonfmu3`
have names of their own, so it runs in one process with the FMI 2.0 FMUs. What differs at its
FMI boundary (pythonfmu3's behaviour) is in docs/interop.md, "FMI 3.0 actuator".

`HvGuidance` (docs/guidance.md) has HvReference's nine outputs, so it takes the reference's
place in the guided scenarios; its inputs are the vehicle's outputs of the same names, and its
output `mission_complete` is the guided scenarios' stop condition. Its cross-check folder
(`fmus/guidance/`, docs/interop_import.md) replays the navigation of a recorded flight's first
3 s (the LQR correction and the command shaping; not the load relief, not the mission's end);
`tests/fmus/test_guidance_fmu.py` checks it through fmpy against the plain-Python law, the
completion included.

## Building

    python -m fmus.build [--force] [--dist DIR] [MODEL ...]

writes `fmus/dist/<ModelIdentifier>.fmu` (git-ignored). The build is deterministic (the same
sources and tool versions give byte-identical FMUs: sorted members, fixed dates, a GUID derived
from the inputs, no generation time) and incremental: an FMU whose GUID already matches the
hash of its inputs is left alone, silently; a build prints one line. `orchestration/run.py`
calls the application's prepare hook (`reentry.assembly.ensure_built`, docs/scenarios.md): it
builds the FMUs a scenario uses and (re)packs its archive when it is missing or stale.

Each FMU carries everything it imports from the project: its slave module, renamed copies of the
`hvfmu` and `fmus` modules it uses (`hvvehicle_hvfmu`, `hvvehicle_fmus`, ...: pythonfmu imports
every FMU into the host's one Python interpreter, so same-named packages would collide) and its
data (`aero_database.json`, `reference_trajectory.csv`) in `resources/`. It runs from any folder;
it does not need this repository.

### Compiled functions

HvVehicle and HvController also carry their per-step CasADi functions compiled to C
(`resources/compiled_functions.so` and its manifest `compiled_functions.json`): the vehicle's
step (one RK4 sub-step, the default) and rate, and one function per registered control law with
the law's numbers (gains, varpi, filter coefficients, nominal model) as inputs. The build
generates the C with `casadi.CodeGenerator` from the same expressions the slaves otherwise
evaluate (`hvfmu/compiled/library.py`; CasADi's generic B-spline routine is exchanged for
`hvfmu/compiled/bspline.c`, the same arithmetic in the same order, unrolled for the database's
cubic splines) and compiles it with `$CC`, else `cc`, `gcc` or `clang` (`-O3 -fPIC -shared`, no
host-specific instructions; about 20 s of CPU for both FMUs, 50 to 80 s at load 15 on 2 cores). The compiler's
version is part of the GUID, so a new compiler rebuilds them.

- **No C compiler** (or `CC=none`): the build says so on one line and the FMUs carry no library;
  their slaves evaluate the same expressions with CasADi, their stepping loop 2.0-2.4 times
  slower (`bench_cosim.py`, quiet).
- **When a slave uses the library**: the FMU carries it, it was built for this platform
  (`linux-x86_64`, ...), the FMU's `aero_database.json` is the one it was built from (its SHA-256
  is in the manifest: a database swapped into the FMU after the build is evaluated, not the old
  compiled tables), and `HVFMU_COMPILED` is not `0`. `HVFMU_COMPILED=0` runs CasADi's
  evaluation instead: the comparison `benchmarks/bench_cosim.py` makes.
- **Same results**: on the machine the docs were measured on, the whole `fault` flight is bit
  for bit the same either way (docs/scenarios.md, "Speed"); the tests require 1e-12
  (`tests/fmus/test_compiled.py` says why).
- HvVehicle with `substeps` other than 1 evaluates its step and rate with CasADi (the library
  holds the one-sub-step function).

### Signals served in C

With a C compiler on linux-x86_64, every FMI 2.0 FMU's binary `binaries/linux64/<id>.so` is the
small library of `fmus/signals.c`, and pythonfmu's binary sits beside it as `<id>.pythonfmu.so`,
loaded privately by it. Every FMI function is pythonfmu's, called through, except that once an
instance has left Initialization Mode, `fmi2SetReal` of inputs and `fmi2GetReal` of inputs and
outputs are served from a buffer the slave shares (a numpy view over it,
`fmus/runtime/signals.py`): no Python runs in them. The slave reads its inputs from the buffer in
`fmi2DoStep` and writes its outputs to it; it copies both into it when it leaves Initialization
Mode, so start values, parameters and outputs in Initialization Mode keep their behaviour (all
through pythonfmu). A call that mixes served and other value references (parameters, an unknown
reference) is split: the others go to pythonfmu in one call, which logs its errors as before.
`fmi2Reset` constructs a new slave, which claims a new buffer.

- **No C compiler, another platform, or `HVFMU_COMPILED=0`** (read when an instance is
  created): the slave claims no buffer and the library passes every call through; without a
  compiler the FMU's binary is pythonfmu's own.
- **Same results**: the values are the slave's either way; the FMU tests compare each FMU with
  its plain component bit for bit through this library, and `tests/fmus/test_signals.py` checks
  what it decides itself (served and forwarded calls, refusals, reset, pass-through).

## How to add an FMU

1. A folder `fmus/<model>/` with an empty-but-for-a-docstring `__init__.py`, a `README.md`,
   `variables.py` declaring `TABLE = VariableTable("<ModelIdentifier>", description, variables)`
   (parameters from an hvfmu parameter dataclass with `field_parameter`, so ranges and start
   values come from hvfmu; then inputs, then outputs), and the slave `hv_<model>_slave.py`: a
   class named as the model identifier, `class HvThing(DelegatingSlave, Fmi2Slave)`, setting
   `self.io = ComponentIO(self, TABLE)` and implementing `_create(parameters) -> outputs` and
   `_advance(time, dt, inputs) -> outputs` over the hvfmu component. The slave module's name
   must be unique across FMUs (pythonfmu imports every FMU's slave into one interpreter).
2. One entry in `fmus/models.py`: `FmuSource(TABLE, "<model>.hv_<model>_slave", data_files)`.

The build, `docs/fmus.md` (`python -m fmus.docs`), `fmpy validate` and the FMU tests take the
list from there. To use it in a scenario, give a component that model in `ssp/scenarios.toml`
(`models = { actuator = "HvThing" }`, an FMU with the default's variables) or add a component to
`reentry/scenarios.py` (`COMPONENTS`, `BOUND`, and its wiring in `source_of`).

## What a host tool needs

pythonfmu FMUs run their Python inside the host process, in the host's Python:

- **Python**: CPython 3.11 (what the FMUs are built and tested with) with the runtime packages
  `numpy`, `scipy` and `casadi` (the versions pinned in pyproject.toml) importable. pythonfmu
  itself is embedded in each FMU.
- **A Python host** (fmpy, this project's master, any tool scripted in Python): nothing else.
- **A host without Python** (a C/C++ master, OMSimulator, libcosim, a Modelica tool): the
  binary (`binaries/linux64/<ModelIdentifier>.so`, and pythonfmu's
  `<ModelIdentifier>.pythonfmu.so` it loads) does not link libpython; the process must have it
  loaded: preload it (Linux: `LD_PRELOAD=/path/to/libpython3.11.so.1.0`; Windows: the folder of
  `python311.dll` on `PATH`) and make the packages importable (`PYTHONHOME` / `PYTHONPATH`
  pointing at the environment, e.g. the project's virtualenv).
- **Simulink (FMU Import block)**: run FMUs out of process. In process, MATLAB and the embedded
  Python interpreter share one address space and MATLAB crashes on the second run (PythonFMU
  issue #222). Set the model parameter
  `set_param(model, 'DebugExecutionForFMUViaOutOfProcess', 'on')` before simulating; the
  out-of-process runner still needs Python and the packages as above.
- **Logging**: pythonfmu passes messages to the host only when the instance is created with
  logging on (`loggingOn = fmi2True` in `fmi2Instantiate`; fmpy: `debug_logging=True`). The FMUs
  log only errors and warnings, so logging on costs nothing in a healthy run.

## Behaviour at the FMI boundary

- All parameters are `fixed`: set them before `fmi2ExitInitializationMode`. The hvfmu
  component is built in `fmi2EnterInitializationMode` from the values set before it, and
  rebuilt if a parameter is set to another value in Initialization Mode (at the next get or at
  `fmi2ExitInitializationMode`). Setting one after initialization is refused with a logged error.
- Outputs are valid from `fmi2EnterInitializationMode` on: a master may read them in
  Initialization Mode (OMSimulator does). `InitialUnknowns` lists every output, depending on
  the parameters only: an input set in Initialization Mode changes no output. Every output
  declares `dependencies=""`: all of them are computed in `fmi2DoStep`, none feeds an input
  through in the same step.
- Failures never crash the host. A Python exception leaving a pythonfmu slave becomes
  fmi2Fatal and a heap corruption at `fmi2FreeInstance` (measured: a segmentation fault within
  five instances), so the slaves catch everything: the real message goes to the FMU logger with
  status error, `fmi2DoStep` returns `fmi2Discard` and the instance refuses every later step
  (outputs NaN). A parameter the component cannot work with (a zero mass, an unknown law, INDI
  with k1 != 0) is rejected when the component is built (normally in
  `fmi2EnterInitializationMode`) with a logged error `rejected parameter NAME = VALUE: REASON`;
  pythonfmu returns `fmi2OK` from the initialization calls whatever the slave does, so the
  status shows at the first `fmi2DoStep`, and a master should treat an error logged before the
  first step as the rejection (this project's does: exit 2). The `range`
  column is the declared `min`/`max`; where the component excludes a bound (a mass must be
  positive, not zero), it is declared as the bound and rejected at initialization.
- Several instances of an FMU may live in one process (independent state); one Python
  interpreter serves them all. `canGetAndSetFMUstate` is false.
- The default experiment's step is 5 ms (the paper's 200 Hz). HvController's `dt` must equal
  the communication step (it logs a warning once if not).

## Cost

`python benchmarks/bench_fmi.py` steps each component directly and through the master's own
calls (`orchestration.fmi`: set inputs, doStep, get outputs, the FMU's C functions called on
arrays prepared once). CPU time, four runs at load 0.4-0.8: FMI adds 2.8-3.8 us per step to
HvActuator (12-13 us direct), 3.6-5.6 to HvVehicle (23-24), 2.7-3.0 to HvReference (2) and
3.7-5.3 to HvController (15-16); HvActuatorFmi3 (pythonfmu3, no signal library) 13.5-17.7. With
the signal library (above) a step is three C calls of about 0.3 us each (the master calls them
as bare function pointers) and one call into Python, the slave's `do_step`, whose glue adds
about 1 us to the component's own step. Through pythonfmu's binary alone (no compiler,
`HVFMU_COMPILED=0`) each of the three calls also runs pythonfmu 0.7's C++ layer, about 1.4 us a
call (it builds Python lists of the value references and values, calls the slave's method by
name and clears its log buffer), and FMI added 8 to 12 us per FMU (docs/scenarios.md, "Speed").

## Variables
"""


def _value(variable: Variable) -> str:
    value = variable.start
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float) and variable.unit == "rad" and value:
        return f"{value:.6g} ({math.degrees(value):.6g} deg)"
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _range(variable: Variable) -> str:
    if variable.minimum is None and variable.maximum is None:
        return ""
    low = "" if variable.minimum is None else f"{variable.minimum:g}"
    high = "" if variable.maximum is None else f"{variable.maximum:g}"
    return f"[{low}, {high}]"


def variable_section(table: VariableTable, fmi_version: str = "2.0") -> str:
    """One FMU's variables as a Markdown table (FMI 3.0: its types, and the independent time)."""
    title = table.model_identifier + (" (FMI 3.0)" if fmi_version == "3.0" else "")
    lines = [f"### {title}", "", table.description + ".", "",
             "| name | causality | type | unit | start | range | description |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    types = FMI3_TYPES if fmi_version == "3.0" else {}
    for v in table.variables:
        unit = v.unit or ""
        lines.append(f"| `{v.name}` | {v.causality} | {types.get(v.type, v.type)} | {unit} | "
                     f"{_value(v)} | {_range(v)} | "
                     f"{v.description.replace('|', _ESCAPED_BAR)} |")  # fmt: skip
    if fmi_version == "3.0":
        lines.append(f"| `{TIME}` | independent | Float64 | s |  |  | {TIME_DESCRIPTION} |")
    return "\n".join(lines) + "\n"


def document() -> str:
    """The text of docs/fmus.md."""
    sections = [variable_section(s.table, s.fmi_version) for s in all_sources()]  # fmt: skip
    return _NOTES + "\n" + "\n".join(sections)


if __name__ == "__main__":
    DOCUMENT.write_text(document(), encoding="utf-8")
    print(DOCUMENT, file=sys.stderr)
