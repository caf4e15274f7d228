"""A small adapter per FMI version over fmpy's FMU classes (FMI 2.0 and 3.0 co-simulation).

The master speaks to :class:`SlaveAdapter`; :func:`open_slave` picks the implementation from
the model description's ``fmiVersion``: :class:`Fmi2Adapter` over ``FMU2Slave``,
:class:`Fmi3Adapter` over ``FMU3Slave``. The hot path (set inputs, doStep, get outputs) calls
the FMU's C functions ``fmi2SetReal``/``fmi2GetReal``/``fmi2DoStep`` directly, with the status
checked as fmpy checks it (FMI 3.0: fmpy's ``fmi3SetFloat64``/``fmi3GetFloat64``/``fmi3DoStep``),
with value-reference and value arrays prepared once (:meth:`SlaveAdapter.reader`,
:meth:`SlaveAdapter.writer`): the values live in numpy arrays that the ctypes buffers share, so
a cycle builds no list, dict or string. FMI 2.0's three are called as bare function pointers
with every argument a prepared ctypes object (:func:`_bare`): ctypes then converts nothing.

The master's value types are FMI 2.0's (Real, Integer, Boolean, String); an FMI 3.0 FMU's
Float64 and Int32 variables are bound as Real and Integer (:data:`FMI3_AS_FMI2`), its Boolean
(a C ``bool``, one byte) through a byte buffer copied to and from the master's int32 store.
Other FMI 3.0 types (Float32, Int8 ... UInt64, Binary, Clock, arrays) keep their names and are
refused where the master would have to exchange them.

Instances are freed without unloading their shared libraries: a process that loaded pythonfmu
FMUs through fmpy can abort at exit after ``dlclose`` (see docs/orchestration.md).
"""

from __future__ import annotations

import collections
import ctypes
import functools
import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
from fmpy import calloc, free, platform, platform_tuple, sharedLibraryExtension
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2Boolean,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Integer,
    fmi2Real,
    fmi2ValueReference,
)
from fmpy.fmi3 import (
    FMU3Slave,
    fmi3Boolean,
    fmi3Float64,
    fmi3Int32,
    fmi3ValueReference,
)
from fmpy.logging import addLoggerProxy
from fmpy.model_description import ModelDescription, read_model_description

from orchestration.archive import safe_extract
from orchestration.errors import ScenarioError
from orchestration.xmlsafe import parse_xml

STATUS_LABELS = ("ok", "warning", "discard", "error", "fatal", "pending")

#: numpy dtype holding each FMI 2 value type in the master's value stores
STORE_DTYPE = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}
_CTYPE = {"Real": fmi2Real, "Integer": fmi2Integer, "Boolean": fmi2Integer}

#: the master's (FMI 2.0) value type of an FMI 3.0 type it exchanges
FMI3_AS_FMI2 = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean", "String": "String"}
_FMI3_NAME = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
_FMI3_CTYPE = {"Real": fmi3Float64, "Integer": fmi3Int32, "Boolean": fmi3Boolean}
_SUPPORTED = ("2.0", "3.0")


@dataclass(frozen=True)
class FmuPackage:
    """An unpacked FMU: its folder and its (schema-validated) model description."""

    source: Path
    directory: Path
    model_description: ModelDescription


def open_fmu(source: Path, directory: Path, component: str) -> FmuPackage:
    """Unpack ``source`` safely into ``directory`` and read its model description."""
    safe_extract(source, directory)
    xml_path = directory / "modelDescription.xml"
    if not xml_path.is_file():
        raise ScenarioError(f"{source}: no modelDescription.xml (component '{component}')")
    parse_xml(xml_path)
    try:
        description = read_model_description(str(directory), validate=True)
    except Exception as exc:  # fmpy raises plain Exception for schema problems
        raise ScenarioError(f"{source}: invalid modelDescription.xml: {exc}") from None
    if description.fmiVersion not in _SUPPORTED:
        raise ScenarioError(f"{source}: FMI {description.fmiVersion} is not supported "
                            f"(component '{component}'; FMI 2.0 and 3.0 co-simulation only)")
    if description.coSimulation is None:
        raise ScenarioError(f"{source}: the FMU has no co-simulation interface "
                            f"(component '{component}')")
    folder = platform if description.fmiVersion == "2.0" else platform_tuple
    library = (directory / "binaries" / folder
               / f"{description.coSimulation.modelIdentifier}{sharedLibraryExtension}")
    if not library.is_file():
        raise ScenarioError(f"{source}: no binary for platform {folder} "
                            f"(binaries/{folder}/{library.name}; component '{component}')")
    return FmuPackage(source, directory, description)


