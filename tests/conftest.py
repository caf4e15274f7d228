"""Session-wide: the test process leaves through ``os._exit`` with pytest's exit status.

A process that loaded pythonfmu FMUs (through fmpy, pythonfmu3 or the engines) can abort during
interpreter teardown, after the FMUs' libraries are unloaded ("corrupted double-linked list",
exit 134; docs/orchestration.md). The FMU tests load FMUs in-process in every folder, so the
session ends, after everything else pytest does, the way ``orchestration/run.py`` does.
"""

import os
import sys

import pytest

_EXIT_STATUS = pytest.StashKey[int]()


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    session.config.stash[_EXIT_STATUS] = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config: pytest.Config) -> None:
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(config.stash.get(_EXIT_STATUS, 0))
