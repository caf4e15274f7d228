"""The C host (fmus/c_host/fmi2_host.c), compiled here with the system compiler, against fmpy.

Both hosts drive the same FMU binary with the same doubles in the same call order, and the C host
prints with %.17g (a lossless round trip), so their outputs must be equal bit for bit.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from fmus.c_host.launch import compile_host, find_compiler, host_environment, run_host
from tests.fmus.fmi_support import DT, simulate

STEPS = 400  # 2 s of flight at the 5 ms step
FINS = {"delta_1": 0.02, "delta_2": -0.01, "delta_3": -0.015, "delta_4": 0.005}  # rad, held
PARAMETERS = {"mass": 1150.0, "noise_enabled": True, "seed": 7}  # Real, Boolean, Integer


@pytest.fixture(scope="module")
def host(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """fmi2_host compiled once for this module."""
    if find_compiler() is None:
        pytest.skip("no C compiler (cc, gcc, clang or $CC) on this machine")
    return compile_host(tmp_path_factory.mktemp("c_host") / "fmi2_host")


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """The header and the values of a CSV written by fmi2_host."""
    with path.open(newline="") as file:
        rows = list(csv.reader(file))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def host_lines(stderr: str) -> list[str]:
    """The host's own messages (the FMU's log lines start with "[instance]")."""
    return [line for line in stderr.splitlines() if line.startswith("fmi2_host:")]


def setting(name: str, value: object) -> str:
    return f"{name}={str(value).lower() if isinstance(value, bool) else value}"


def test_vehicle_through_the_c_host_equals_fmpy_bit_for_bit(host, fmu_dir, tmp_path):
    out = tmp_path / "results.csv"
    arguments = [setting(n, v) for n, v in {**PARAMETERS, **FINS}.items()] + ["--out", str(out)]
    done = run_host(host, fmu_dir("HvVehicle"), STEPS * DT, DT, arguments)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""  # no FMU message, no host message
    header, values = read_csv(out)

    fins = {name: np.full(STEPS + 1, value) for name, value in FINS.items()}
    reference = simulate(fmu_dir("HvVehicle"), STEPS, fins, PARAMETERS)
    assert reference.errors() == []
    assert header == list(reference.result.dtype.names)
    assert values.shape == (STEPS + 1, len(header))
    expected = np.column_stack([reference.result[name] for name in header])
    assert np.array_equal(values, expected)


def test_value_references_set_the_same_variables_as_names(host, fmu_dir, tmp_path):
    """HvActuator by name and by #value reference (from the model description read here)."""
    directory = fmu_dir("HvActuator")
    refs = {v.name: v.valueReference for v in read_model_description(str(directory)).modelVariables}
    settings = {"delta_cmd_1": 0.1, "delta_cmd_3": -0.05, "fault_fin": 1, "fault_type": 2, "fault_time": 0.02}
    by_name, by_vr = tmp_path / "name.csv", tmp_path / "vr.csv"
    for arguments, out in (
        ([setting(n, v) for n, v in settings.items()], by_name),
        ([f"#{refs[n]}={v}" for n, v in settings.items()], by_vr),
    ):
        done = run_host(host, directory, 0.1, DT, [*arguments, "--out", str(out)])
        assert done.returncode == 0, done.stderr
    assert read_csv(by_name)[1].tolist() == read_csv(by_vr)[1].tolist()
    assert np.any(read_csv(by_name)[1][:, 1:] != 0.0)  # the commands moved the fins


