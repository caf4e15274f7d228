"""The application hooks of the command lines (run.py, the engine runners), found as entry points.

The master knows no application. A project that installs FMUs and scenarios of its own plugs in
through two entry-point groups of its ``pyproject.toml`` (the packaging convention for plug-ins,
read with :func:`importlib.metadata.entry_points`):

- ``orchestration.hooks``: ``hook(scenario: Path) -> Path``, called before a scenario is read
  (``--no-build`` skips it); it may build FMUs and pack the archive, and returns the path to run
  (a path it does not manage, unchanged). A :class:`~orchestration.errors.ScenarioError` from it
  is bad input (exit 2); any other exception fails the command (exit 1, one line);
- ``orchestration.postprocess``: ``hook(result_dir: Path, results: Results, summary: dict) ->
  dict | None``, called after ``results.csv`` is written when at least one row was recorded; the
  dict it returns is merged into ``summary.json``. An exception is reported (exit 1), the results
  stay.

Hooks of a group run in the order of their entry-point names; prepare hooks are chained (each
gets the path the previous returned). This project's own hooks are in ``docs/orchestration.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path

from orchestration.errors import PrepareFailure, ScenarioError
from orchestration.results import Results

PREPARE = "orchestration.prepare"
"""Entry-point group of the prepare hooks."""

POSTPROCESS = "orchestration.postprocess"
"""Entry-point group of the post-processing hooks."""


@dataclass(frozen=True)
class Hook:
    """One installed hook: its entry-point name, its target (``module:function``) and itself."""

    name: str
    target: str
    function: Callable[..., object]


def installed_hooks(group: str) -> list[Hook]:
    """The hooks registered under ``group``, sorted by name (loaded: an import error inside an
    installed hook propagates, it is a broken installation, not a missing hook)."""
    found = sorted(entry_points(group=group), key=lambda point: point.name)
    return [Hook(point.name, point.value, point.load()) for point in found]


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def prepare(scenario: Path, hooks: list[Hook] | None = None) -> Path:
    """The scenario path to run: ``scenario`` passed through every prepare hook in turn.

    Raises :class:`ScenarioError` (bad input) as a hook raises it, and :class:`PrepareFailure`
    with a one-line message naming the hook for any other failure.
    """
    path = scenario
    for hook in installed_hooks(PREPARE) if hooks is None else hooks:
        try:
            path = Path(hook.function(path))
        except ScenarioError:
            raise
        except Exception as exc:  # a failed build is not bad input, and gets no traceback
            raise PrepareFailure(f"prepare hook {hook.name} ({hook.target}) failed: "
                                 f"{_one_line(exc)}") from None
    return path


def post_process(out_dir: Path, results: Results, summary: dict,
                 hooks: list[Hook] | None = None) -> str | None:
    """Run the post-processing hooks (none for a run without rows); each returned dict is
    merged into ``summary``. Returns the first failure as one line, None when all succeeded."""
    if not len(results.time):
        return None
    for hook in installed_hooks(POSTPROCESS) if hooks is None else hooks:
        try:
            added = hook.function(out_dir, results, summary)
        except Exception as exc:
            return f"post-processing hook {hook.name} ({hook.target}) failed: {_one_line(exc)}"
        if isinstance(added, Mapping):
            summary.update(added)
    return None
