"""Shared helpers of the end-to-end tests: the scenarios (from the one catalogue,
``ssp/scenarios.toml``), their generated sources, and the CLIs in fresh processes."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from lxml import etree

from reentry.scenarios import Catalogue, sources

REPO = Path(__file__).resolve().parents[2]
SSP_DIR = REPO / "ssp"
RUN = REPO / "orchestration" / "run.py"
COMPARE = ("-m", "reentry.compare")
PAPER = ("-m", "reentry.paper")
CATALOGUE = Catalogue.load()
SCENARIOS = CATALOGUE.names
"""Every scenario of the catalogue (the tests derive their lists from it)."""

SSD_NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


def source_tree(name: str, member: str = "SystemStructure.ssd") -> etree._ElementTree:
    """A parsed generated source file of scenario ``name``."""
    data = sources(CATALOGUE.resolve(name))[member]
    return etree.ElementTree(etree.fromstring(data))


def ssd_tree(name: str) -> etree._ElementTree:
    """The parsed SystemStructure.ssd of scenario ``name``."""
    return source_tree(name)


def run_cli(command: Path | Sequence[str], *args: object,
            timeout: float = 600) -> subprocess.CompletedProcess:
    """``python <script> args...`` (or ``python -m module`` for ``("-m", module)``) in a fresh
    process from the repository root."""
    head = [str(command)] if isinstance(command, Path) else list(command)
    return subprocess.run([sys.executable, *head, *map(str, args)], cwd=REPO,
                          capture_output=True, text=True, timeout=timeout, check=False)


def summary_of(out_dir: Path) -> dict:
    return json.loads((out_dir / "summary.json").read_text(encoding="utf-8"))
