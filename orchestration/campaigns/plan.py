"""A campaign's plan: every run's sampled values and noise seeds, drawn up front, and its flights.

Run ``i`` (0-based) draws from its own ``numpy.random.SeedSequence(seed, spawn_key=(i,))``,
the i-th child ``SeedSequence(seed).spawn`` would give: its first child generates the dispersed
values (in the dispersion file's order), its second the run's noise seeds (one per noise-seed
variable the application names). A run's values therefore depend on the seed and its index
only, not on the number of runs, the number of workers or the order they fly in; a campaign
extended with ``--resume --runs`` keeps the runs it has. With several variants (``--laws``)
every variant flies every run's values (a paired comparison).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from orchestration.campaigns.dispersions import Choice, Dispersions
from orchestration.errors import ScenarioError
from orchestration.system import CoupledSystem, with_sets


@dataclass(frozen=True)
class Flight:
    """One flight: run index, variant label and the ``--set`` list that makes it (the variant's
    values, then the run's sampled values and noise seeds)."""

    run: int
    variant: str
    sets: tuple[str, ...]

    @property
    def key(self) -> str:
        return f"{self.run:06d}:{self.variant}"


def _as_text(value: object, kind: str) -> str:
    """A sampled value as ``--set`` reads it for a variable of FMI type ``kind``."""
    if kind == "Boolean":
        return "true" if value else "false"
    if kind in ("Integer", "Enumeration"):
        return str(int(value))
    return repr(float(value))


def check_against(dispersions: Dispersions, seeds: Sequence[str],
                  system: CoupledSystem) -> dict[str, str]:
    """The FMI type of every dispersed and seed variable; ScenarioError (one line) for a name
    the system lacks or a distribution its type cannot take."""
    components = {c.name: c for c in system.components}
    types: dict[str, str] = {}
    for name in (*dispersions.variables, *seeds):
        where = f"{dispersions.path}: [{name}]" if name in dispersions.variables else \
            f"noise seed {name}"
        component = max((c for c in components if name.startswith(c + ".")), key=len,
                        default=None)
        variable = None if component is None else \
            components[component].variables.get(name[len(component) + 1:])
        if variable is None:
            raise ScenarioError(f"{where}: the scenario has no variable {name}")
        kind = variable.type
        distribution = dispersions.variables.get(name)
        if kind in ("Integer", "Enumeration", "Boolean") and distribution is not None:
            if not isinstance(distribution, Choice):
                raise ScenarioError(f"{where}: {name} is {kind}: only a choice distribution "
                                    "fits it")
            wanted = bool if kind == "Boolean" else int
            wrong = [v for v in distribution.values
                     if not isinstance(v, wanted) or (wanted is int and isinstance(v, bool))]
            if wrong:
                raise ScenarioError(f"{where}: {name} is {kind}: {wrong[0]!r} is not a "
                                    f"{'Boolean' if kind == 'Boolean' else 'integer'}")
        elif kind not in ("Real", "Integer", "Enumeration", "Boolean"):
            raise ScenarioError(f"{where}: {name} is {kind}: it cannot be dispersed")
        types[name] = kind
    return types


@dataclass(frozen=True)
class Plan:
    """Every run's values: ``values[name][i]`` is run i's value of ``component.variable``
    (dispersed variables, then noise seeds); ``texts[i]`` its ``--set`` list."""

    runs: int
    seed: int
    values: Mapping[str, list]
    texts: tuple[tuple[str, ...], ...]

    def flights(self, variants: Mapping[str, Sequence[str]]) -> list[Flight]:
        """Every (run, variant) flight, run by run, variants in the given order."""
        return [Flight(i, label, (*sets, *self.texts[i]))
                for i in range(self.runs) for label, sets in variants.items()]


def draw(dispersions: Dispersions, seeds: Sequence[str], types: Mapping[str, str], runs: int,
         seed: int) -> Plan:
    """The values of runs 0 .. runs - 1 (the module docstring's streams)."""
    values: dict[str, list] = {name: [] for name in (*dispersions.variables, *seeds)}
    texts = []
    for i in range(runs):
        sampling, noise = np.random.SeedSequence(seed, spawn_key=(i,)).spawn(2)
        rng = np.random.default_rng(sampling)
        row = {name: d.draw(rng) for name, d in dispersions.variables.items()}
        # 31 bits: an FMI Integer is 32-bit signed
        row |= {name: int(s) >> 1 for name, s in
                zip(seeds, noise.generate_state(len(seeds), dtype=np.uint32), strict=True)}
        for name, value in row.items():
            values[name].append(value)
        texts.append(tuple(f"{name}={_as_text(value, types[name])}" for name, value in row.items()))
    return Plan(runs, seed, values, tuple(texts))


def check_values(plan: Plan, system: CoupledSystem) -> None:
    """Every run's values as the master checks ``--set`` (declared ranges): ScenarioError
    naming the first run and value that would be rejected."""
    for i, sets in enumerate(plan.texts):
        try:
            with_sets(system, sets)
        except ScenarioError as exc:
            raise ScenarioError(f"run {i}: {exc}") from None
