"""Stopping rules: small objects asked after every generation.

Each rule's ``check(history)`` returns a reason string to stop, or ``None``.
``history`` is the list of :class:`GenerationStats` so far.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

STOP_GRACE_S = 3.0  # how long a stop request waits for the generation it fell in


@dataclass(frozen=True)
class GenerationStats:
    """Statistics of one evaluated generation (objective over finite values).

    Attributes:
        generation: 0 for the initial population.
        best: lowest objective so far in this population.
        mean: mean objective of the population.
        std: standard deviation of the population's objective.
        evaluations: evaluations requested so far (cumulative).
        simulations: rollouts actually run so far (cumulative).
        elapsed_s: wall time since the start, s.
        rounds: sequential evaluation rounds so far (cumulative; 0 in older logs).
        polish: the GA's polish (``GAParams.polish``) made this one, after the stop
            rule fired on the one before: the final polish, or in a wide run the one
            round that checks a stall (``optim.driver.run_ga``), after which the GA
            goes on if it improved.
    """

    generation: int
    best: float
    mean: float
    std: float
    evaluations: int
    simulations: int
    elapsed_s: float
    polish: bool = False
    rounds: int = 0


def population_stats(objective: np.ndarray) -> tuple[float, float, float]:
    """(best, mean, std) over the finite objective values."""
    finite = objective[np.isfinite(objective)]
    if finite.size == 0:
        return float("inf"), float("inf"), float("inf")
    return float(finite.min()), float(finite.mean()), float(finite.std())


@dataclass(frozen=True)
class MaxGenerations:
    """Stop after ``limit`` generations (the initial population is generation 0)."""

    limit: int

    def check(self, history: Sequence[GenerationStats]) -> str | None:
        return "max_generations" if history[-1].generation >= self.limit else None


@dataclass(frozen=True)
class Converged:
    """The report's test: best - mean <= tol and std <= tol.

    tol = rtol * |best|, so that it scales with the objective (the report's
    penalised objective is in the hundreds to thousands; it gave no tolerance).
    """

    rtol: float = 1e-3

    def check(self, history: Sequence[GenerationStats]) -> str | None:
        last = history[-1]
        tol = self.rtol * abs(last.best)
        if abs(last.best - last.mean) <= tol and last.std <= tol:
            return "converged"
        return None


@dataclass(frozen=True)
class Stalled:
    """Stop when the best has not improved by more than rtol*|best| for ``generations``."""

    generations: int = 10
    rtol: float = 1e-4

    def check(self, history: Sequence[GenerationStats]) -> str | None:
        if len(history) <= self.generations:
            return None
        now = history[-1].best
        before = history[-1 - self.generations].best
        if before - now <= self.rtol * abs(now):
            return "stalled"
        return None


class StopRule(Protocol):
    """A stopping rule: asked after every generation."""

    def check(self, history: Sequence[GenerationStats]) -> str | None:
        """A reason to stop, or None to go on."""
        ...


def first_reason(rules: Sequence[StopRule], history: Sequence[GenerationStats]) -> str | None:
    """The first rule that says stop, in order."""
    for rule in rules:
        reason = rule.check(history)
        if reason:
            return reason
    return None


class RunStopped(Exception):
    """A stop request that a generation too long to finish could not wait for: the run
    ends in the middle of it (its log holds every generation before)."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class StopRequest:
    """Stop after the current generation when asked (a signal handler calls :meth:`request`).

    ``check`` reports ``"interrupted"`` (SIGINT) or ``"terminated"`` (SIGTERM). A
    generation still running :data:`STOP_GRACE_S` after the request is cut short
    between its evaluation chunks (:meth:`overdue`; :class:`RunStopped`).
    """

    def __init__(self):
        self.reason: str | None = None
        self.at: float | None = None

    def request(self, reason: str) -> None:
        if self.reason is None:
            self.reason, self.at = reason, time.monotonic()

    def overdue(self) -> bool:
        """Asked more than STOP_GRACE_S ago: the run may not wait for its generation."""
        return self.at is not None and time.monotonic() - self.at > STOP_GRACE_S

    def check(self, history: Sequence[GenerationStats]) -> str | None:
        return self.reason
