"""Session fixtures of the engine interoperability tests: the fault scenario's archive with
freshly built FMUs and the probe scenario's archive, in a temporary folder (the runs pass
``--no-build``, leaving the repository's own build alone). Nothing here loads an FMU: every
run is a subprocess."""

from __future__ import annotations

from pathlib import Path

import pytest

from fmus.build import build
from orchestration.archive import pack_scenario
from tests.interop.interop_support import REPO, build_probe_archive


@pytest.fixture(scope="session")
def fault_archive(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ssp/fault packed with freshly built FMUs."""
    folder = tmp_path_factory.mktemp("fault")
    fmus = build(folder / "fmus", log=lambda _line: None)
    extra = {f"resources/{name}.fmu": path for name, path in fmus.items()}
    return pack_scenario(REPO / "ssp" / "fault", folder / "fault.ssp", extra)


@pytest.fixture(scope="session")
def probe_archive(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The probe scenario with a freshly built probe FMU."""
    return build_probe_archive(tmp_path_factory.mktemp("probe"))
