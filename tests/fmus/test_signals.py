"""The signal binary (fmus/signals.c): after Initialization Mode, input and output Reals served in C
from the buffer the slave shares, every other call pythonfmu's, and the same values either way.

The values themselves are checked bit for bit against the plain components by the FMU tests
(tests/fmus/test_*_fmu.py), which run through this binary wherever the build has a compiler;
here: what the binary decides itself (which calls it serves, mixed calls, reset, pass-through).
"""

from __future__ import annotations

import ctypes
import gc
import os
import zipfile

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2False, fmi2LastSuccessfulTime, fmi2Terminated, fmi2True

from fmus.actuator.variables import TABLE as ACTUATOR
from fmus.compiled import SIGNALS_PLATFORM
from fmus.runtime import signals
from fmus.runtime.component_io import ComponentIO
from fmus.runtime.slave_io import SlaveIO
from hvfmu.compiled.library import find_compiler, platform_tag
from tests.fmus.test_failures import Instance

needs_signal_binary = pytest.mark.skipif(
    find_compiler() is None or platform_tag() != SIGNALS_PLATFORM,
    reason=f"the signal binary is built with a C compiler for {SIGNALS_PLATFORM}")

FINS = [f"delta_{i}" for i in range(1, 5)]


def _references(instance: Instance, names) -> list[int]:
    return [instance.variables[n].valueReference for n in names]


def _slave(instance_name: str):
    """The HvVehicle slave pythonfmu constructed for ``instance_name`` in this process."""
    return next(o for o in gc.get_objects()
                if type(o).__name__ == "HvVehicle" and o.instance_name == instance_name)


@needs_signal_binary
def test_the_fmu_binary_is_the_signal_library_with_pythonfmus_beside_it(fmu_path):
    with zipfile.ZipFile(fmu_path("HvVehicle")) as archive:
        own = archive.read(f"binaries/{signals.PLATFORM}/HvVehicle.so")
        inner = archive.read(f"binaries/{signals.PLATFORM}/HvVehicle.pythonfmu.so")
    assert signals.CLAIM.encode() in own and signals.CLAIM.encode() not in inner
    # pythonfmu's needs Python at load time (a data symbol); the signal library looks the few
    # functions it calls up when a slave claims a buffer (tests/fmus/test_c_host.py: it loads)
    assert b"_Py_NoneStruct" in inner and b"_Py_NoneStruct" not in own


@needs_signal_binary
def test_served_reals_mixed_calls_and_refusals_after_initialization(fmu_dir):
    instance = Instance(fmu_dir("HvVehicle"))
    instance.fmu.exitInitializationMode()
    fins = _references(instance, FINS)
    alpha, mass = _references(instance, ["alpha", "mass"])
    instance.fmu.setReal(fins, [0.01, -0.02, 0.03, -0.04])
    assert instance.fmu.getReal(fins) == [0.01, -0.02, 0.03, -0.04]  # inputs read back
    assert _slave("instance").io.values[fins[0]] == 0.0  # served in C: Python was not called
    before = instance.fmu.getReal([alpha])[0]
    # mixed: the parameter from pythonfmu, the output and the input from the buffer, in order
    assert instance.fmu.getReal([mass, alpha, fins[2]]) == [instance.get("mass"), before, 0.03]
    instance.fmu.setReal([fins[0], mass, fins[1]], [0.05, 1.0, 0.06])
    assert instance.fmu.getReal(fins[:2]) == [0.05, 0.06]
    assert instance.get("mass") != 1.0
    instance.fmu.setReal([alpha], [1.0])  # an output: refused by the slave, as without the binary
    assert instance.fmu.getReal([alpha]) == [before]
    errors = instance.errors()
    assert len(errors) == 2
    assert "fmi2SetReal: parameter mass is fixed" in errors[0]
    assert "fmi2SetReal: alpha is an output: it cannot be set; ignored" in errors[1]
    instance.fmu.doStep(0.0, 0.005)
    assert instance.fmu.getReal([alpha])[0] != before  # the step's outputs, from the buffer
    instance.close()


@needs_signal_binary
def test_a_mixed_call_longer_than_the_stack_split_keeps_every_value(fmu_dir):
    instance = Instance(fmu_dir("HvVehicle"))
    instance.fmu.exitInitializationMode()
    mass = instance.variables["mass"].valueReference
    alpha = instance.variables["alpha"].valueReference
    references = [mass, alpha] * 50  # 100 > the 64 the binary splits on the stack
    values = instance.fmu.getReal(references)
    assert values == [instance.get("mass"), instance.get("alpha")] * 50
    instance.close()


@needs_signal_binary
def test_a_reset_instance_claims_a_new_buffer_and_flies_as_a_fresh_one(fmu_dir):
    outputs = [v.valueReference for v in Instance(fmu_dir("HvVehicle"), "probe").variables.values()
               if v.causality == "output"]

    def fly(instance: Instance) -> list[list[float]]:
        instance.fmu.exitInitializationMode()
        rows = []
        for k in range(5):
            instance.fmu.setReal(_references(instance, FINS), [0.01 * k, 0.0, -0.01 * k, 0.0])
            instance.fmu.doStep(0.005 * k, 0.005)
            rows.append(instance.fmu.getReal(outputs))
        return rows

    fresh = Instance(fmu_dir("HvVehicle"), "fresh")
    expected = fly(fresh)
    fresh.close()
    reused = Instance(fmu_dir("HvVehicle"), "reused")
    fly(reused)
    reused.fmu.reset()
    reused.fmu.setupExperiment(startTime=0.0)
    reused.fmu.enterInitializationMode()
    assert reused.fmu.getReal(_references(reused, FINS)) == [0.0] * 4  # the start values again
    assert fly(reused) == expected
    reused.close()