class SlaveAdapter(Protocol):
    """What the master needs from an FMU instance, whatever its FMI version (``errors``: the
    first messages it logged with status error or fatal)."""

    errors: list[str]

    def instantiate(self) -> None: ...
    def setup_experiment(self, start_time: float, stop_time: float) -> None: ...
    def enter_initialization_mode(self) -> None: ...
    def exit_initialization_mode(self) -> None: ...
    def set_values(self, value_type: str, references: Sequence[int],
                   values: Sequence[object]) -> None: ...
    def reader(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]: ...
    def writer(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]: ...
    def stepper(self) -> Callable[[float, float], object]: ...
    def last_messages(self) -> str: ...
    def record_failure(self, status: int) -> None: ...
    def close(self) -> None: ...


class _Instance:
    """What both adapters share: the instance's name and log, failure bookkeeping and the
    terminate-and-free sequence (the library stays loaded)."""

    _fmu: FMU2Slave | FMU3Slave

    def __init__(self, instance_name: str) -> None:
        self.name = instance_name
        self._messages: collections.deque[str] = collections.deque(maxlen=20)
        self.errors: list[str] = []
        """The first messages the FMU logged with status error or fatal (at most 5)."""
        self._instantiated = False
        self._initialized = False
        self._worst_status = 0

    def _keep(self, status: int, message: bytes | None) -> None:
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        text = " ".join((message or b"").decode("utf-8", "replace").split())
        self._messages.append(f"[{label}] {text}")
        if status >= 3 and len(self.errors) < 5:
            self.errors.append(text)

    def last_messages(self) -> str:
        """The FMU's most recent log messages, oldest first, as one line."""
        return " | ".join(list(self._messages)[-3:])

    def _guard(self, call: Callable[[], object]) -> object:
        try:
            return call()
        except FMICallException as exc:
            self.record_failure(exc.status)
            raise

    def record_failure(self, status: int) -> None:
        """Remember a failed call's status: after error no terminate, after fatal no call."""
        self._worst_status = max(self._worst_status, status)

    def _free(self) -> None:
        raise NotImplementedError  # each FMI version's fmiXFreeInstance

    def close(self) -> None:
        """Terminate and free the instance as the standard allows; keep the library loaded."""
        if not self._instantiated or self._worst_status >= 4:
            return
        self._instantiated = False
        try:
            if self._initialized and self._worst_status < 3:
                self._fmu.terminate()
        except FMICallException:
            pass
        try:
            self._free()
        except FMICallException:
            pass


_WARNING = 1
"""The highest status a call may return without failing (fmi2Warning, fmi3Warning)."""


def _bare(fmu: FMU2Slave, name: str) -> Callable[..., int]:
    """The FMU's C function ``name`` (returning an ``int`` status) without argument types.

    Called with ctypes objects only (the component as ``c_void_p``, sizes as ``c_size_t``,
    arrays, ``c_double``), ctypes passes them as they are; fmpy's typed function converts each
    argument on every call (0.9 us a call against 0.3 us, measured on a libm function)."""
    address = ctypes.cast(getattr(fmu.dll, name), ctypes.c_void_p).value
    return ctypes.CFUNCTYPE(ctypes.c_int)(address)


def _checked(fmu: FMU2Slave, name: str, *arguments: object) -> Callable[[], None]:
    """A no-argument call of the FMU's C function ``name`` with ``arguments`` (ctypes
    objects), raising fmpy's ``FMICallException`` on a status above warning, as fmpy's own
    method does, without fmpy's two Python frames per call."""
    call = functools.partial(_bare(fmu, name), *arguments)

    def checked() -> None:
        status = call()
        if status > _WARNING:
            raise FMICallException(function=name, status=status)

    return checked


_LOG_ROUTES: weakref.WeakValueDictionary[bytes, _Instance] = weakref.WeakValueDictionary()
"""The live FMI 2.0 instances by instance name, for the process-wide logger callback."""


