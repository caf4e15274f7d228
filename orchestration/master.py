"""The fixed-step co-simulation master algorithm.

Time is ``t_k = start + k * h`` for the integer step count ``k`` (never accumulated) unless
another clock is chosen (:data:`CLOCKS`, to reproduce another engine's communication points
bit for bit: ``accumulate`` is Ecos's ``t += h``, ``nanoseconds`` libcosim's integer
nanoseconds). A run:

1. instantiate every component, ``fmi2SetupExperiment``, apply the start values (parameter
   bindings and ``--set``; SSP 1.0 applies them before initialization mode, where FMI 2.0
   allows setting ``exact`` and ``approx`` variables);
2. enter initialization mode; read all outputs, then repeat "set connected inputs, read
   outputs" over the components in execution order until no output changes (bit for bit),
   at most ``MAX_INITIALIZATION_SWEEPS`` sweeps; exit initialization mode; read the outputs;
3. for each step, Gauss-Seidel (default): each component in execution order first refreshes
   the direct-feedthrough outputs it reads (topological order), then sets its inputs from
   the latest values, steps from ``t_k`` to ``t_k + h`` and reads its outputs, so a
   component later in the order sees the outputs its predecessors computed in this step.
   Jacobi: all components set their inputs from the values at ``t_k``, all step, all read.
   Either way, the direct-feedthrough outputs are then refreshed in topological order so the
   values recorded at ``t_{k+1}`` are consistent. Jacobi therefore delays every connection
   by one step relative to a Gauss-Seidel predecessor (the delay libcosim, Ecos and
   OMSimulator have); a Gauss-Seidel connection from a later to an earlier component in the
   order has the same one-step delay as Jacobi;
4. after each step every Real output must be finite; results are recorded at every
   ``decimation``-th step and at the last step;
5. with a stop condition (``CoupledSystem.stop_when``, the ``stopWhen`` annotation) the run
   ends, completed, after the first step at which that output is non-zero (recorded).

A component that rejects its set-up, by logging an error or returning an error status before
the first step (FMI 2.0 lets ``fmi2ExitInitializationMode`` report out-of-range parameters only
so; pythonfmu FMUs can only log them), ends the run as ``rejected`` with the component's first
error message: bad input, nothing was stepped. After that, a failing FMU call, a non-finite
output or an exception stops the run: the outcome keeps the results up to the last good step,
marked ``failed`` with a message naming time, component and cause. A stop request (Ctrl-C) ends
it as ``interrupted``.
"""

from __future__ import annotations

import itertools
import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from fmpy.fmi1 import FMICallException

from orchestration.errors import SimulationError
from orchestration.exchange import ComponentPort, OutputSlot, ValueStores
from orchestration.fmi import STATUS_LABELS, open_slave
from orchestration.results import Results
from orchestration.system import CoupledSystem

MAX_INITIALIZATION_SWEEPS = 50
_STEP_TOLERANCE = 1e-9
_NANOSECONDS_PER_SECOND = 1_000_000_000

CLOCKS = ("multiply", "accumulate", "nanoseconds")
"""How the communication points ``t_k`` and the step sizes ``h_k`` passed to ``fmi2DoStep``
[s] are formed: ``multiply``: ``t_k = start + k * h``, ``h_k = h`` (the default);
``accumulate``: ``t_{k+1} = t_k + h`` in double precision, ``h_k = h`` (Ecos);
``nanoseconds``: integer nanoseconds ``T_k = round(start * 1e9) + k * round(h * 1e9)``,
``t_k = T_k / 1e9`` correctly rounded, ``h_k = t_{k+1} - t_k`` (libcosim)."""


def step_count(start_time: float, stop_time: float, step_size: float) -> int:
    """Steps of ``step_size`` to reach ``stop_time``: the nearest integer when the span is a
    multiple to 1e-9 relative, else rounded up so the run covers ``stop_time``."""
    ratio = (stop_time - start_time) / step_size
    nearest = round(ratio)
    if abs(ratio - nearest) <= _STEP_TOLERANCE * max(1.0, abs(ratio)):
        return max(1, nearest)
    return max(1, math.ceil(ratio))


