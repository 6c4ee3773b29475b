"""Shared by the benchmarks: add up the wall time spent inside chosen methods."""

from __future__ import annotations

import time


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