class Fmi2Adapter(_Instance):
    """FMI 2.0 co-simulation instance over fmpy's ``FMU2Slave``.

    Every call raises fmpy's ``FMICallException`` on status discard, error or fatal; the FMU's
    log messages (the pythonfmu exception text among them) are kept for the error message.
    """

    def __init__(self, package: FmuPackage, instance_name: str) -> None:
        super().__init__(instance_name)
        description = package.model_description
        self._fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(package.directory),
                              modelIdentifier=description.coSimulation.modelIdentifier,
                              instanceName=instance_name)
        _LOG_ROUTES[instance_name.encode()] = self
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self._callbacks))

    def _log(self, _environment, instance_name, status, _category, message) -> None:
        # fmpy's logger proxy keeps one Python callback per process (the last one installed),
        # so every FMI 2.0 instance's messages arrive here: route them by instance name
        route = _LOG_ROUTES.get(instance_name or b"", self)
        route._keep(status, message)

    def instantiate(self) -> None:
        self._guard(lambda: self._fmu.instantiate(callbacks=self._callbacks, loggingOn=True))
        self._instantiated = True

    def setup_experiment(self, start_time: float, stop_time: float) -> None:
        self._guard(lambda: self._fmu.setupExperiment(startTime=start_time, stopTime=stop_time))

    def enter_initialization_mode(self) -> None:
        self._guard(self._fmu.enterInitializationMode)
        self._initialized = True

    def exit_initialization_mode(self) -> None:
        self._guard(self._fmu.exitInitializationMode)

    def set_values(self, value_type: str, references: Sequence[int],
                   values: Sequence[object]) -> None:
        """Slow path (start values): fmpy's list-based setters."""
        setter = {"Real": self._fmu.setReal, "Integer": self._fmu.setInteger,
                  "Boolean": self._fmu.setBoolean, "String": self._fmu.setString}[value_type]
        self._guard(lambda: setter(list(references), list(values)))

    def _prepared(self, value_type: str, references: Sequence[int],
                  buffer: np.ndarray) -> tuple:
        count = len(references)
        if buffer.dtype != STORE_DTYPE[value_type] or buffer.shape != (count,):
            raise ValueError("buffer does not match the value references")
        vrs = (fmi2ValueReference * count)(*references)
        return vrs, count, (_CTYPE[value_type] * count).from_buffer(buffer)

    def reader(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]:
        """A no-argument call that fills ``buffer`` (shared, not copied) from the FMU."""
        vrs, count, values = self._prepared(value_type, references, buffer)
        return _checked(self._fmu, f"fmi2Get{value_type}", ctypes.c_void_p(self._fmu.component),
                        vrs, ctypes.c_size_t(count), values)

    def writer(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]:
        """A no-argument call that sends ``buffer``'s current contents to the FMU."""
        vrs, count, values = self._prepared(value_type, references, buffer)
        return _checked(self._fmu, f"fmi2Set{value_type}", ctypes.c_void_p(self._fmu.component),
                        vrs, ctypes.c_size_t(count), values)

    def stepper(self) -> Callable[[float, float], object]:
        """``step(current_time, step_size)``: fmi2DoStep with noSetFMUStatePriorToCurrentPoint."""
        function, component = _bare(self._fmu, "fmi2DoStep"), ctypes.c_void_p(self._fmu.component)
        time, size, no_prior = ctypes.c_double(), ctypes.c_double(), fmi2Boolean(1)

        def step(current_time: float, step_size: float) -> None:
            time.value, size.value = current_time, step_size
            status = function(component, time, size, no_prior)
            if status > _WARNING:
                raise FMICallException(function="fmi2DoStep", status=status)

        return step

    def _free(self) -> None:
        self._fmu.fmi2FreeInstance(self._fmu.component)


class Fmi3TerminateRequest(RuntimeError):
    """An FMI 3.0 FMU set ``terminateSimulation`` in ``fmi3DoStep``."""


