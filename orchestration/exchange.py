"""The data plumbing of the master: value stores and each component's prepared calls.

All outputs of all components live in two numpy stores: ``real`` (float64, FMI Real) and
``discrete`` (int32, FMI Integer and Boolean). Each component's output buffers are slices of
the stores, shared with the ctypes arrays fmpy passes to ``fmi2Get*``: reading outputs writes
straight into the store. Connected inputs have their own buffers, filled by ``numpy.take``
from the store (then ``factor * value + offset`` where a connection converts units or has an
``ssc:LinearTransformation``) and sent with ``fmi2Set*``; inputs that are a run of the store in
order, unconverted (the fins a component passes on), are sent from the store itself.
Everything is prepared once; a cycle builds no Python containers. Unconnected inputs are never
written: they keep their start values.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from orchestration.fmi import STORE_DTYPE, SlaveAdapter
from orchestration.system import Component, Link, Variable

_STORE_OF = {"Real": "real", "Integer": "discrete", "Boolean": "discrete"}


@dataclass(frozen=True)
class OutputSlot:
    """Where one recorded output lives: store name and index."""

    component: str
    variable: Variable
    store: str
    index: int


class ValueStores:
    """The outputs of all components, laid out component by component."""

    def __init__(self, components: Sequence[Component]) -> None:
        self.slots: list[OutputSlot] = []
        self._ranges: dict[tuple[str, str], tuple[int, int]] = {}
        counts = {"real": 0, "discrete": 0}
        for component in components:
            for value_type in ("Real", "Integer", "Boolean"):
                store = _STORE_OF[value_type]
                first = counts[store]
                for variable in component.outputs:
                    if variable.type == value_type:
                        self.slots.append(OutputSlot(component.name, variable, store,
                                                     counts[store]))
                        counts[store] += 1
                self._ranges[(component.name, value_type)] = (first, counts[store])
        self.real = np.zeros(counts["real"], dtype=np.float64)
        self.discrete = np.zeros(counts["discrete"], dtype=np.int32)
        self._index = {(s.component, s.variable.name): s for s in self.slots}

    def array(self, store: str) -> np.ndarray:
        return self.real if store == "real" else self.discrete

    def output_range(self, component: str, value_type: str) -> tuple[int, int]:
        return self._ranges[(component, value_type)]

    def slot(self, component: str, variable: str) -> OutputSlot:
        return self._index[(component, variable)]


class ComponentPort:
    """One component's prepared exchange calls: ``set_inputs``, ``step``, ``get_outputs``."""

    def __init__(self, component: Component, adapter: SlaveAdapter, stores: ValueStores,
                 links: Sequence[Link]) -> None:
        self.name = component.name
        self.adapter = adapter
        self._component = component
        self._stores = stores
        self._links = [k for k in links if k.target == component.name]
        self.set_calls: tuple[Callable[[], object], ...] = ()
        self.get_calls: tuple[Callable[[], object], ...] = ()
        self.step: Callable[[float, float], object] = lambda _t, _h: None

    def prepare(self) -> None:
        """Bind the value-reference and value arrays (after the FMU is instantiated)."""
        getters = []
        for value_type in ("Real", "Integer", "Boolean"):
            first, last = self._stores.output_range(self.name, value_type)
            if last > first:
                store = self._stores.array(_STORE_OF[value_type])
                references = [v.reference for v in self._component.outputs
                              if v.type == value_type]
                getters.append(self.adapter.reader(value_type, references, store[first:last]))
        setters = []
        for value_type in ("Real", "Integer", "Boolean"):
            links = [k for k in self._links if k.target_variable.type == value_type]
            if not links:
                continue
            store_name = _STORE_OF[value_type]
            store = self._stores.array(store_name)
            sources = np.array([self._stores.slot(k.source, k.source_variable.name).index
                                for k in links], dtype=np.intp)
            factors = np.array([k.factor for k in links])
            offsets = np.array([k.offset for k in links])
            run = np.arange(sources[0], sources[0] + len(sources))
            if (np.array_equal(sources, run) and np.all(factors == 1.0)
                    and np.all(offsets == 0.0)):
                # a run of the store, in order and unconverted: sent straight from the store
                buffer = store[sources[0]:sources[0] + len(sources)]
            else:
                buffer = np.zeros(len(links), dtype=STORE_DTYPE[value_type])
                setters.append(functools.partial(np.take, store, sources, out=buffer,
                                                 mode="clip"))
                if np.any(factors != 1.0):
                    setters.append(functools.partial(np.multiply, buffer, factors, out=buffer))
                if np.any(offsets != 0.0):
                    setters.append(functools.partial(np.add, buffer, offsets, out=buffer))
            setters.append(self.adapter.writer(
                value_type, [k.target_variable.reference for k in links], buffer))
        self.set_calls = tuple(setters)
        self.get_calls = tuple(getters)
        self.step = self.adapter.stepper()

    def set_inputs(self) -> None:
        for call in self.set_calls:
            call()

    def get_outputs(self) -> None:
        for call in self.get_calls:
            call()

    def exchange(self) -> None:
        """Refresh direct-feedthrough outputs: send the latest inputs, read the outputs."""
        for call in self.set_calls:
            call()
        for call in self.get_calls:
            call()
