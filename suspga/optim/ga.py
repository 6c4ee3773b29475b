"""The report's real-coded genetic algorithm as an ask/tell loop over GAOT operators.

Two modes share the operators in :mod:`suspga.optim.operators`:

- ``gaot``: the report's set-up. Normalized geometric ranking (q = 0.08),
  arithmetic crossover and non-uniform mutation (b = 3) applied at rates over the
  whole population, GAOT's elitism (the best of the old population replaces the
  worst of the new), and the whole population evaluated every generation, so
  evaluation counts compare with the report's Table 2 (population x generations).
- ``suspga``: this project's defaults, measured to need fewer simulations (see
  docs/optimisation.md): a small population, stronger selection, arithmetic and
  heuristic crossover, non-uniform plus boundary and uniform mutation, and a
  steady-state (mu + lambda) generation: two children, the second proposed by a
  quadratic fitted to the population (:mod:`suspga.optim.surrogate`), and the best
  ``population`` distinct designs of parents and children survive. The population is
  the quadratic's support, n_coefficients(d) + 2 (8 for two genes; see
  :func:`default_population`). Unchanged individuals cost nothing (the evaluation
  cache).

An executor that evaluates W designs at once (``GAParams.batch``: its threads or Dask
worker threads) gets a *wide* suspga generation when W exceeds ``offspring``: every
round then holds at least W designs, so that the rounds, a cluster's round trips, fall
as W grows (docs/optimisation.md, "Batches as wide as the executor").

Usage::

    ga = GeneticAlgorithm(low, high, params, rng)
    while not done:
        x = ga.ask()                 # (n, d) designs
        ga.tell(objective(x))        # (n,) values, lower is better
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from suspga.optim import operators as op
from suspga.optim.surrogate import QuadraticFit, first_distinct, n_coefficients, quadratic_fit

MODES = ("gaot", "suspga")
CORNER_GENES = 3  # GAParams.corners: up to this many genes (2^3 = 8 corners)
STENCIL = 0.1  # a wide batch's stencil radius around the quadratic's minimiser, of the spread


@dataclass(frozen=True)
class GAParams:
    """GA settings (defaults per mode in :data:`DEFAULTS`).

    Attributes:
        mode: ``gaot`` or ``suspga``.
        population: individuals kept from one generation to the next (mu); a
            generational GA (``offspring`` 0) also breeds that many children.
        generations: generation limit Gmax (also the non-uniform mutation's Gmax).
        q: geometric ranking's probability of selecting the best.
        crossover_rate: probability that a selected pair is crossed.
        heuristic_share: share of crossovers that are heuristic (the rest arithmetic).
        mutation_rate: probability that an individual is mutated.
        boundary_share: share of mutations that are boundary mutations.
        uniform_share: share of mutations that are uniform mutations (the rest
            non-uniform).
        b: non-uniform mutation's shape parameter.
        elite: how many of the best old individuals replace the worst new ones
            (generational GA only: ``offspring`` 0).
        offspring: children per generation. 0: a whole new population (a generational
            GA, as GAOT); otherwise a steady-state (mu + lambda) GA: that many children,
            and the best ``population`` distinct designs of parents and children
            survive (elitism is then implicit).
        quadratic: replace the last child by the trust-region minimiser of a quadratic
            fitted to the population's best n_coefficients(d) + 2 distinct individuals
            (:mod:`suspga.optim.surrogate`; 8 for 2 genes, off when fewer exist).
        polish: after the stop, a bound-aware compass search from the best design
            (``optim.polish.compass_search``, steps from 2 % of each gene's range
            down to 0.1 %, each round's 2d trials one batch, and steps across each
            pair of genes before a halving), which walks along a bound and a
            constraint's edge and settles on a kink where the population's last
            steps stop short.
        batch: the width W of the executor the designs go to (threads, Dask workers;
            0: not yet known, :func:`suspga.study.run_study` sets it). A steady-state
            GA with W > ``offspring`` is *wide*: W children per generation
            (:func:`children`), half of them the quadratic's (:func:`surrogate_children`),
            2W survivors (:func:`survivors`) and as many initial designs, a stall
            window of 40 children (``StopRules.rules``), and a polish that tries
            several step lengths per round; so sequential rounds fall as W grows.
            When one polish round certifies the best (``landscape.compass_certifies``:
            W >= 32 for two genes), that round is the stall window's last generation:
            the run ends if it improves nothing, else the GA goes on
            (``optim.driver.run_ga``).
            W up to ``offspring`` (1 or 2 by default) is the narrow GA, unchanged;
            gaot mode ignores it.
        corners: the initial population also holds the box's 2^d corners (up to
            CORNER_GENES genes: 4 designs for 2 genes, 8 for 3), so that an optimum in a
            corner whose basin is too small for the random sample is in the first
            round (the first generation keeps the best ``population`` of them all).
    """

    mode: str = "suspga"
    population: int = 8
    generations: int = 100
    q: float = 0.3
    crossover_rate: float = 0.8
    heuristic_share: float = 0.5
    mutation_rate: float = 0.4
    boundary_share: float = 0.2
    uniform_share: float = 0.1
    b: float = 3.0
    elite: int = 2
    offspring: int = 2
    quadratic: bool = True
    polish: bool = True
    batch: int = 0
    corners: bool = True


DEFAULTS = {
    "gaot": GAParams(
        mode="gaot",
        population=100,
        generations=100,
        q=0.08,
        crossover_rate=0.6,
        heuristic_share=0.0,
        mutation_rate=0.1,
        boundary_share=0.0,
        uniform_share=0.0,
        b=3.0,
        elite=1,
        offspring=0,
        quadratic=False,
        polish=False,
        corners=False,
    ),
    "suspga": GAParams(),
}


def params_for(mode: str, **overrides: object) -> GAParams:
    """The mode's defaults (for two genes) with ``overrides`` applied."""
    return replace(DEFAULTS[mode], **overrides)