class Fmi3Adapter(_Instance):
    """FMI 3.0 co-simulation instance over fmpy's ``FMU3Slave``, the interface of
    :class:`Fmi2Adapter`.

    FMI 3.0 has no ``setupExperiment``: :meth:`setup_experiment` keeps the start and stop
    times for ``fmi3EnterInitializationMode``. Every call raises fmpy's ``FMICallException`` on
    status discard, error or fatal; the log messages are kept for the error message. The
    instance is created without event mode and without early return; a step that sets
    ``terminateSimulation`` raises :class:`Fmi3TerminateRequest`.
    """

    def __init__(self, package: FmuPackage, instance_name: str) -> None:
        super().__init__(instance_name)
        description = package.model_description
        self._fmu = FMU3Slave(guid=description.guid, unzipDirectory=str(package.directory),
                              modelIdentifier=description.coSimulation.modelIdentifier,
                              instanceName=instance_name)
        self._types = {v.valueReference: v.type for v in description.modelVariables}
        self._start_time, self._stop_time = 0.0, None

    def _log(self, _environment, status, _category, message) -> None:
        self._keep(status, message)

    def instantiate(self) -> None:
        self._fmu.instantiate(loggingOn=True, logMessage=self._log)  # fmpy keeps the callback
        self._instantiated = True

    def setup_experiment(self, start_time: float, stop_time: float) -> None:
        """Keep the experiment's times for fmi3EnterInitializationMode."""
        self._start_time, self._stop_time = start_time, stop_time

    def enter_initialization_mode(self) -> None:
        self._guard(lambda: self._fmu.enterInitializationMode(startTime=self._start_time,
                                                              stopTime=self._stop_time))
        self._initialized = True

    def exit_initialization_mode(self) -> None:
        self._guard(self._fmu.exitInitializationMode)

    def set_values(self, value_type: str, references: Sequence[int],
                   values: Sequence[object]) -> None:
        """Slow path (start values): fmpy's list-based setters, by each variable's FMI 3.0
        type (an Integer value may set an Int32, an Int64 or an Enumeration)."""
        groups: dict[str, tuple[list, list]] = {}
        for reference, value in zip(references, values, strict=True):
            kind = self._types.get(reference)
            if kind is None:
                raise ValueError(f"no variable has value reference {reference}")
            refs, vals = groups.setdefault(kind, ([], []))
            refs.append(reference)
            vals.append(value)
        for kind, (refs, vals) in groups.items():
            setter = getattr(self._fmu, f"set{'Int64' if kind == 'Enumeration' else kind}", None)
            if setter is None or kind in ("Binary", "Clock"):
                raise ValueError(f"cannot set FMI 3.0 {kind} variables")
            self._guard(lambda s=setter, r=refs, v=vals: s(r, v))

    def _prepared(self, value_type: str, references: Sequence[int],
                  buffer: np.ndarray) -> tuple:
        count = len(references)
        if buffer.dtype != STORE_DTYPE[value_type] or buffer.shape != (count,):
            raise ValueError("buffer does not match the value references")
        vrs = (fmi3ValueReference * count)(*references)
        if value_type == "Boolean":
            return vrs, count, (fmi3Boolean * count)()
        return vrs, count, (_FMI3_CTYPE[value_type] * count).from_buffer(buffer)

    def reader(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]:
        """A no-argument call that fills ``buffer`` (shared, not copied) from the FMU; Boolean
        values go through a byte buffer."""
        vrs, count, values = self._prepared(value_type, references, buffer)
        get = getattr(self._fmu, f"fmi3Get{_FMI3_NAME[value_type]}")
        call = functools.partial(get, self._fmu.component, vrs, count, values, count)
        if value_type != "Boolean":
            return call
        as_bytes = np.frombuffer(values, dtype=np.bool_)

        def read_booleans() -> None:
            call()
            np.copyto(buffer, as_bytes, casting="unsafe")

        return read_booleans

    def writer(self, value_type: str, references: Sequence[int],
               buffer: np.ndarray) -> Callable[[], object]:
        """A no-argument call that sends ``buffer``'s current contents to the FMU."""
        vrs, count, values = self._prepared(value_type, references, buffer)
        put = getattr(self._fmu, f"fmi3Set{_FMI3_NAME[value_type]}")
        call = functools.partial(put, self._fmu.component, vrs, count, values, count)
        if value_type != "Boolean":
            return call
        as_bytes = np.frombuffer(values, dtype=np.bool_)

        def write_booleans() -> None:
            np.not_equal(buffer, 0, out=as_bytes)
            call()

        return write_booleans

    def stepper(self) -> Callable[[float, float], object]:
        """``step(current_time, step_size)``: fmi3DoStep with noSetFMUStatePriorToCurrentPoint,
        the four out-arguments prepared once."""
        do_step, instance = self._fmu.fmi3DoStep, self._fmu.component
        event, terminate, early = fmi3Boolean(), fmi3Boolean(), fmi3Boolean()
        last_time = fmi3Float64()
        pointers = (ctypes.byref(event), ctypes.byref(terminate), ctypes.byref(early),
                    ctypes.byref(last_time))

        def step(current_time: float, step_size: float) -> None:
            do_step(instance, current_time, step_size, True, *pointers)
            if terminate.value:
                raise Fmi3TerminateRequest(f"the FMU requested terminateSimulation at "
                                           f"t = {last_time.value!r} s")

        return step

    def _free(self) -> None:
        self._fmu.fmi3FreeInstance(self._fmu.component)


def open_slave(package: FmuPackage, instance_name: str) -> Fmi2Adapter | Fmi3Adapter:
    """The adapter for the FMU's FMI version (2.0 or 3.0)."""
    if package.model_description.fmiVersion == "3.0":
        return Fmi3Adapter(package, instance_name)
    return Fmi2Adapter(package, instance_name)
