"""The campaign's progress bar on stderr: samples done, failed, rate and time left.

On a terminal it redraws one line (at most 5 times a second); into a file or a pipe it writes
a line at every 10 % so a log shows progress without a wall of carriage returns.
"""

from __future__ import annotations

import sys
import time


def _duration(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf"):
        return "?"
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


class Progress:
    """``update(failed: bool)`` once per finished sample; ``close()`` at the end."""

    def __init__(self, total: int, label: str = "", enabled: bool = True, stream=None, skipped: int = 0):
        self.total = total
        self.label = label or "samples"
        self.enabled = enabled and total > 0
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.done = 0
        self.failed = 0
        self.skipped = skipped
        self.started = time.monotonic()
        self._drawn = 0.0
        self._next_tenth = 1

    def line(self) -> str:
        elapsed = time.monotonic() - self.started
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        width = 24
        filled = int(width * self.done / self.total) if self.total else width
        bar = "#" * filled + "-" * (width - filled)
        skipped = f", {self.skipped} resumed" if self.skipped else ""
        return (f"{self.label}: [{bar}] {self.done}/{self.total} done, {self.failed} failed{skipped}, "
                f"{rate:.2f}/s, {_duration(elapsed)} elapsed, {_duration(left)} left")

    def update(self, failed: bool = False) -> None:
        self.done += 1
        self.failed += bool(failed)
        if not self.enabled:
            return
        now = time.monotonic()
        if self.tty:
            if now - self._drawn >= 0.2 or self.done == self.total:
                self._drawn = now
                self.stream.write("\r" + self.line() + "\x1b[K")
                self.stream.flush()
        elif self.done * 10 >= self._next_tenth * self.total:
            while self.done * 10 >= self._next_tenth * self.total:
                self._next_tenth += 1
            self.stream.write(self.line() + "\n")
            self.stream.flush()

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
