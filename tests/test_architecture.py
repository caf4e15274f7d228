"""The import graph of every package: layers, no cycles, no hidden ties.

The packages stand in layers (``docs/contract.md``, "Layout"): ``hvfmu`` (physics and control,
no FMI) at the bottom; ``fmus`` (the FMUs over hvfmu) above it; ``orchestration`` (the generic
SSP/FMI master) beside them, knowing neither; ``reentry`` (the application) on top of all
three; ``benchmarks`` over the packages. A package imports only its own modules and those of the
layers it stands on (:data:`MAY_IMPORT`), no module imports itself through a chain (a cycle),
and code says which module it needs in an import statement at the top: a function-level import
is for an optional dependency only (:data:`OPTIONAL`) and says why in a comment.
"""

from __future__ import annotations

import ast
import os
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

MAY_IMPORT = {
    "hvfmu": {"hvfmu"},
    "fmus": {"fmus", "hvfmu"},
    "orchestration": {"orchestration"},
    "reentry": {"reentry", "fmus", "hvfmu", "orchestration"},
    "benchmarks": {"fmus", "hvfmu", "orchestration", "reentry"},
}
"""Package -> the project packages its modules may import."""

PROJECT = {"hvfmu", "fmus", "orchestration", "reentry", "tests", "benchmarks"}

OPTIONAL = {"libcosimpy", "ecospy", "OMSimulator"}
"""Optional dependencies (the ``interop`` extra; OMSimulator, built from source): imported where
used, so the master runs without them."""

DEFERRED = {
    "benchmarks/bench_cosim.py": "each flight's child process times its own imports",
    "orchestration/results.py": "scipy.io serves only --mat and costs 0.4 s of every start",
    "hvfmu/guidance/solve.py": "matplotlib only for the command line's plot (0.5 s of every "
                               "import of the solver otherwise)",
    "hvfmu/aero/database.py": "scipy.interpolate only to fit the splines (0.4-0.6 s of every "
                              "start of an FMU that runs its compiled functions otherwise)",
}
"""Files whose function-level imports of required packages are known, with the reason (each
also says it in a comment at the import)."""

KNOWN_CYCLES: set[frozenset[str]] = set()
"""Cycles left in place (none)."""


@dataclass(frozen=True)
class Import:
    """One import statement: the importing module, the imported module, where, and whether it
    sits inside a function."""

    module: str
    target: str
    line: int
    in_function: bool


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _sources(package: str) -> list[Path]:
    return sorted(p for p in (REPO / package).rglob("*.py") if "__pycache__" not in p.parts)


def _imports(path: Path) -> list[Import]:
    """Every import of ``path``, relative ones resolved, ``from a import b`` as ``a.b`` when
    ``a/b.py`` exists."""
    module = _module_name(path)
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    functions = [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)]
    nested = {id(sub) for f in functions for sub in ast.walk(f)}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                base = ".".join([*parts[: len(parts) - node.level + 1], *filter(None, [base])])
            targets = [base]
            for alias in node.names:
                candidate = REPO.joinpath(*f"{base}.{alias.name}".split("."))
                if candidate.with_suffix(".py").is_file() or (candidate / "__init__.py").is_file():
                    targets.append(f"{base}.{alias.name}")
        else:
            continue
        found += [Import(module, t, node.lineno, id(node) in nested) for t in targets]
    return found


def _graph() -> dict[str, list[Import]]:
    return {_module_name(p): _imports(p) for package in MAY_IMPORT for p in _sources(package)}


@pytest.mark.parametrize("package", sorted(MAY_IMPORT))
def test_a_package_imports_only_the_layers_below_it(package):
    upward = [f"{i.module}:{i.line} imports {i.target}"
              for p in _sources(package) for i in _imports(p)
              if i.target.split(".")[0] in PROJECT - MAY_IMPORT[package]]
    assert upward == []


