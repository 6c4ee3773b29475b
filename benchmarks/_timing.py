"""Shared by the benchmarks: wall time inside chosen methods, and their report, which
``--docs`` writes into docs/performance.md with the command and the date."""

from __future__ import annotations

import datetime
import platform
import re
import time
from pathlib import Path

PERFORMANCE = Path(__file__).resolve().parent.parent / "docs" / "performance.md"


class Report:
    """A benchmark's printed output, kept to be written into docs/performance.md.

    Args:
        name: the section's name (``<!-- bench:name -->`` ... ``<!-- /bench:name -->``).
        command: the command line that produced it.
    """

    def __init__(self, name: str, command: str):
        self.name, self.command, self.lines = name, command.strip(), []

    def print(self, text: str = "") -> None:
        print(text, flush=True)
        self.lines.append(text)

    def write_docs(self, enabled: bool = True) -> None:
        """Replaces the section of docs/performance.md between the markers."""
        if not enabled:
            return
        begin, end = f"<!-- bench:{self.name} -->", f"<!-- /bench:{self.name} -->"
        today = datetime.date.today().isoformat()
        body = (
            f"{begin}\nMeasured {today} on {platform.node() or 'this machine'} "
            f"({platform.machine()}, Python {platform.python_version()}) with "
            f"`{self.command}`:\n\n```\n" + "\n".join(self.lines).strip("\n") + f"\n```\n{end}"
        )
        text = PERFORMANCE.read_text() if PERFORMANCE.exists() else "# Performance\n"
        pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
        text = pattern.sub(lambda _: body, text) if pattern.search(text) else f"{text}\n{body}\n"
        PERFORMANCE.write_text(text)
        print(f"wrote the {self.name} section of {PERFORMANCE}")


def add_timer(owner: type, name: str, totals: dict[str, float], key: str) -> None:
    """Wraps ``owner.name`` so that each call's wall time (s) adds to ``totals[key]``."""
    method = getattr(owner, name)

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return method(*args, **kwargs)
        finally:
            totals[key] += time.perf_counter() - t0

    setattr(owner, name, wrapper)
