"""The prepare hook shared by the command lines (run.py, compare.py, the engine runners).

Before a scenario is read, a domain package may bring it up to date: if a module
``fmus.build`` with ``ensure_built(scenario) -> path`` is importable, it is called (this
project's builds the FMUs and packs the archive), otherwise the path is used as given. The
master itself knows nothing of that package.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType

from orchestration.errors import ScenarioError

HOOK = "fmus.build"
"""The module whose ``ensure_built`` prepares a scenario, when importable."""


class PrepareFailure(Exception):
    """The prepare hook failed for a reason other than bad input (exit 1)."""


def optional_module(name: str) -> ModuleType | None:
    """Import ``name`` if it exists; errors inside an existing module propagate."""
    parts = name.split(".")
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name in {".".join(parts[:i]) for i in range(1, len(parts) + 1)}:
            return None
        raise


def prepare(scenario: Path) -> Path:
    """The scenario path to run: what the hook returns, or ``scenario`` when there is none.

    Raises :class:`ScenarioError` (bad input) as the hook raises it, and :class:`PrepareFailure`
    with a one-line message for any other failure of the hook.
    """
    build = optional_module(HOOK)
    if build is None or not hasattr(build, "ensure_built"):
        return scenario
    try:
        return Path(build.ensure_built(scenario))
    except ScenarioError:
        raise
    except Exception as exc:  # a failed build is not bad input, and gets no traceback
        raise PrepareFailure(f"prepare hook {HOOK}.ensure_built failed: "
                             f"{type(exc).__name__}: {' '.join(str(exc).split())}") from None
