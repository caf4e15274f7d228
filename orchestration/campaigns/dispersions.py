"""Dispersion files: which ``component.variable`` values a campaign draws, and from what.

A dispersion file is TOML, one table per dispersed variable, named ``component.variable``
(``[vehicle.k_Cm]`` or ``["vehicle.k_Cm"]``), with a ``distribution`` and its numbers:

- ``normal``: ``mean``, ``std`` (>= 0), optional ``low`` and/or ``high`` (a normal truncated to
  them, drawn by inverting its CDF between them);
- ``uniform``: ``low`` < ``high``;
- ``choice``: ``values``, a non-empty list drawn with equal probability (integers for an
  Integer variable, true/false for a Boolean one).

An optional top-level ``description`` string says what the file is for. Every problem is a
one-line :class:`~orchestration.errors.ScenarioError` naming the file and the table.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.special import ndtr, ndtri

from orchestration.errors import ScenarioError

Number = float | int | bool


@dataclass(frozen=True)
class Normal:
    """A normal distribution, truncated to ``[low, high]`` where given."""

    mean: float
    std: float
    low: float | None = None
    high: float | None = None

    def draw(self, rng: np.random.Generator) -> float:
        """One value: the inverse CDF of one uniform draw between the truncation bounds."""
        if self.std == 0.0:
            return self.mean
        lower = 0.0 if self.low is None else float(ndtr((self.low - self.mean) / self.std))
        upper = 1.0 if self.high is None else float(ndtr((self.high - self.mean) / self.std))
        value = self.mean + self.std * float(ndtri(lower + (upper - lower) * rng.random()))
        return float(np.clip(value, -math.inf if self.low is None else self.low,
                             math.inf if self.high is None else self.high))

    def support(self) -> tuple[float, float]:
        return (-math.inf if self.low is None else self.low,
                math.inf if self.high is None else self.high)


@dataclass(frozen=True)
class Uniform:
    """A uniform distribution on ``[low, high)``."""

    low: float
    high: float

    def draw(self, rng: np.random.Generator) -> float:
        return self.low + (self.high - self.low) * rng.random()

    def support(self) -> tuple[float, float]:
        return self.low, self.high


@dataclass(frozen=True)
class Choice:
    """One of ``values``, each with the same probability."""

    values: tuple[Number, ...]

    def draw(self, rng: np.random.Generator) -> Number:
        return self.values[int(rng.integers(len(self.values)))]

    def support(self) -> tuple[float, float]:
        return min(self.values), max(self.values)


Distribution = Normal | Uniform | Choice

_KEYS = {"normal": ({"mean", "std"}, {"low", "high"}), "uniform": ({"low", "high"}, set()),
         "choice": ({"values"}, set())}


@dataclass(frozen=True)
class Dispersions:
    """A dispersion file read: the distributions by ``component.variable``, in file order."""

    path: Path
    description: str
    variables: Mapping[str, Distribution]
    text: str
    """The file's content (kept in the campaign's manifest)."""


def _number(value: object, where: str, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(f"{where}: '{key}' must be a finite number, not {value!r}")
    return float(value)


def _distribution(table: Mapping[str, object], where: str) -> Distribution:
    kind = table.get("distribution")
    if kind not in _KEYS:
        raise ScenarioError(f"{where}: distribution {kind!r} is not one of "
                            f"{', '.join(_KEYS)}")
    required, optional = _KEYS[kind]
    given = set(table) - {"distribution"}
    missing, unknown = required - given, given - required - optional
    if missing:
        raise ScenarioError(f"{where}: a {kind} distribution needs {', '.join(sorted(missing))}")
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {', '.join(sorted(unknown))} for a "
                            f"{kind} distribution")
    if kind == "choice":
        values = table["values"]
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{where}: 'values' must be a non-empty list")
        for value in values:
            if not isinstance(value, bool | int | float) or (
                    isinstance(value, float) and not math.isfinite(value)):
                raise ScenarioError(f"{where}: choice value {value!r} is not a finite number "
                                    "or a Boolean")
        return Choice(tuple(values))
    numbers = {key: _number(table[key], where, key) for key in given}
    if kind == "uniform":
        if not numbers["low"] < numbers["high"]:
            raise ScenarioError(f"{where}: uniform needs low < high")
        return Uniform(numbers["low"], numbers["high"])
    if numbers["std"] < 0:
        raise ScenarioError(f"{where}: std must not be negative")
    low, high = numbers.get("low"), numbers.get("high")
    if low is not None and high is not None and not low < high:
        raise ScenarioError(f"{where}: normal truncation needs low < high")
    return Normal(numbers["mean"], numbers["std"], low, high)


def _tables(node: Mapping[str, object], prefix: str, path: Path):
    """(name, table) for every table holding a ``distribution``, dotted names joined."""
    for key, value in node.items():
        name = f"{prefix}{key}"
        if not isinstance(value, dict):
            raise ScenarioError(f"{path}: [{name}] is not a table (expected "
                                "[component.variable] with a distribution)")
        if "distribution" in value:
            yield name, value
        else:
            yield from _tables(value, name + ".", path)


def load_dispersions(path: Path) -> Dispersions:
    """Read and check a dispersion file (the module docstring's format)."""
    try:
        text = path.read_text(encoding="utf-8")
        document = tomllib.loads(text)
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read the dispersion file: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{path}: not valid TOML: {exc}") from None
    description = document.pop("description", "")
    if not isinstance(description, str):
        raise ScenarioError(f"{path}: 'description' must be a string")
    variables: dict[str, Distribution] = {}
    for name, table in _tables(document, "", path):
        if "." not in name:
            raise ScenarioError(f"{path}: [{name}]: expected a component.variable name")
        if name in variables:
            raise ScenarioError(f"{path}: [{name}] is given twice")
        variables[name] = _distribution(table, f"{path}: [{name}]")
    if not variables:
        raise ScenarioError(f"{path}: no dispersed variable (expected [component.variable] "
                            "tables with a distribution)")
    return Dispersions(path, description, variables, text)
