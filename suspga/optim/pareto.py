"""Multi-objective design with pymoo's NSGA-II over the cached, batched evaluator.

pymoo's NSGA-II (non-dominated sorting, crowding, SBX crossover, polynomial
mutation) runs ask/tell on the unit box of the genes; each generation's
offspring go through :class:`~suspga.optim.problem.CachedObjective` like the GA's,
so the cache, the counters, the log's listeners and the executors are shared.
Objectives are metrics to minimise; constraints bound metrics. Randomness comes
from the ``numpy.random.Generator`` passed in (pymoo draws from it).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.evaluator import Evaluator
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.problems.static import StaticProblem
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from suspga.errors import InputError
from suspga.optim.pareto_spec import ParetoSpec
from suspga.optim.problem import CachedObjective
from suspga.optim.termination import GenerationStats, population_stats
from suspga.ride.objectives import violations

FAILED = 1e30  # a failed design's objectives and constraint violation: worse than any


def objective_matrix(
    metrics: Sequence[Mapping[str, float]], spec: ParetoSpec
) -> tuple[np.ndarray, np.ndarray]:
    """Objectives F (n, k) and constraint values G (n, c), feasible where G <= 0.

    A constraint value is the violation relative to its bound (dimensionless), so
    that constraints of different units weigh alike; NaN metrics (a failed design)
    give :data:`FAILED`.
    """
    f = np.array([[m[name] for name in spec.objectives] for m in metrics], dtype=float)
    names = {c.metric for c in spec.constraints}
    g = violations(
        {k: np.array([m[k] for m in metrics], dtype=float) for k in names},
        spec.constraints,
        len(metrics),
    )
    bad = ~np.isfinite(f).all(axis=1) | ~np.isfinite(g).all(axis=1)
    f[bad] = FAILED
    g[bad] = FAILED
    return f, g


def non_dominated(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Indices of the feasible points that no other feasible point dominates."""
    feasible = np.flatnonzero((g <= 0).all(axis=1) & (f < FAILED).all(axis=1))
    if feasible.size == 0:
        return feasible
    front = NonDominatedSorting().do(f[feasible], only_non_dominated_front=True)
    return np.sort(feasible[front])


def hypervolume(f: np.ndarray, reference: np.ndarray) -> float:
    """Hypervolume (objective units multiplied) dominated by points f (m, k) up to
    ``reference`` (k,); points beyond the reference add nothing."""
    inside = f[(f < reference).all(axis=1)]
    if inside.size == 0:
        return 0.0
    return float(HV(ref_point=reference)(inside))


@dataclass(frozen=True)
class FrontStats:
    """One generation's front.

    Attributes:
        stats: the population's counters and scalar-objective statistics.
        genes: (m, d) the front's genes.
        objectives: (m, k) their objectives.
        hypervolume: of the front, to the run's reference point.
        reference: (k,) that reference point, when known.
    """

    stats: GenerationStats
    genes: np.ndarray
    objectives: np.ndarray
    hypervolume: float
    reference: np.ndarray | None = None


@dataclass(frozen=True)
class ParetoResult:
    """Outcome of an NSGA-II run.

    Attributes:
        genes: (m, d) the final front's genes, sorted by the first objective: the
            feasible designs that no other design of the run dominates (every
            generation's offspring, not only the last population).
        objectives: (m, k) their objectives.
        hypervolume: of the final front, to the reference point.
        history: per generation, the front of its population.
        reference: (k,) the hypervolume reference point.
        evaluations: requested, total.
        simulations: rollouts run, total.
        rounds: evaluation rounds (calls that simulated anything), total.
        wall_s: wall time, s.
        stop_reason: ``max_generations``, or a stop request's reason.
    """

    genes: np.ndarray
    objectives: np.ndarray
    hypervolume: float
    history: list[FrontStats]
    reference: np.ndarray
    evaluations: int
    simulations: int
    rounds: int
    wall_s: float
    stop_reason: str