def test_the_master_names_no_application_package_even_in_a_string():
    """No import by name either (importlib, entry-point targets): only the file formats' own
    names (the ``org.hvfmu.master`` annotation) may mention the project."""
    pattern = re.compile(r"\b(hvfmu|fmus|reentry)\.[a-z_]+")
    hits = []
    for path in _sources("orchestration"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                for match in pattern.finditer(node.value):
                    if match.group(0) != "hvfmu.master":
                        hits.append(f"{path.relative_to(REPO)}:{node.lineno}: {match.group(0)}")
    assert hits == []


def test_the_import_graph_has_no_cycles():
    graph = _graph()
    edges = {m: {i.target for i in imports if i.target in graph and i.target != m}
             for m, imports in graph.items()}
    cycles, state = [], {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = "open"
        for nxt in sorted(edges[node]):
            if state.get(nxt) == "open":
                cycle = path[path.index(nxt):]
                if frozenset(cycle) not in KNOWN_CYCLES:
                    cycles.append(" -> ".join([*cycle, nxt]))
            elif nxt not in state:
                visit(nxt, [*path, nxt])
        state[node] = "done"

    for module in sorted(edges):
        if module not in state:
            visit(module, [module])
    assert cycles == []


def _explained(lines: list[str], line: int) -> bool:
    """Whether the import at ``line`` (1-based), or the comment line above its block of
    imports, says why."""
    first = line - 1
    while first > 0 and lines[first - 1].strip().startswith(("from ", "import ")):
        first -= 1
    return "#" in lines[line - 1] or (first > 0 and lines[first - 1].strip().startswith("#"))


def test_function_level_imports_are_optional_dependencies_with_a_reason():
    offenders = []
    for package in MAY_IMPORT:
        for path in _sources(package):
            relative = path.relative_to(REPO).as_posix()
            lines = path.read_text(encoding="utf-8").splitlines()
            for i in _imports(path):
                if not i.in_function or relative in DEFERRED:
                    continue
                if i.target.split(".")[0] not in OPTIONAL or not _explained(lines, i.line):
                    offenders.append(f"{relative}:{i.line} imports {i.target} in a function")
    assert offenders == []


def test_no_code_edits_sys_path():
    pattern = re.compile(r"sys\.path\s*(\[[^\]]*\]\s*)?(=|\.insert|\.append|\.extend|\+=)")
    edits = [f"{p.relative_to(REPO)}" for package in MAY_IMPORT for p in _sources(package)
             if pattern.search(p.read_text(encoding="utf-8"))]
    assert edits == []


def test_the_known_exceptions_still_exist():
    """An exception that was fixed leaves the lists (so they only shrink)."""
    graph = _graph()
    for cycle in KNOWN_CYCLES:
        a, b = sorted(cycle)
        assert {i.target for i in graph[a]} >= {b} and {i.target for i in graph[b]} >= {a}
    for relative in DEFERRED:
        assert any(i.in_function for i in _imports(REPO / relative)), relative


def _tracked_text_files() -> list[Path]:
    """The repository's source and text files (environments, caches, builds and results left
    out)."""
    suffixes, skipped = {".py", ".md", ".toml", ".c", ".txt"}, {".venv", ".git", "results"}
    found = []
    for folder, subfolders, names in os.walk(REPO):
        subfolders[:] = [d for d in subfolders if d not in skipped and not d.startswith(".")
                         and d not in {"__pycache__", "dist"}]
        found += [Path(folder) / n for n in names if Path(n).suffix in suffixes]
    return sorted(found)


def test_the_repository_cites_its_own_docs_only():
    """The contract lives in docs/: every ``docs/<name>.md`` cited exists, and no file cites
    the team's design notes, which are not part of the repository."""
    cited, outside = set(), []
    for path in _tracked_text_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        cited |= set(re.findall(r"\bdocs/([a-z_0-9]+\.md)", text))
        relative = path.relative_to(REPO).as_posix()
        if "design" + ".md" in text:
            outside.append(relative)
    assert outside == []
    assert sorted(name for name in cited if not (REPO / "docs" / name).is_file()) == []