def test_without_the_preload_the_fmu_cannot_load_pythonfmus_binary(host, fmu_dir):
    """The FMU's binary loads (the signal library links no Python); pythonfmu's beside it does
    not, and instantiation fails with the missing Python symbol logged. Without the signal
    library (no compiler at build time) the host's dlopen of pythonfmu's binary fails alike."""
    environment = {k: v for k, v in host_environment().items() if k != "LD_PRELOAD"}
    done = run_host(host, fmu_dir("HvActuator"), 0.01, DT, environment=environment)
    assert done.returncode == 1
    binaries = fmu_dir("HvActuator") / "binaries" / "linux64"
    lines = done.stderr.splitlines()
    if (binaries / "HvActuator.pythonfmu.so").is_file():
        assert len(lines) == 2, done.stderr
        assert lines[0].startswith("[HvActuator] fmi2Error logError: fmi2Instantiate: cannot load "
                                   f"{binaries / 'HvActuator.pythonfmu.so'}: undefined symbol: ")
        assert "Py" in lines[0].rsplit(":", 1)[1]
        assert lines[1] == (f"fmi2_host: fmi2Instantiate failed for {binaries / 'HvActuator.so'} "
                            "(returned NULL)")
    else:
        assert len(lines) == 1, done.stderr
        assert lines[0].startswith("fmi2_host: dlopen failed: ")
        assert "HvActuator.so: undefined symbol: " in lines[0]
        assert "Py" in lines[0].rsplit(":", 1)[1]


def test_without_pythonpath_the_vehicle_misses_casadi(host, fmu_dir):
    """Preload and PYTHONHOME only: the embedded interpreter sees the base installation's
    site-packages, not the virtualenv's. Skipped where the base Python has casadi itself. The
    virtualenv's bin folder is taken off PATH: first on PATH (an activated virtualenv), its
    python3 and pyvenv.cfg give the embedded interpreter the virtualenv's site-packages even
    without PYTHONPATH (measured; docs/interop_chost.md)."""
    environment = host_environment()
    del environment["PYTHONPATH"]
    venv_bin = Path(sys.prefix) / "bin"
    environment["PATH"] = os.pathsep.join(
        entry for entry in environment.get("PATH", "").split(os.pathsep)
        if entry and Path(entry).resolve() != venv_bin.resolve())
    base_python = Path(environment["PYTHONHOME"].split(":")[0]) / "bin" / "python3"
    probe = subprocess.run([str(base_python), "-c", "import casadi"], capture_output=True, env=environment)
    if probe.returncode == 0:
        pytest.skip(f"{base_python} has casadi: nothing to show")
    done = run_host(host, fmu_dir("HvVehicle"), 0.01, DT, environment=environment)
    assert done.returncode == 1
    assert "ModuleNotFoundError(\"No module named 'casadi'\")" in done.stderr
    library = fmu_dir("HvVehicle") / "binaries" / "linux64" / "HvVehicle.so"
    assert host_lines(done.stderr) == [f"fmi2_host: fmi2Instantiate failed for {library} (returned NULL)"]


def test_a_bad_parameter_fails_at_the_first_step_in_one_line(host, fmu_dir, tmp_path):
    out = tmp_path / "results.csv"
    done = run_host(host, fmu_dir("HvVehicle"), 0.02, DT, ["mass=-1", "--out", str(out)])
    assert done.returncode == 1
    assert host_lines(done.stderr) == ["fmi2_host: fmi2DoStep failed at t = 0 s (fmi2Discard)"]
    assert "rejected parameter mass = -1.0: must be positive" in done.stderr  # the FMU's logged reason
    header, values = read_csv(out)
    assert values.shape == (1, len(header)) and np.isnan(values[0, 1:]).all()


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["mas=1"], 'fmi2_host: no variable "mas" in '),
        (["mass=abc"], 'fmi2_host: bad Real value "abc" for mass'),
        (["seed=1.5"], 'fmi2_host: bad Integer value "1.5" for seed'),
        (["h=1"], 'fmi2_host: variable "h" is not a parameter or input (causality output)'),
        (["#99999=1"], 'fmi2_host: no variable "#99999" in '),
    ],
)
def test_bad_command_lines_fail_in_one_line(host, fmu_dir, arguments, message):
    done = run_host(host, fmu_dir("HvVehicle"), 0.01, DT, arguments)
    assert done.returncode == 2
    assert len(done.stderr.splitlines()) == 1 and done.stderr.startswith(message), done.stderr
