"""The FMI-version-neutral side of a slave: variable values, guarded initialization and steps.

A :class:`SlaveIO` binds a :class:`fmus.runtime.variables.VariableTable` to a pythonfmu or pythonfmu3
slave instance. It holds every variable's value in one list indexed by value reference, serves
the get and set calls by the table's types (Real, Integer, Boolean, String) and runs the slave's
hvfmu calls so that no Python exception ever leaves the slave. It imports neither pythonfmu nor
pythonfmu3: the per-version subclasses (:mod:`fmus.runtime.component_io` for FMI 2.0,
:mod:`fmus.runtime.component_io_fmi3` for FMI 3.0) register the variables with their library, bind the
get/set methods under the names their library calls, and name the FMI functions and types in
messages (``fmi2GetReal``, ``fmi3GetFloat64``).

Why never raise: pythonfmu 0.7.0 and pythonfmu3 0.3.4 both turn an exception into fmi*Fatal
and release the Python slave object a second time when the instance is freed, which corrupts
the heap. So a failure is logged through the FMU logger with its real message (status error)
and reported the only other way the libraries offer: ``doStep`` returns false (fmi*Discard).
The instance is then failed: its outputs are NaN and every further ``doStep`` is refused with
the same message. Parameters out of range are rejected the same way when the component is built:
neither library looks at the return value of the initialization calls, so the rejection is the
logged error (which a master treats as the rejection of its set-up) and the refusal of the first
``doStep``.

Initialization (FMI 2.0 section 4.2.4, FMI 3.0 section 4.2.2): ``enterInitializationMode``
builds the component from the values set before it, so every output is valid in Initialization
Mode, where a master may read it (OMSimulator does). A parameter set to another value in
Initialization Mode marks the build stale; the next get, or ``exitInitializationMode``, rebuilds
it from the parameters then set. Inputs do not enter the initial outputs (modelDescription.xml's
InitialUnknowns depend on the parameters only): an input set then changes no output.

Shared signals: a subclass may hand :meth:`SlaveIO.share` the buffer its FMU's binary serves
the input and output Reals from after Initialization Mode (:mod:`fmus.runtime.signals`). The
values are then copied into it at ``exitInitializationMode``, and from there on the inputs are
read from it (the slave's ``_advance`` gets a copy as a numpy array, not a list) and the outputs
written to it; the binary answers those get and set calls itself, so the values list no longer
holds them.
"""

from __future__ import annotations

import math
import traceback
from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from fmus.runtime.variables import Value, VariableTable
from hvfmu.parameters import ParameterError

_CAST = {"Real": float, "Integer": int, "Boolean": bool, "String": str}

Create = Callable[[dict[str, Value]], Sequence[float]]
"""Builds the component from the parameter values; returns the initial outputs."""

Advance = Callable[[float, float, list[float] | NDArray[np.float64]],
                   Sequence[float] | NDArray[np.float64]]
"""Steps the component from ``time`` by ``dt`` [s] with the inputs (a list, or with a shared
buffer an array: the component's own copy either way); returns the outputs (an array is copied at
once: it may be the component's own)."""


def describe(exc: BaseException) -> str:
    """``Type: message (file:line in function)`` of an exception, at the innermost frame."""
    text = f"{type(exc).__name__}: {exc}"
    frames = traceback.extract_tb(exc.__traceback__)
    if frames:
        last = frames[-1]
        text += f" ({last.filename.rsplit('/', 1)[-1]}:{last.lineno} in {last.name})"
    return text


