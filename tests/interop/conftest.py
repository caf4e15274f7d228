"""Session fixtures of the engine interoperability tests: the fault scenario's archives (FMI 2.0
actuator, FMI 3.0 actuator) with freshly built FMUs and the probe scenario's archive, in a
temporary folder (the runs pass ``--no-build``, leaving the repository's own build alone).
Nothing here loads an FMU: every run is a subprocess."""

from __future__ import annotations

from pathlib import Path

import pytest

from fmus.build import build
from orchestration.archive import pack_scenario
from tests.interop.interop_support import REPO, build_probe_archive


@pytest.fixture(scope="session")
def fresh_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Every FMU of the build, freshly built: model identifier -> .fmu."""
    return build(tmp_path_factory.mktemp("fmus"), log=lambda _line: None)


def _packed(name: str, fmus: dict[str, Path], folder: Path) -> Path:
    """ssp/<name> packed with the FMUs its SystemStructure.ssd references."""
    ssd = (REPO / "ssp" / name / "SystemStructure.ssd").read_text(encoding="utf-8")
    extra = {f"resources/{model}.fmu": path for model, path in fmus.items()
             if f'source="resources/{model}.fmu"' in ssd}
    return pack_scenario(REPO / "ssp" / name, folder / f"{name}.ssp", extra)


@pytest.fixture(scope="session")
def fault_archive(fresh_fmus, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ssp/fault packed with freshly built FMUs."""
    return _packed("fault", fresh_fmus, tmp_path_factory.mktemp("fault"))


@pytest.fixture(scope="session")
def fault_fmi3_archive(fresh_fmus, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ssp/fault-fmi3 (the FMI 3.0 actuator among FMI 2.0 FMUs) packed with freshly built FMUs."""
    return _packed("fault-fmi3", fresh_fmus, tmp_path_factory.mktemp("fault-fmi3"))


@pytest.fixture(scope="session")
def probe_archive(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The probe scenario with a freshly built probe FMU."""
    return build_probe_archive(tmp_path_factory.mktemp("probe"))
