"""The campaign's progress: flights done and failed, and the time left.

On a terminal a one-line bar redrawn at most every 0.5 s; otherwise (a log file) a line every
30 s and at the end. The time left is the mean wall time per finished flight of this
invocation times the flights left, divided by the flights flown at once.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

_WIDTH = 30


def _duration(seconds: float) -> str:
    seconds = max(0, round(seconds))
    hours, rest = divmod(seconds, 3600)
    return f"{hours}:{rest // 60:02d}:{rest % 60:02d}" if hours else f"{rest // 60}:{rest % 60:02d}"


class CampaignProgress:
    """``update(done, failed)`` after each finished flight; ``close()`` at the end."""

    def __init__(self, total: int, already: int, stream: TextIO | None = None) -> None:
        self._stream = stream if stream is not None else sys.stderr
        self._tty = self._stream.isatty()
        self._interval = 0.5 if self._tty else 30.0
        self._total, self._already = total, already
        self._started = time.monotonic()
        self._last = -float("inf")
        self._line = ""

    def line(self, done: int, failed: int, now: float) -> str:
        fraction = done / self._total if self._total else 1.0
        flown = done - self._already
        elapsed = now - self._started
        eta = elapsed / flown * (self._total - done) if flown > 0 else float("nan")
        left = _duration(eta) if eta == eta else "?"
        filled = int(_WIDTH * fraction)
        return (f"[{'#' * filled}{'.' * (_WIDTH - filled)}] {done}/{self._total} flights, "
                f"{failed} failed, {_duration(elapsed)} elapsed, ETA {left}")

    def update(self, done: int, failed: int, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last < self._interval and done < self._total:
            return
        line = self.line(done, failed, now)
        if force and line.split(" flights")[0] == self._line.split(" flights")[0]:
            return  # nothing new since the last line
        self._last = now
        self._line = line
        self._stream.write(f"\r{self._line} " if self._tty else f"campaign: {self._line}\n")
        self._stream.flush()

    def close(self) -> None:
        if self._tty and self._line:
            self._stream.write("\n")
            self._stream.flush()