def run_nsga2(
    problem: CachedObjective,
    spec: ParetoSpec,
    rng: np.random.Generator,
    *,
    on_generation: Sequence[Callable[[FrontStats], None]] = (),
    stop_requested: Callable[[], str | None] = lambda: None,
    resume: Sequence[GenerationStats] = (),
) -> ParetoResult:
    """Runs NSGA-II to its generation limit (or a stop request between generations).

    Args:
        problem: the cached objective over gene vectors (its metrics give F and G).
        spec: objectives, constraints and settings.
        rng: the run's random stream; pymoo's operators draw from it.
        on_generation: called after each generation with its front.
        stop_requested: polled after each generation; a reason stops the run.
        resume: to continue a run, its statistics for generations 0..k as logged; the
            problem's cache and counters must hold that run's evaluations up to k
            (``CachedObjective.preload``). Those generations are replayed from the
            cache: the same stream gives the same offspring, so the algorithm, its
            random state and the archive are rebuilt exactly, with no simulation, no
            listener and no callback; the run then goes on from generation k + 1.

    Returns:
        The final front and the per-generation history.
    """
    space = problem.space
    k, c = (
        len(spec.objectives),
        sum((x.low is not None) + (x.high is not None) for x in spec.constraints),
    )
    unit = Problem(n_var=space.dim, n_obj=k, n_ieq_constr=c, xl=0.0, xu=1.0)
    algorithm = NSGA2(
        pop_size=spec.population,
        crossover=SBX(eta=spec.eta_crossover, prob=0.9),
        mutation=PM(eta=spec.eta_mutation),
        eliminate_duplicates=True,
    )
    algorithm.setup(unit, termination=("n_gen", spec.generations + 1), verbose=False)
    algorithm.random_state = rng  # pymoo's operators take this stream
    start = time.perf_counter()
    history: list[FrontStats] = []
    reference = None if spec.reference is None else np.asarray(spec.reference, dtype=float)
    reason = "max_generations"
    archive: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (x, f, g) per generation
    replayed = len(resume)
    if replayed:
        start -= resume[-1].elapsed_s
    for generation in range(spec.generations + 1):
        offspring = algorithm.ask()
        x = space.denormalise(np.clip(offspring.get("X"), 0.0, 1.0))
        if generation >= replayed:
            problem(x)  # simulates the new designs, logs every individual
        rows = [_cached(problem, row, generation) for row in x]
        f, g = objective_matrix(rows, spec)
        archive.append((x, f, g))
        Evaluator().eval(
            StaticProblem(unit, F=f, G=g) if c else StaticProblem(unit, F=f), offspring
        )
        algorithm.tell(infills=offspring)
        pop = algorithm.pop
        pop_x = space.denormalise(pop.get("X"))
        pop_f = pop.get("F")
        pop_g = pop.get("G") if c else np.zeros((len(pop), 0))
        front = non_dominated(pop_f, pop_g)
        if reference is None:
            reference = _default_reference(f, g)
        elapsed = time.perf_counter() - start
        best, mean, std = population_stats(np.array([problem.lookup(row)[0] for row in pop_x]))
        stats = GenerationStats(
            generation,
            best,
            mean,
            std,
            problem.evaluations,
            problem.simulations,
            elapsed,
            rounds=problem.rounds,
        )
        order = front[np.argsort(pop_f[front, 0], kind="stable")]
        if generation < replayed:
            stats = resume[generation]
        entry = FrontStats(
            stats, pop_x[order], pop_f[order], hypervolume(pop_f[order], reference), reference
        )
        history.append(entry)
        if generation < replayed:
            continue
        for callback in on_generation:
            callback(entry)
        requested = stop_requested()
        if requested:
            reason = requested
            break
    all_x, all_f, all_g = (np.concatenate(parts) for parts in zip(*archive, strict=True))
    _, unique = np.unique(all_x, axis=0, return_index=True)
    all_x, all_f, all_g = all_x[unique], all_f[unique], all_g[unique]
    final = non_dominated(all_f, all_g)
    final = final[np.argsort(all_f[final, 0], kind="stable")]
    return ParetoResult(
        genes=all_x[final],
        objectives=all_f[final],
        hypervolume=hypervolume(all_f[final], reference),
        history=history,
        reference=reference,
        evaluations=problem.evaluations,
        simulations=problem.simulations,
        rounds=problem.rounds,
        wall_s=time.perf_counter() - start,
        stop_reason=reason,
    )


def _cached(problem: CachedObjective, x: np.ndarray, generation: int) -> dict[str, float]:
    """A design's metrics from the cache (a replayed generation must find them all)."""
    found = problem.lookup(x)
    if found is None:
        raise InputError(
            f"the log does not hold every design of generation {generation}: "
            "not the run these settings make"
        )
    return found[1]


def _default_reference(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    """1.1 x the worst feasible value of each objective (all points if none is feasible)."""
    feasible = (g <= 0).all(axis=1) & (f < FAILED).all(axis=1)
    pool = f[feasible] if feasible.any() else f[(f < FAILED).all(axis=1)]
    if pool.size == 0:
        return np.ones(f.shape[1])
    worst = pool.max(axis=0)
    return worst + 0.1 * np.abs(worst) + 1e-12


@dataclass
class Penalised:
    """A cached problem's single objective with a Pareto spec's constraints added as an
    exact penalty (``weight`` per unit of relative violation), for a local optimiser
    that must stay in the front's feasible region. Same interface as the problem."""

    problem: CachedObjective
    spec: ParetoSpec
    weight: float = 1e6

    @property
    def space(self):
        return self.problem.space

    @property
    def evaluations(self) -> int:
        return self.problem.evaluations

    @property
    def simulations(self) -> int:
        return self.problem.simulations

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Penalised objective of each row of ``x`` (n, d) -> (n,)."""
        f = self.problem(x)
        _, g = objective_matrix(
            [self.problem.lookup(row)[1] for row in np.atleast_2d(x)], self.spec
        )
        return f + self.weight * np.clip(g, 0.0, None).sum(axis=1)