def is_wide(params: GAParams) -> bool:
    """A steady-state GA whose batch W exceeds its ``offspring`` (a wide generation)."""
    return 0 < params.offspring < params.batch


def children(params: GAParams) -> int:
    """Designs bred per generation: the population for a generational GA, else
    ``offspring`` or the batch width W, whichever is larger."""
    if params.offspring == 0:
        return params.population
    return max(params.offspring, params.batch)


WIDE_POPULATION = 2  # a wide batch's survivors per child (measured: docs/optimisation.md)


def survivors(params: GAParams) -> int:
    """Designs kept from one generation to the next: ``population``, or in a wide
    batch (W > ``offspring``) WIDE_POPULATION x W if that is more: with W children
    and only ``population`` survivors, selection is so strong that the population
    settles in the first basin it finds (measured at W = 8)."""
    if not is_wide(params):
        return params.population
    return max(params.population, WIDE_POPULATION * params.batch)


def surrogate_children(params: GAParams) -> int:
    """How many of a generation's children the quadratic proposes: one in a narrow
    batch (half its two children); in a wide one half the batch, the minimiser and
    stencils around it (measured: docs/optimisation.md)."""
    if not params.quadratic:
        return 0
    return params.batch // 2 if is_wide(params) else 1


def box_corners(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """The 2^d corners of the box [low, high], (2^d, d)."""
    d = len(low)
    bits = (np.arange(2**d)[:, None] >> np.arange(d)[None, :]) & 1
    return np.where(bits == 1, high, low).astype(float)


def default_population(mode: str, genes: int) -> int:
    """The mode's population for ``genes`` free genes.

    gaot: the report's 100. suspga: enough distinct designs for the quadratic child's
    fit, n_coefficients(genes) + 2, and at least 8 (8 for 2 genes, 12 for 3, 17 for 4).
    """
    if mode == "gaot":
        return DEFAULTS["gaot"].population
    return max(DEFAULTS["suspga"].population, n_coefficients(genes) + 2)


@dataclass(frozen=True)
class GAState:
    """Everything the GA needs to continue after a generation (for resume).

    Attributes:
        generation: the last completed generation.
        population: (n, d) its individuals.
        objective: (n,) their objective values.
        rng_state: the random stream's ``bit_generator.state``.
    """

    generation: int
    population: np.ndarray
    objective: np.ndarray
    rng_state: dict


class GeneticAlgorithm:
    """Real-coded GA over box bounds, minimising.

    Args:
        low: (d,) lower bounds.
        high: (d,) upper bounds.
        params: settings.
        rng: the random stream (all randomness comes from it).
    """

    def __init__(
        self, low: np.ndarray, high: np.ndarray, params: GAParams, rng: np.random.Generator
    ):
        self.low = np.asarray(low, dtype=float)
        self.high = np.asarray(high, dtype=float)
        self.params = params
        self.rng = rng
        self.generation = 0
        self.population: np.ndarray | None = None  # (n, d), evaluated
        self.objective: np.ndarray | None = None  # (n,)
        self._pending: np.ndarray | None = None
        self._fit: tuple[bytes, QuadraticFit | None] | None = None  # last fit, by its input

    def quadratic(self) -> QuadraticFit | None:
        """The quadratic fit to the current population (:mod:`suspga.optim.surrogate`),
        computed once per population; None with too few distinct designs."""
        key = self.population.tobytes() + self.objective.tobytes()
        if self._fit is None or self._fit[0] != key:
            self._fit = (key, quadratic_fit(self.population, self.objective, self.low, self.high))
        return self._fit[1]

    @property
    def best(self) -> tuple[np.ndarray, float]:
        """The best design of the current population and its objective."""
        i = int(np.argmin(self.objective))
        return self.population[i].copy(), float(self.objective[i])

    def snapshot(self) -> GAState:
        """The state after the last :meth:`tell` (call between generations)."""
        return GAState(
            generation=self.generation,
            population=self.population.copy(),
            objective=self.objective.copy(),
            rng_state=self.rng.bit_generator.state,
        )

    def adopt(self, x: np.ndarray, f: float) -> None:
        """Takes a design found outside the GA (the final polish) into the population in
        place of its worst member, unless it is there already, and counts a generation."""
        x = np.asarray(x, dtype=float)
        if not np.any(np.all(self.population == x, axis=1)):
            worst = int(np.argmax(np.where(np.isfinite(self.objective), self.objective, np.inf)))
            self.population = self.population.copy()
            self.objective = self.objective.copy()
            self.population[worst], self.objective[worst] = x, f
        self.generation += 1

    def restore(self, state: GAState) -> None:
        """Continues from a snapshot: population, generation and random stream."""
        self.generation = state.generation
        self.population = np.array(state.population, dtype=float)
        self.objective = np.array(state.objective, dtype=float)
        self.rng.bit_generator.state = state.rng_state
        self._pending = None

    def ask(self) -> np.ndarray:
        """The next designs to evaluate, (n, d): the initial population, then children."""
        if self.population is None:
            d = len(self.low)
            n = survivors(self.params)  # (a wide batch starts with 2W designs)
            self._pending = self.low + self.rng.random((n, d)) * (self.high - self.low)
            if self.params.corners and d <= CORNER_GENES:
                self._pending = np.vstack([self._pending, box_corners(self.low, self.high)])
        else:
            self._pending = self._offspring()
        return self._pending.copy()

    def tell(self, objective: np.ndarray) -> None:
        """Takes the objective of the last :meth:`ask` and forms the new population."""
        objective = np.asarray(objective, dtype=float)
        if self._pending is None or objective.shape != (self._pending.shape[0],):
            raise ValueError("tell() needs one objective per individual of the last ask()")
        new_x, new_f = self._pending, objective
        if self.population is not None:
            if self.params.offspring > 0:
                new_x, new_f = _survivors(
                    np.vstack([self.population, new_x]),
                    np.concatenate([self.objective, new_f]),
                    survivors(self.params),
                )
            elif self.params.elite > 0:
                new_x, new_f = _elitism(
                    self.population, self.objective, new_x, new_f, self.params.elite
                )
            self.generation += 1
        self.population, self.objective = new_x, new_f
        self._pending = None

    def _offspring(self) -> np.ndarray:
        p, rng = self.params, self.rng
        n = children(p)
        parents_idx = op.geometric_ranking(self.objective, p.q, n, rng)
        x = self.population[parents_idx].copy()
        f = self.objective[parents_idx]
        # crossover on consecutive pairs
        pairs = np.arange(0, n - 1, 2)
        crossed = pairs[rng.random(pairs.size) < p.crossover_rate]
        heuristic = rng.random(crossed.size) < p.heuristic_share
        a, b = crossed[~heuristic], crossed[~heuristic] + 1
        if a.size:
            x[a], x[b] = op.arithmetic_crossover(x[a], x[b], rng)
        a, b = crossed[heuristic], crossed[heuristic] + 1
        if a.size:
            first_better = (f[a] <= f[b])[:, None]
            better = np.where(first_better, x[a], x[b])
            worse = np.where(first_better, x[b], x[a])
            x[a], x[b] = op.heuristic_crossover(better, worse, self.low, self.high, rng)
        # mutation
        mutated = np.flatnonzero(rng.random(n) < p.mutation_rate)
        kind = rng.random(mutated.size)
        boundary = mutated[kind < p.boundary_share]
        uniform = mutated[(kind >= p.boundary_share) & (kind < p.boundary_share + p.uniform_share)]
        nonuniform = mutated[kind >= p.boundary_share + p.uniform_share]
        if boundary.size:
            x[boundary] = op.boundary_mutation(x[boundary], self.low, self.high, rng)
        if uniform.size:
            x[uniform] = op.uniform_mutation(x[uniform], self.low, self.high, rng)
        if nonuniform.size:
            x[nonuniform] = op.nonuniform_mutation(
                x[nonuniform], self.low, self.high, self.generation + 1, p.generations, p.b, rng
            )
        proposals = self._quadratic_children(surrogate_children(p))
        # (a design already in the population would teach nothing)
        fresh = [q for q in proposals if not np.any(np.all(self.population == q, axis=1))]
        if fresh:
            x[n - len(fresh) :] = fresh
        return x

    def _quadratic_children(self, count: int) -> list[np.ndarray]:
        """Up to ``count`` proposals of the quadratic fit for the current population:
        its trust-region minimiser, then the minimiser moved up and down each gene by
        STENCIL, 2 STENCIL, 4 STENCIL ... of the population's spread in that gene
        (clipped to the bounds, repeats dropped). A population that did not change
        since the last generation gets them without a refit."""
        if count == 0:
            return []
        fit = self.quadratic()
        if fit is None:
            return []
        proposal = fit.minimiser
        out = [proposal.copy()]
        spread = np.ptp(self.population, axis=0)
        radius = STENCIL
        while len(out) < count and radius <= 1.0:
            for step in (*np.diag(radius * spread), *np.diag(-radius * spread)):
                q = np.clip(proposal + step, self.low, self.high)
                if len(out) < count and not any(np.array_equal(q, o) for o in out):
                    out.append(q)
            radius *= 2.0
        return out


def _elitism(
    old_x: np.ndarray, old_f: np.ndarray, new_x: np.ndarray, new_f: np.ndarray, elite: int
) -> tuple[np.ndarray, np.ndarray]:
    """The ``elite`` best old individuals replace the worst new ones (GAOT: elite = 1)."""
    keep = np.argsort(old_f, kind="stable")[:elite]
    worst = np.argsort(new_f, kind="stable")[::-1][:elite]
    x, f = new_x.copy(), new_f.copy()
    x[worst], f[worst] = old_x[keep], old_f[keep]
    return x, f


def _survivors(x: np.ndarray, f: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(mu + lambda) truncation: the n best distinct rows of x (n_all, d), by f (n_all,).

    Ties keep the earlier row (parents come first); a design present twice counts
    once, so the population does not fill with copies of its best. Copies only come
    back when fewer than n distinct designs exist.
    """
    order = np.argsort(f, kind="stable")
    is_first = np.zeros(len(order), dtype=bool)
    is_first[first_distinct(x[order])] = True
    keep = np.concatenate([order[is_first], order[~is_first]])[:n]
    return x[keep].copy(), f[keep].copy()