class SlaveIO:
    """Values and FMI behaviour of one slave instance; see the module docstring.

    Subclasses set the class attributes: ``FUNCTION_PREFIX`` (``"fmi2"``), ``TYPE_NAMES`` (the
    FMI type name of each access kind: the table's types plus any kind the library has an
    accessor for that no variable can have), ``PLACEHOLDERS`` (what a refused get returns per
    kind) and ``ERROR``/``WARNING`` (the library's log statuses). The slave must have
    ``instance_name`` and ``log(message, status)``, as pythonfmu's and pythonfmu3's do.
    """

    FUNCTION_PREFIX: ClassVar[str]
    TYPE_NAMES: ClassVar[Mapping[str, str]]
    PLACEHOLDERS: ClassVar[Mapping[str, Any]]
    ERROR: ClassVar[Any]
    WARNING: ClassVar[Any]

    def __init__(self, slave: Any, table: VariableTable) -> None:
        self._slave = slave
        self.table = table
        self.values: list[Value] = [
            math.nan if v.start is None else v.start for v in table.variables
        ]
        """Every variable's value, indexed by value reference (outputs NaN until initialized)."""
        self._inputs = table.span("input")
        self._outputs = table.span("output")
        self._output_count = self._outputs.stop - self._outputs.start
        self._input_references = list(range(self._inputs.start, self._inputs.stop))
        self._output_references = list(range(self._outputs.start, self._outputs.stop))
        self.initialized = False
        self.failure: str | None = None
        self._create: Create | None = None
        """The slave's build function, from ``enterInitializationMode`` on."""
        self._stale = False
        """A parameter changed in Initialization Mode since the last build."""
        self._shared_inputs: NDArray[np.float64] | None = None
        self._shared_outputs: NDArray[np.float64] | None = None
        self._direct = False
        """Initialized with a shared buffer: inputs and outputs live in it."""

    def share(self, buffer: NDArray[np.float64] | None) -> bool:
        """Use ``buffer`` (the inputs, then the outputs: every signal is a Real) for the signals
        after initialization; False (nothing shared) when it is None."""
        if buffer is None:
            return False
        count = self._inputs.stop - self._inputs.start
        self._shared_inputs, self._shared_outputs = buffer[:count], buffer[count:]
        return True

    # ----------------------------------------------------------------------------------------
    # Values
    # ----------------------------------------------------------------------------------------

    def get_reals(self, references: Sequence[int]) -> list[float]:
        """Get of Real (Float64) values, with a fast path for what a master reads every step:
        all outputs."""
        if self._stale:
            self._build()
        if references == self._output_references:
            return self.values[self._outputs]
        return self.get_values("Real", references)

    def set_reals(self, references: Sequence[int], values: Sequence[float]) -> None:
        """Set of Real (Float64) values, with a fast path for what a master sets every step:
        all inputs."""
        if references == self._input_references:
            self.values[self._inputs] = values
        else:
            self.set_values("Real", references, values)

    def get_values(self, kind: str, references: Sequence[int]) -> list[Any]:
        """Get of ``kind`` values; a reference that is not a ``kind`` variable logs an error and
        gives the kind's placeholder (NaN, 0, false or "")."""
        if self._stale:
            self._build()
        variables, values = self.table.variables, self.values
        out = []
        for r in references:
            if 0 <= r < len(variables) and variables[r].type == kind:
                out.append(values[r])
            else:
                self.error(f"{self._function('Get', kind)}: {self._refusal(r, kind)}")
                out.append(self.PLACEHOLDERS[kind])
        return out

    def set_values(self, kind: str, references: Sequence[int], values: Sequence[Any]) -> None:
        """Set of ``kind`` values: inputs any time, parameters until the end of
        initialization; anything else is logged as an error and ignored."""
        variables = self.table.variables
        for r, value in zip(references, values, strict=True):
            variable = variables[r] if 0 <= r < len(variables) else None
            if (
                variable is not None
                and variable.type == kind
                and (variable.causality == "input" or
                     (variable.causality == "parameter" and not self.initialized))
            ):  # fmt: skip
                cast = _CAST[kind](value)
                if variable.causality == "parameter" and self._create is not None:
                    self._stale = self._stale or cast != self.values[r]
                self.values[r] = cast
            else:
                self.error(f"{self._function('Set', kind)}: {self._refusal(r, kind)}; ignored")

    def _function(self, verb: str, kind: str) -> str:
        return f"{self.FUNCTION_PREFIX}{verb}{self.TYPE_NAMES[kind]}"

    def _refusal(self, reference: int, kind: str) -> str:
        """Why the variable at ``reference`` cannot be accessed (or set now) as a ``kind``."""
        if not 0 <= reference < len(self.values):
            return f"no variable has value reference {reference}"
        variable = self.table.variables[reference]
        if variable.type != kind:
            name = self.TYPE_NAMES[kind]
            article = "an" if name[0] in "AEIOU" else "a"
            return f"{variable.name} is not {article} {name} variable"
        if variable.causality == "output":
            return f"{variable.name} is an output: it cannot be set"
        return f"parameter {variable.name} is fixed: it cannot change after initialization"

    def parameters(self) -> dict[str, Value]:
        """The parameter values by name, as Python float, int, bool or str."""
        return {
            v.name: self.values[r]
            for r, v in enumerate(self.table.variables)
            if v.causality == "parameter"
        }

    def _publish(self, outputs: Sequence[float]) -> None:
        if len(outputs) != self._output_count:
            raise ValueError(f"{len(outputs)} outputs computed, {self._output_count} declared")
        if self._direct:
            self._shared_outputs[:] = outputs
        else:
            self.values[self._outputs] = (
                outputs.tolist() if isinstance(outputs, np.ndarray) else outputs)

    # ----------------------------------------------------------------------------------------
    # Guarded calls
    # ----------------------------------------------------------------------------------------

    def error(self, message: str) -> None:
        """Log an error through the FMU logger, naming the model and the instance."""
        identity = f"{self.table.model_identifier} '{self._slave.instance_name}'"
        self._slave.log(f"{identity}: {message}", self.ERROR)

    def warning(self, message: str) -> None:
        """Log a warning through the FMU logger, naming the model and the instance."""
        identity = f"{self.table.model_identifier} '{self._slave.instance_name}'"
        self._slave.log(f"{identity}: {message}", self.WARNING)

    def _fail(self, message: str) -> None:
        self.failure = message
        self.values[self._outputs] = [math.nan] * self._output_count
        if self._direct:
            self._shared_outputs[:] = math.nan
        self.error(message)

    def enter_initialization(self, create: Create) -> None:
        """Build the component from the values set so far and publish its initial outputs (the
        body of ``enter_initialization_mode``); ``create`` rebuilds it after a parameter change."""
        self._create = create
        self._build()

    def initialize(self, create: Create) -> None:
        """End initialization (the body of ``exit_initialization_mode``): rebuild if a parameter
        changed since the last build (or build, for a host that skipped
        ``enterInitializationMode``); parameters are fixed from here on."""
        if self._create is None or self._stale:
            self._create = create
            self._build()
        self.initialized = True
        if self._shared_inputs is not None:
            self._shared_inputs[:] = self.values[self._inputs]
            self._shared_outputs[:] = self.values[self._outputs]
            self._direct = True

    def _build(self) -> None:
        """Build the component from the parameters and publish its outputs; a rejection is
        logged and fails the instance (until a later build succeeds).

        A :class:`hvfmu.parameters.ParameterError` (names in the FMU's variable names: a slave
        that nests parameter sets renames them) is logged as ``rejected parameter NAME =
        VALUE: REASON``; any other failure with its exception type and place."""
        self._stale = False
        self.failure = None
        try:
            self._publish(self._create(self.parameters()))
        except ParameterError as exc:
            plural = "s" if len(exc.names) > 1 else ""
            self._fail(f"rejected parameter{plural} {exc.statement()}")
        except Exception as exc:  # any failure, reported through the FMU logger: never raise
            self._fail(f"initialization failed: {describe(exc)}")

    def step(self, advance: Advance, time: float, dt: float) -> bool:
        """One ``do_step``: advance the component and publish its outputs; False (fmi*Discard)
        and a logged error on failure or once failed."""
        if self.failure is not None:
            self.error(f"doStep at t = {time:.9g} s refused: {self.failure}")
            return False
        if not self.initialized:
            self._fail("doStep called before exitInitializationMode")
            return False
        inputs = self._shared_inputs.copy() if self._direct else self.values[self._inputs]
        try:
            self._publish(advance(time, dt, inputs))
        except Exception as exc:  # any failure, reported through the FMU logger: never raise
            self._fail(f"doStep from t = {time:.9g} s by {dt:.9g} s failed: {describe(exc)}")
            return False
        return True