@needs_signal_binary
def test_switched_off_the_binary_passes_every_call_to_pythonfmu(fmu_dir, monkeypatch):
    monkeypatch.setenv("HVFMU_COMPILED", "0")
    instance = Instance(fmu_dir("HvVehicle"), "switched_off")
    instance.fmu.exitInitializationMode()
    fins = _references(instance, FINS)
    instance.fmu.setReal(fins, [0.01, -0.02, 0.03, -0.04])
    assert _slave("switched_off").io.values[fins[0]] == 0.01  # set in Python
    assert instance.fmu.getReal(fins) == [0.01, -0.02, 0.03, -0.04]
    instance.close()


@needs_signal_binary
def test_steps_taken_in_c_report_their_status_and_deliver_the_slaves_messages(fmu_dir):
    instance = Instance(fmu_dir("HvActuator"))
    instance.fmu.exitInitializationMode()
    for k in range(3):
        instance.fmu.doStep(0.005 * k, 0.005)
    assert instance.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.015
    assert instance.fmu.getBooleanStatus(fmi2Terminated) == fmi2False
    with pytest.raises(FMICallException) as failed:
        instance.fmu.doStep(0.015, 0.0)  # the actuator bank raises on a zero step
    assert failed.value.status == fmi2Discard
    [error] = instance.errors()  # logged by the slave, delivered by pythonfmu at once
    assert "doStep from t = 0.015 s by 0 s failed: ValueError: dt must be positive" in error
    assert instance.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.015
    assert instance.fmu.getBooleanStatus(fmi2Terminated) == fmi2True
    instance.fmu.reset()  # a new slave, a new buffer, a fresh status
    instance.fmu.setupExperiment(startTime=0.0)
    instance.fmu.enterInitializationMode()
    instance.fmu.exitInitializationMode()
    instance.fmu.doStep(0.0, 0.005)
    assert instance.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.005
    assert instance.fmu.getBooleanStatus(fmi2Terminated) == fmi2False
    instance.close()


def test_no_buffer_when_switched_off_or_the_binary_is_not_loaded(tmp_path, monkeypatch):
    resources = tmp_path / "resources"
    resources.mkdir()
    monkeypatch.delenv("HVFMU_COMPILED", raising=False)
    step, queue = (lambda _time, _dt: True), []
    assert signals.claim(str(resources), "HvVehicle", range(0, 4), range(4, 9), step,
                         queue) is None  # no binary loaded from there
    monkeypatch.setenv("HVFMU_COMPILED", "0")
    assert signals.claim(str(resources), "HvVehicle", range(0, 4), range(4, 9), step,
                         queue) is None


@needs_signal_binary
def test_the_binary_hands_no_buffer_outside_instantiation(fmu_dir):
    instance = Instance(fmu_dir("HvVehicle"))  # loads the binary
    path = signals.binary_path(str(fmu_dir("HvVehicle") / "resources"), "HvVehicle")
    library = ctypes.CDLL(str(path), mode=os.RTLD_NOLOAD | os.RTLD_NOW)
    claim = getattr(library, signals.CLAIM)
    claim.restype = ctypes.c_void_p
    claim.argtypes = [ctypes.c_uint] * 4 + [ctypes.py_object] * 2
    assert claim(0, 4, 4, 9, print, []) is None
    instance.close()


class _Slave:
    """What SlaveIO needs of a slave: a name and a logger."""

    instance_name = "probe"

    def __init__(self) -> None:
        self.messages: list[str] = []

    def log(self, message: str, _status: int) -> None:
        self.messages.append(message)


class _IO(SlaveIO):
    """FMI 2.0's names and statuses (ComponentIO's), without registering with pythonfmu."""

    FUNCTION_PREFIX = ComponentIO.FUNCTION_PREFIX
    TYPE_NAMES = ComponentIO.TYPE_NAMES
    PLACEHOLDERS = ComponentIO.PLACEHOLDERS
    ERROR, WARNING = ComponentIO.ERROR, ComponentIO.WARNING


def test_a_shared_buffer_takes_the_signals_from_the_end_of_initialization():
    inputs, outputs = ACTUATOR.span("input"), ACTUATOR.span("output")
    n_in, n_out = inputs.stop - inputs.start, outputs.stop - outputs.start
    io, buffer = _IO(_Slave(), ACTUATOR), np.full(n_in + n_out, -1.0)
    assert not io.share(None)
    assert io.share(buffer)
    io.set_reals(list(range(inputs.start, inputs.stop)), [0.1, 0.2, 0.3, 0.4])
    initial = [float(k) for k in range(n_out)]
    io.enter_initialization(lambda _: initial)
    assert (buffer == -1.0).all()  # Initialization Mode: the values list holds the signals
    io.initialize(lambda _: initial)
    assert buffer.tolist() == [0.1, 0.2, 0.3, 0.4, *initial]
    buffer[:n_in] = [1.0, 2.0, 3.0, 4.0]  # what fmi2SetReal does in C from here on
    seen = []

    def advance(_time, _dt, values):
        seen.append(values)
        return np.arange(n_out) * 10.0

    assert io.step(advance, 0.0, 0.005)
    buffer[:n_in] = 0.0  # the next set: the component's inputs are its own copy
    assert [values.tolist() for values in seen] == [[1.0, 2.0, 3.0, 4.0]]
    assert buffer[n_in:].tolist() == [10.0 * k for k in range(n_out)]

    def fail(_time, _dt, _values):
        raise ValueError("diverged")

    assert not io.step(fail, 0.005, 0.005)
    assert np.isnan(buffer[n_in:]).all()  # a failed instance's outputs are NaN in the buffer too
    assert "diverged" in io._slave.messages[-1]
