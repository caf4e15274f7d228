"""``python -m fmus.c_host``: compile fmi2_host.c and run it on one FMU with the preload it needs.

    python -m fmus.c_host <model.fmu | unzipped-fmu-dir> <stop-time> <step> [host arguments ...]
    python -m fmus.c_host --print-env

The host arguments (``name=value``, ``#vr=value``, ``--out results.csv``, ``--exit-normally``)
go to the C program unchanged; its exit status is this command's. ``--print-env`` prints the three
``export`` lines that set up a shell to run a compiled ``fmi2_host`` (or any C host) by hand.
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import tempfile
import zipfile
from collections.abc import Sequence
from pathlib import Path

from fmus.c_host.launch import compile_host, host_environment


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default: sys.argv[1:]); return the exit status."""
    parser = argparse.ArgumentParser(prog="python -m fmus.c_host", description=__doc__.splitlines()[0])
    parser.add_argument("--print-env", action="store_true", help="print the export lines and stop")
    parser.add_argument("fmu", nargs="?", type=Path, help="a .fmu archive or an unzipped FMU folder")
    parser.add_argument("host_arguments", nargs=argparse.REMAINDER, help="<stop-time> <step> "
                        "[name=value | #vr=value ...] [--out CSV] [--exit-normally]")  # fmt: skip
    options = parser.parse_args(argv)
    try:
        environment = host_environment()
    except RuntimeError as error:
        print(error, file=sys.stderr)
        return 2
    if options.print_env:
        for name in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH"):
            print(f"export {name}={shlex.quote(environment[name])}")
        return 0
    if options.fmu is None:
        parser.error("an FMU (.fmu or unzipped folder) is required")
    if not options.fmu.exists():
        parser.error(f"no FMU {options.fmu}")
    with tempfile.TemporaryDirectory(prefix="fmi2_host_") as scratch:
        try:
            host = compile_host(Path(scratch) / "fmi2_host")
        except RuntimeError as error:
            print(error, file=sys.stderr)
            return 2
        fmu_dir = options.fmu
        if options.fmu.is_file():
            fmu_dir = Path(scratch) / "fmu"
            try:
                with zipfile.ZipFile(options.fmu) as archive:
                    archive.extractall(fmu_dir)
            except zipfile.BadZipFile:
                parser.error(f"{options.fmu} is not a zip archive (an .fmu)")
        return subprocess.run([str(host), str(fmu_dir), *options.host_arguments], env=environment).returncode


if __name__ == "__main__":
    sys.exit(main())
