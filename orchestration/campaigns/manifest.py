"""``manifest.json``: what a campaign is, so it can be resumed, compared and replayed.

It holds the scenario (as given, its digest and each FMU's), the stop time, seed, number of
runs, variants and their ``--set`` lists, the dispersion file (path, digest, content), the
sampled and noise-seed variables, the package versions, the command line, and the
application that reported on it. ``--resume`` requires the same plan (:data:`PLAN_KEYS`);
``runs`` may grow, the runs already flown keep their values.
"""

from __future__ import annotations

import hashlib
import json
import platform
import sys
import zipfile
from collections.abc import Sequence
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from orchestration.errors import ScenarioError

MANIFEST = "manifest.json"

PACKAGES = ("numpy", "scipy", "fmpy", "dask", "distributed", "pandas", "pyarrow", "casadi",
            "pythonfmu", "matplotlib")
"""Packages whose versions are recorded (those installed)."""

PLAN_KEYS = ("scenario_digest", "stop_time", "seed", "variants", "variant_sets", "dispersions_digest",
             "noise_seeds")
"""What a resumed campaign must share with the recorded one."""


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def fmu_digests(archive: Path) -> dict[str, str]:
    """SHA-256 of every ``.fmu`` member of an ``.ssp`` archive (empty for a folder)."""
    if not zipfile.is_zipfile(archive):
        return {}
    with zipfile.ZipFile(archive) as members:
        return {name: _sha256(members.read(name)) for name in sorted(members.namelist())
                if name.endswith(".fmu")}


def _versions() -> dict[str, str]:
    found = {}
    for name in PACKAGES:
        try:
            found[name] = version(name)
        except PackageNotFoundError:
            continue
    return found


def make_manifest(*, scenario: str, prepared: Path, scenario_digest: str,
                  stop_time: float | None, seed: int, runs: int,
                  variants: dict[str, tuple[str, ...]], dispersions_path: Path,
                  dispersions_text: str, sampled: Sequence[str], noise_seeds: Sequence[str],
                  application: str, argv: Sequence[str]) -> dict:
    return {
        "scenario": scenario,
        "prepared_scenario": str(prepared),
        "scenario_digest": scenario_digest,
        "fmus": fmu_digests(prepared),
        "stop_time": stop_time,
        "seed": seed,
        "runs": runs,
        "variants": list(variants),
        "variant_sets": {k: list(v) for k, v in variants.items()},
        "dispersions": str(dispersions_path),
        "dispersions_digest": _sha256(dispersions_text.encode("utf-8")),
        "dispersions_text": dispersions_text,
        "sampled": list(sampled),
        "noise_seeds": list(noise_seeds),
        "application": application,
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "packages": _versions(),
        "command": ["python", "orchestration/campaign.py", *argv],
    }


def read_manifest(folder: Path) -> dict | None:
    path = folder / MANIFEST
    if not path.is_file():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


def check_resumable(recorded: dict, current: dict, folder: Path,
                    ignore: Sequence[str] = ()) -> None:
    """ScenarioError naming the first plan entry that differs (but those in ``ignore``)."""
    for key in PLAN_KEYS:
        if key not in ignore and recorded.get(key) != current.get(key):
            raise ScenarioError(f"{folder / MANIFEST}: cannot resume: {key} differs from the "
                                f"recorded campaign ({recorded.get(key)!r} there, "
                                f"{current.get(key)!r} now)")


def write_manifest(manifest: dict, folder: Path) -> None:
    (folder / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
