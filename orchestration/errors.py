"""The kinds of failure the command lines distinguish, their exit codes, and how a command reports
a set-up error and leaves."""

from __future__ import annotations

import os
import sys
import traceback
from collections.abc import Callable
from typing import NoReturn

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
"""Success; a failed run or preparation; bad input (nothing run); interrupted (Ctrl-C)."""


def _one_line(text: str) -> str:
    return " ".join(text.split())


class ScenarioError(Exception):
    """Bad input: a missing file, invalid XML or schema, an unknown name, a type mismatch.

    The message is one line naming the file and the element; the CLI exits with code 2.
    """

    def __init__(self, message: str) -> None:
        super().__init__(_one_line(message))


class SimulationError(Exception):
    """A run that started and then failed (FMU status error/fatal, NaN/Inf output, exception).

    The message names the simulation time, the component and the cause; the CLI writes the
    results up to the last good step and exits with code 1.
    """

    def __init__(self, cause: str, time: float | None = None,
                 component: str | None = None) -> None:
        where = []
        if time is not None:
            where.append(f"t = {time!r} s")
        if component is not None:
            where.append(f"component '{component}'")
        message = f"{', '.join(where)}: {cause}" if where else cause
        super().__init__(_one_line(message))
        self.time = time
        self.component = component
        self.cause = _one_line(cause)


class PrepareFailure(Exception):
    """A prepare hook failed for a reason other than bad input (exit 1)."""


SETUP_ERRORS = (ScenarioError, PrepareFailure)
"""What preparing and reading a scenario raises before anything runs."""


def report_setup_error(exc: ScenarioError | PrepareFailure) -> int:
    """Print ``error: <message>`` on stderr; the exit code: 2 for bad input, 1 for a failed
    preparation (a build, not the user's input)."""
    print(f"error: {exc}", file=sys.stderr)
    return EXIT_FAILED if isinstance(exc, PrepareFailure) else EXIT_BAD_INPUT


def exit_with(main: Callable[[], int]) -> NoReturn:
    """Run a command's ``main`` and leave with its status through ``os._exit`` after flushing (a
    traceback and 1 for an uncaught exception): a process that loaded pythonfmu FMUs through
    fmpy can abort during interpreter teardown ("corrupted double-linked list", exit 134)."""
    status = EXIT_FAILED
    try:
        status = main()
    except BaseException:
        traceback.print_exc()
        status = EXIT_FAILED
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
