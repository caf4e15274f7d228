"""Fixtures for the orchestration tests: the test FMUs, built once per session (the session
leaves through ``os._exit``: tests/conftest.py)."""

from pathlib import Path

import pytest
from orch_fmu_build import build_test_fmus


@pytest.fixture(scope="session")
def test_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Model name -> built and patched .fmu ("OrchPlantRaw": without dependencies)."""
    return build_test_fmus(tmp_path_factory.mktemp("fmus"))
