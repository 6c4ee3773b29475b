"""The optimisation problem: a box of named genes and a cached, counted objective.

:class:`CachedObjective` is what every optimiser calls. A design already analysed
in the run (an elite, an unchanged or repeated individual) is never simulated
again: it is looked up by its exact gene values. Requested evaluations and
actual simulations are both counted, and every evaluation is reported to the
listeners (the log, the progress display) with its metrics.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class DesignSpace:
    """The free genes of a scenario as a box.

    Attributes:
        names: (d,) gene names.
        low: (d,) lower bounds, SI units.
        high: (d,) upper bounds, SI units.
    """

    names: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray

    @classmethod
    def from_genes(cls, genes: Sequence[object]) -> DesignSpace:
        """From genes with ``name``, ``low`` and ``high`` (``scenario.Gene``)."""
        return cls(
            names=tuple(g.name for g in genes),
            low=np.array([g.low for g in genes], dtype=float),
            high=np.array([g.high for g in genes], dtype=float),
        )

    @property
    def dim(self) -> int:
        return len(self.names)

    def design(self, x: np.ndarray) -> dict[str, float]:
        """One (d,) gene vector as name -> value."""
        return {name: float(v) for name, v in zip(self.names, x, strict=True)}

    def normalise(self, x: np.ndarray) -> np.ndarray:
        """Genes scaled to [0, 1] per bound, (..., d)."""
        return (x - self.low) / (self.high - self.low)

    def denormalise(self, u: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`normalise`."""
        return self.low + np.asarray(u) * (self.high - self.low)


@dataclass(frozen=True)
class Record:
    """One evaluated individual.

    Attributes:
        genes: (d,) gene values.
        objective: objective value (+inf if failed).
        metrics: metric name -> value.
        cached: True if it came from the cache, not a new simulation.
        failure: why the rollout failed, or None.
    """

    genes: np.ndarray
    objective: float
    metrics: Mapping[str, float]
    cached: bool
    failure: str | None


@dataclass
class CachedObjective:
    """Objective over gene arrays, with an exact-match cache and counters.

    Args:
        evaluate: designs (name -> value, a list) -> Evaluation (``metrics`` with
            ``objective``, and ``failure``); normally ``Evaluator.evaluate``.
        space: the design space.
        listeners: called with the list of :class:`Record` of every call.
        parts: a design's metrics -> (its objective before the penalty, its constraint
            bounds' relative violations (m,), <= 0 where met), for a constrained
            objective (``ride.objectives.parts``); None without constraints.

    Counters: ``evaluations`` requested, ``simulations`` run, ``rounds`` the calls
    that simulated anything (sequential evaluation rounds: a cluster's round trips).
    """

    evaluate: Callable[[list[dict[str, float]]], object]
    space: DesignSpace
    listeners: list[Callable[[list[Record]], None]] = field(default_factory=list)
    parts: Callable[[Mapping[str, float]], tuple[float, np.ndarray]] | None = None
    evaluations: int = 0
    simulations: int = 0
    rounds: int = 0
    _cache: dict[bytes, tuple[float, dict[str, float], str | None]] = field(
        default_factory=dict, repr=False
    )

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Objective of each row of ``x`` (n, d) -> (n,)."""
        x = np.atleast_2d(np.asarray(x, dtype=float))
        keys = [row.tobytes() for row in x]
        fresh: dict[bytes, int] = {}
        for i, key in enumerate(keys):
            if key not in self._cache and key not in fresh:
                fresh[key] = i
        if fresh:
            self.rounds += 1
            rows = list(fresh.values())
            result = self.evaluate([self.space.design(x[i]) for i in rows])
            for j, key in enumerate(fresh):
                metrics = {name: float(v[j]) for name, v in result.metrics.items()}
                self._cache[key] = (metrics["objective"], metrics, result.failure[j])
        self.evaluations += len(keys)
        self.simulations += len(fresh)
        out = np.empty(len(keys))
        records = []
        for i, key in enumerate(keys):
            f, metrics, failure = self._cache[key]
            out[i] = f
            records.append(Record(x[i].copy(), f, metrics, fresh.get(key) != i, failure))
        for listener in self.listeners:
            listener(records)
        return out

    def preload(
        self,
        entries: Sequence[tuple[np.ndarray, float, Mapping[str, float], str | None]],
        *,
        evaluations: int,
        simulations: int,
        rounds: int = 0,
    ) -> None:
        """Restores a run's cache and counters (for resume).

        Args:
            entries: (genes (d,), objective, metrics, failure) of every design analysed.
            evaluations: evaluations requested so far.
            simulations: rollouts run so far.
            rounds: evaluation rounds so far.
        """
        for genes, objective, metrics, failure in entries:
            key = np.asarray(genes, dtype=float).tobytes()
            self._cache[key] = (float(objective), dict(metrics), failure)
        self.evaluations = evaluations
        self.simulations = simulations
        self.rounds = rounds

    def best(self) -> np.ndarray | None:
        """(d,) genes of the lowest objective evaluated so far (None before any)."""
        if not self._cache:
            return None
        key = min(self._cache, key=lambda k: self._cache[k][0])
        return np.frombuffer(key, dtype=float).copy()

    def ranked(self) -> np.ndarray:
        """(n, d) genes of every design evaluated, lowest objective first (ties in the
        order they were evaluated; a failed design, +inf, last)."""
        keys = sorted(self._cache, key=lambda k: self._cache[k][0])
        return np.array([np.frombuffer(k, dtype=float) for k in keys]).reshape(-1, self.space.dim)

    def split(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        """One design (d,)'s objective before its penalty and its constraints' relative
        violations (m,) (:attr:`parts`), from the cache (evaluated first if it is not
        there)."""
        if self.lookup(x) is None:
            self(np.asarray(x, dtype=float)[None])
        _, metrics, _ = self.lookup(x)
        return self.parts(metrics)

    def lookup(self, x: np.ndarray) -> tuple[float, dict[str, float], str | None] | None:
        """The cached (objective, metrics, failure) of one design, if evaluated."""
        return self._cache.get(np.asarray(x, dtype=float).tobytes())