def communication_points(clock: str, start_time: float, step_size: float,
                         steps: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``steps + 1`` communication points ``t_0 .. t_steps`` [s] of ``clock`` (one of
    :data:`CLOCKS`) and the ``steps`` step sizes [s] passed to ``fmi2DoStep``."""
    if clock == "multiply":
        return start_time + np.arange(steps + 1) * step_size, np.full(steps, step_size)
    if clock == "accumulate":
        sums = itertools.accumulate(itertools.repeat(step_size, steps), initial=start_time)
        return np.fromiter(sums, dtype=np.float64, count=steps + 1), np.full(steps, step_size)
    if clock == "nanoseconds":
        start_ns = round(start_time * _NANOSECONDS_PER_SECOND)
        step_ns = round(step_size * _NANOSECONDS_PER_SECOND)
        if step_ns <= 0:
            raise ValueError(f"clock 'nanoseconds': step size {step_size!r} s is below 1 ns")
        times = np.array([(start_ns + k * step_ns) / _NANOSECONDS_PER_SECOND
                          for k in range(steps + 1)])
        return times, np.diff(times)
    raise ValueError(f"unknown clock '{clock}' (expected one of {', '.join(CLOCKS)})")


@dataclass
class RunOutcome:
    """How a run ended and what it produced."""

    status: str  # "completed" | "rejected" | "failed" | "interrupted"
    message: str
    steps_completed: int
    planned_steps: int
    results: Results
    stopped_by: str | None = None
    """The stop condition's ``component.output`` when it ended the run, else None."""


class Master:
    """Runs one :class:`CoupledSystem`; use as a context manager (frees the instances).

    ``record`` selects the recorded outputs as ``component.variable`` names (default: all
    outputs, component by component in SSD order; within a component its Real, then Integer,
    then Boolean outputs, each in model-description order). ``clock`` is one of
    :data:`CLOCKS` (default ``multiply``: ``t_k = start + k * h``).
    """

    def __init__(self, system: CoupledSystem, record: Sequence[str] | None = None,
                 clock: str = "multiply") -> None:
        self.system = system
        self.planned_steps = step_count(system.start_time, system.stop_time, system.step_size)
        self._times, self._step_sizes = communication_points(
            clock, system.start_time, system.step_size, self.planned_steps)
        self._stores = ValueStores(system.components)
        self._slots = self._recorded_slots(record)
        self._ports: dict[str, ComponentPort] = {}
        self._current: str | None = None
        self._step = 0
        self._rows = 0
        self._snapshot_step = -1
        self._recorded_step = -1
        self._stopped = False
        self._stop_slot = None if system.stop_when is None else next(
            s for s in self._stores.slots
            if (s.component, s.variable.name) == tuple(system.stop_when))
        self._allocate()

    def _recorded_slots(self, record: Sequence[str] | None) -> list[OutputSlot]:
        if record is None:
            return list(self._stores.slots)
        by_name = {f"{s.component}.{s.variable.name}": s for s in self._stores.slots}
        unknown = [name for name in record if name not in by_name]
        if unknown:
            raise ValueError(f"'{unknown[0]}' is not an output of the system")
        return [by_name[name] for name in record]

    def __enter__(self) -> Master:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Terminate and free all instances (their shared libraries stay loaded)."""
        for port in self._ports.values():
            port.adapter.close()

    # -- recording ---------------------------------------------------------------------------

    def _allocate(self) -> None:
        """Preallocate the result rows (pages are only touched as rows are written)."""
        decimation = self.system.decimation
        rows = self.planned_steps // decimation + 2
        real = [s.index for s in self._slots if s.store == "real"]
        discrete = [s.index for s in self._slots if s.store == "discrete"]
        self._real_index = np.array(real, dtype=np.intp)
        self._discrete_index = np.array(discrete, dtype=np.intp)
        self._time = np.empty(rows)
        self._real_rows = np.empty((rows, len(real)))
        self._discrete_rows = np.empty((rows, len(discrete)), dtype=np.int32)
        self._last_real = np.empty(len(real))
        self._last_discrete = np.empty(len(discrete), dtype=np.int32)
        self._finite = np.empty(len(self._stores.real), dtype=bool)
        # the default records every output in store order: whole-store row copies
        self._record_all = self._slots == self._stores.slots

    def _record(self, step: int) -> None:
        row = self._rows
        self._time[row] = self._times[step]
        if self._record_all:
            self._real_rows[row] = self._stores.real
            if self._stores.discrete.size:
                self._discrete_rows[row] = self._stores.discrete
        else:
            np.take(self._stores.real, self._real_index, out=self._real_rows[row], mode="clip")
            np.take(self._stores.discrete, self._discrete_index, out=self._discrete_rows[row],
                    mode="clip")
        self._rows = row + 1
        self._recorded_step = step

    def _snapshot(self, step: int) -> None:
        """Keep the last good step's values (used when decimation skipped it)."""
        np.take(self._stores.real, self._real_index, out=self._last_real, mode="clip")
        np.take(self._stores.discrete, self._discrete_index, out=self._last_discrete,
                mode="clip")
        self._snapshot_step = step

    def _record_snapshot(self) -> None:
        if self._snapshot_step > self._recorded_step:
            row = self._rows
            self._time[row] = self._times[self._snapshot_step]
            self._real_rows[row] = self._last_real
            self._discrete_rows[row] = self._last_discrete
            self._rows = row + 1

    def results(self) -> Results:
        """The recorded rows so far (copies)."""
        columns = np.empty((self._rows, len(self._slots)))
        real_columns = [i for i, s in enumerate(self._slots) if s.store == "real"]
        discrete_columns = [i for i, s in enumerate(self._slots) if s.store == "discrete"]
        columns[:, real_columns] = self._real_rows[:self._rows]
        columns[:, discrete_columns] = self._discrete_rows[:self._rows]
        return Results(tuple(f"{s.component}.{s.variable.name}" for s in self._slots),
                       tuple(s.variable.type for s in self._slots),
                       self._time[:self._rows].copy(), columns)

    # -- phases ------------------------------------------------------------------------------

    def _instantiate(self) -> None:
        system = self.system
        for component in system.components:
            self._current = component.name
            adapter = open_slave(component.package, component.name)
            port = ComponentPort(component, adapter, self._stores, system.links)
            self._ports[component.name] = port
            adapter.instantiate()
            adapter.setup_experiment(system.start_time, float(self._times[-1]))
            port.prepare()
        by_component: dict[str, dict[str, tuple[list, list]]] = {}
        for start in system.start_values:
            references, values = by_component.setdefault(start.component, {}).setdefault(
                start.variable.type if start.variable.type != "Enumeration" else "Integer",
                ([], []))
            references.append(start.variable.reference)
            values.append(start.value)
        for name, groups in by_component.items():
            self._current = name
            for value_type, (references, values) in groups.items():
                self._ports[name].adapter.set_values(value_type, references, values)

    def _initialize(self) -> None:
        order = [self._ports[n] for n in self.system.execution_order]
        for port in order:
            self._current = port.name
            port.adapter.enter_initialization_mode()
        for port in order:
            self._current = port.name
            port.get_outputs()
        stores = self._stores
        for _ in range(MAX_INITIALIZATION_SWEEPS):
            previous = (stores.real.copy(), stores.discrete.copy())
            for port in order:
                self._current = port.name
                port.set_inputs()
                port.get_outputs()
            changing = self._changed_since(*previous)
            if not changing:
                break
        else:
            raise SimulationError(f"initialization did not settle in "
                                  f"{MAX_INITIALIZATION_SWEEPS} sweeps (still changing: "
                                  f"{', '.join(changing[:5])})", self.system.start_time)
        for port in order:
            self._current = port.name
            port.adapter.exit_initialization_mode()
        for port in order:
            self._current = port.name
            port.get_outputs()
        self._current = None
        for name in self.system.propagation.everything:
            self._current = name
            self._ports[name].exchange()
        self._check_finite(self.system.start_time)

    def _changed_since(self, real: np.ndarray, discrete: np.ndarray) -> list[str]:
        """Outputs whose bits differ from the given copies of the stores."""
        changed = {"real": set(np.flatnonzero(real.view(np.uint64)
                                              != self._stores.real.view(np.uint64))),
                   "discrete": set(np.flatnonzero(discrete != self._stores.discrete))}
        return [f"{s.component}.{s.variable.name}" for s in self._stores.slots
                if s.index in changed[s.store]]

    def _check_finite(self, time: float) -> None:
        real = self._stores.real
        if np.isfinite(real, out=self._finite).all():
            return
        index = int(np.flatnonzero(~self._finite)[0])
        slot = next(s for s in self._stores.slots if s.store == "real" and s.index == index)
        raise SimulationError(f"output {slot.variable.name} is {float(real[index])!r}", time,
                              slot.component)

    # -- the run -----------------------------------------------------------------------------

    def run(self, progress: Callable[[int], None] | None = None,
            stop: threading.Event | None = None,
            started: Callable[[], None] | None = None) -> RunOutcome:
        """Instantiate, initialize (``started()`` is called once every component accepted its
        set-up) and step to the stop time; never raises for FMU trouble. Call it once per
        Master."""
        status, message = "completed", ""
        try:
            try:
                self._instantiate()
                self._initialize()
            except FMICallException as exc:
                return self.outcome("rejected", self._rejection() or self._call_rejection(exc))
            except Exception:
                rejection = self._rejection()
                if rejection is None:
                    raise
                return self.outcome("rejected", rejection)
            rejection = self._rejection()
            if rejection is not None:
                return self.outcome("rejected", rejection)
            if started is not None:
                started()
            self._record(0)
            done = self._loop(progress, stop)
            if self._stopped:
                name = ".".join(self.system.stop_when)
                outcome = self.outcome("completed", f"stopped by {name} at t = "
                                       f"{self._t(done)!r} s")
                outcome.stopped_by = name
                return outcome
            if done < self.planned_steps:
                status, message = "interrupted", f"interrupted at t = {self._t(done)!r} s"
        except FMICallException as exc:
            status, message = "failed", self._call_failure(exc)
        except SimulationError as exc:
            status, message = "failed", str(exc)
        except Exception as exc:  # a crash in an FMU's Python or in the master itself
            status, message = "failed", str(SimulationError(
                f"{type(exc).__name__}: {exc}", self._t(self._step), self._current))
        return self.outcome(status, message)

    def _rejection(self) -> str | None:
        """The first component's first logged error, as the rejection of its set-up (None if
        no component logged an error)."""
        for name, port in self._ports.items():
            if port.adapter.errors:
                return f"component '{name}' rejected its set-up: {port.adapter.errors[0]}"
        return None

    def outcome(self, status: str, message: str) -> RunOutcome:
        """The outcome with the rows recorded so far (after a failure or an interruption the
        last good step is added if decimation skipped it)."""
        if status != "completed":
            self._record_snapshot()
        completed = max(self._recorded_step, self._snapshot_step)
        return RunOutcome(status, message, max(completed, 0), self.planned_steps,
                          self.results())

    def _t(self, step: int) -> float:
        return float(self._times[step])

    def _call_cause(self, exc: FMICallException) -> str:
        """``fmi2X returned error: <last log messages>``; the failure is recorded."""
        label = STATUS_LABELS[exc.status] if 0 <= exc.status < len(STATUS_LABELS) else exc.status
        cause = f"{exc.function} returned {label}"
        port = self._ports.get(self._current) if self._current else None
        if port is not None:
            port.adapter.record_failure(exc.status)
            log = port.adapter.last_messages()
            if log:
                cause += f": {log}"
        return cause

    def _call_failure(self, exc: FMICallException) -> str:
        return str(SimulationError(self._call_cause(exc), self._t(self._step), self._current))

    def _call_rejection(self, exc: FMICallException) -> str:
        return f"component '{self._current}' rejected its set-up: {self._call_cause(exc)}"

    def _loop(self, progress: Callable[[int], None] | None,
              stop: threading.Event | None) -> int:
        """Steps until the stop time or a stop request; returns the steps completed."""
        system = self.system
        times, sizes, steps = self._times.tolist(), self._step_sizes.tolist(), self.planned_steps
        decimation = system.decimation
        ports = self._ports
        order = [ports[n] for n in system.execution_order]
        before = [tuple(ports[m] for m in system.propagation.before[p.name]) for p in order]
        gauss_seidel = list(zip(order, before, strict=True))
        refresh = tuple(ports[n] for n in system.propagation.everything)
        jacobi = system.algorithm == "jacobi"
        keep_snapshot = decimation > 1
        report_every = max(1, min(1000, steps // 200))
        condition = self._stop_slot
        if condition is not None:
            flag, flag_index = self._stores.array(condition.store), condition.index
        for k in range(steps):
            self._step = k
            t, h = times[k], sizes[k]
            if jacobi:
                for port in order:
                    self._current = port.name
                    port.set_inputs()
                for port in order:
                    self._current = port.name
                    port.step(t, h)
                for port in order:
                    self._current = port.name
                    port.get_outputs()
            else:
                for port, upstream in gauss_seidel:
                    for feeder in upstream:
                        self._current = feeder.name
                        feeder.exchange()
                    self._current = port.name
                    port.set_inputs()
                    port.step(t, h)
                    port.get_outputs()
            for port in refresh:
                self._current = port.name
                port.exchange()
            self._current = None
            done = k + 1
            self._check_finite(times[done])
            if condition is not None and flag[flag_index] != 0:
                self._stopped = True
                self._record(done)
                return done
            if done % decimation == 0 or done == steps:
                self._record(done)
            elif keep_snapshot:
                self._snapshot(done)
            if progress is not None and done % report_every == 0:
                progress(done)
            if stop is not None and stop.is_set():
                return done
        return steps
