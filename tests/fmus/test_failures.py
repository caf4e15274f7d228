"""Failures reach the user through the FMU logger with their real message; nothing crashes.

pythonfmu cannot return fmi2Error without a Python exception, and an exception leaving a slave
corrupts the heap at fmi2FreeInstance (fmus/component_io.py), so a failure is an error message
in the log and fmi2Discard from doStep, every doStep after it too.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Discard

from tests.fmus.fmi_support import simulate


class Instance:
    """One FMU2Slave instance with its log messages as (status, text)."""

    def __init__(self, directory, name: str = "instance") -> None:
        description = read_model_description(str(directory))
        self.messages: list[tuple[int, str]] = []
        self.variables = {v.name: v for v in description.modelVariables}
        self.fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(directory),
                             modelIdentifier=description.coSimulation.modelIdentifier,
                             instanceName=name)  # fmt: skip
        self.fmu.instantiate(loggingOn=True, callbacks=self._callbacks())
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def _callbacks(self):
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

        def log(_environment, _instance, status, _category, message) -> None:
            self.messages.append((status, message.decode("utf-8", "replace")))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(log)
        self._keep = callbacks  # the C side holds the pointer
        return callbacks

    def set(self, name: str, value: object) -> None:
        variable = self.variables[name]
        setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger,
                  "Boolean": self.fmu.setBoolean, "String": self.fmu.setString}[variable.type]
        setter([variable.valueReference], [value])  # fmt: skip

    def get(self, name: str) -> float:
        return self.fmu.getReal([self.variables[name].valueReference])[0]

    def errors(self) -> list[str]:
        return [text for status, text in self.messages if status >= 3]

    def close(self) -> None:
        """Terminate and free the instance as orchestration.fmi does: the library stays loaded
        (unloading pythonfmu's library makes a later interpreter teardown abort now and then,
        "corrupted double-linked list": docs/orchestration.md)."""
        self.fmu.terminate()
        self.fmu.fmi2FreeInstance(self.fmu.component)


@pytest.mark.parametrize(
    ("model", "name", "value", "message"),
    [
        ("HvVehicle", "mass", -1.0, "rejected parameter mass = -1.0: must be positive"),
        ("HvController", "law", 7, "rejected parameter law = 7: must be one of 1 NDI-TW, "
         "2 INDI-TW, 3 INDI"),
        ("HvController", "nominal_Ixx", 0.0, "rejected parameter nominal_Ixx = 0.0: must be "
         "positive"),
        ("HvActuator", "fault_fin", 7, "rejected parameter fault_fin = 7: must lie in [0, 4]"),
    ],
)
def test_out_of_range_parameter_is_rejected_at_initialization_with_its_message(
    fmu_dir, model, name, value, message
):
    instance = Instance(fmu_dir(model))
    instance.set(name, value)
    instance.fmu.exitInitializationMode()
    [rejection] = instance.errors()
    assert message in rejection
    assert rejection.startswith(f"{model} 'instance': ")
    output = next(v.name for v in instance.variables.values() if v.causality == "output")
    assert instance.get(output) != instance.get(output)  # NaN: no valid output
    with pytest.raises(FMICallException) as refused:
        instance.fmu.doStep(0.0, 0.005)
    assert refused.value.status == fmi2Discard
    assert message in instance.errors()[-1] and "refused" in instance.errors()[-1]
    instance.close()


def test_rejection_shows_in_a_simulate_fmu_run(fmu_dir):
    run = simulate(fmu_dir("HvActuator"), 5, start_values={"fault_type": 9})
    assert any("rejected parameter fault_type = 9: must lie in [0, 4]" in e for e in run.errors())
    assert run.result["time"][-1] == 0.0  # the run did not advance


def test_exception_inside_do_step_is_logged_with_its_real_message(fmu_dir):
    instance = Instance(fmu_dir("HvActuator"))
    instance.fmu.exitInitializationMode()
    instance.fmu.doStep(0.0, 0.005)
    with pytest.raises(FMICallException) as failed:
        instance.fmu.doStep(0.005, 0.0)  # the actuator bank raises on a zero step
    assert failed.value.status == fmi2Discard
    [error] = instance.errors()
    assert "doStep from t = 0.005 s by 0 s failed: ValueError: dt must be positive" in error
    assert "(actuators.py:" in error  # where it was raised
    with pytest.raises(FMICallException):
        instance.fmu.doStep(0.005, 0.005)
    assert "refused" in instance.errors()[-1]
    instance.close()


def test_fixed_parameter_cannot_change_after_initialization(fmu_dir):
    instance = Instance(fmu_dir("HvActuator"))
    instance.fmu.exitInitializationMode()
    instance.set("zeta", 0.1)
    instance.set("fault_fin", 2)
    assert instance.get("zeta") == 0.7
    assert instance.fmu.getInteger([instance.variables["fault_fin"].valueReference]) == [0]
    errors = instance.errors()
    assert len(errors) == 2
    assert "fmi2SetReal: parameter zeta is fixed: it cannot change after init" in errors[0]
    assert "fmi2SetInteger: parameter fault_fin is fixed" in errors[1]
    instance.fmu.doStep(0.0, 0.005)  # the instance itself is unharmed
    instance.close()


def test_outputs_cannot_be_set(fmu_dir):
    instance = Instance(fmu_dir("HvActuator"))
    instance.set("delta_1", 0.3)
    instance.fmu.exitInitializationMode()
    assert instance.get("delta_1") == 0.0
    assert "fmi2SetReal: delta_1 is an output: it cannot be set; ignored" in instance.errors()[0]
    instance.close()


def test_wrong_type_or_unknown_value_reference_is_an_error_not_a_crash(fmu_dir):
    instance = Instance(fmu_dir("HvActuator"))
    zeta, fault_fin = instance.variables["zeta"], instance.variables["fault_fin"]
    assert instance.fmu.getInteger([zeta.valueReference]) == [0]
    instance.fmu.setReal([fault_fin.valueReference], [3.0])
    instance.fmu.exitInitializationMode()
    assert instance.fmu.getReal([999]) != instance.fmu.getReal([999])  # NaN
    assert instance.errors() == [
        "HvActuator 'instance': fmi2GetInteger: zeta is not an Integer variable",
        "HvActuator 'instance': fmi2SetReal: fault_fin is not a Real variable; ignored",
        "HvActuator 'instance': fmi2GetReal: no variable has value reference 999",
        "HvActuator 'instance': fmi2GetReal: no variable has value reference 999",
    ]
    instance.fmu.doStep(0.0, 0.005)  # unharmed: fault_fin kept its value
    assert instance.fmu.getInteger([fault_fin.valueReference]) == [0]
    instance.close()


@pytest.mark.slow
def test_process_survives_failed_instances_and_exits_cleanly(fmu_dir):
    """Failing instances freed as the master frees them, many times over: the process, with
    its normal interpreter teardown, must end with status 0."""
    script = textwrap.dedent(f"""
        import sys
        sys.path[:0] = {sys.path!r}
        from tests.fmus.test_failures import Instance
        from pathlib import Path
        for k in range(30):
            instance = Instance(Path({str(fmu_dir("HvActuator"))!r}), f"i{{k}}")
            instance.set("fault_fin", 7)
            instance.fmu.exitInitializationMode()
            try:
                instance.fmu.doStep(0.0, 0.005)
            except Exception:
                pass
            instance.close()
        print("done", flush=True)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=300, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "done"
