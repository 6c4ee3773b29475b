"""Runs an ask/tell optimiser to a stop, with callbacks for progress and logging."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from suspga.optim.ga import GAParams, GAState, GeneticAlgorithm, children, is_wide
from suspga.optim.polish import (
    compass_certifies,
    compass_search,
    edge_search,
    on_edge,
    other_starts,
)
from suspga.optim.problem import CachedObjective
from suspga.optim.termination import (
    Converged,
    GenerationStats,
    MaxGenerations,
    Stalled,
    StopRule,
    first_reason,
    population_stats,
)

# a wide batch's stall window: as many generations as hold this many children (the
# narrow GA's window before its polish stepped across genes: 20 generations of 2), but
# at least MIN_STALL_GENERATIONS, the last of them a polish round where one round
# certifies the best (run_ga; measured: docs/optimisation.md)
WIDE_STALL_CHILDREN, MIN_STALL_GENERATIONS = 40, 2


@dataclass(frozen=True)
class StopRules:
    """Which stopping rules a GA run uses (defaults in one place).

    Attributes:
        converge_rtol: the report's convergence test, tol = rtol * |best|; 0 disables.
        stall_generations: stop after this many generations without improvement; 0 disables.
        stall_rtol: what counts as improvement, relative to |best|.
        model_rtol: stop when the quadratic fit to the population
            (``GeneticAlgorithm.quadratic``) predicts every fitted design when fitted
            without it and predicts no gain over the best, both within
            model_rtol * |best| (``QuadraticFit.confirms``): the population has
            converged on a smooth minimum and the stall window would only confirm it;
            the polish then checks at its finest step only. 0 disables.
    """

    converge_rtol: float = 0.0
    stall_generations: int = 10
    stall_rtol: float = 1e-5
    model_rtol: float = 0.0

    def rules(
        self, max_generations: int, wide_children: int = 0, checked: bool = False
    ) -> list[StopRule]:
        """The rules for a run of ``max_generations``.

        Args:
            max_generations: the generation limit.
            wide_children: a wide generation's children W (``ga.is_wide``; 0: a
                narrow GA): the stall window then spans WIDE_STALL_CHILDREN children,
                ⌈40 / W⌉ generations, but no fewer than MIN_STALL_GENERATIONS (nor
                more than ``stall_generations``).
            checked: the run checks a stall with one round of its polish
                (:func:`run_ga`): that round is the window's last generation, so the
                rule fires one generation sooner (but after one at least).
        """
        rules: list[StopRule] = [MaxGenerations(max_generations)]
        if self.converge_rtol > 0:
            rules.append(Converged(self.converge_rtol))
        if self.stall_generations > 0:
            window = self.stall_generations
            if wide_children > 0:
                wide = math.ceil(WIDE_STALL_CHILDREN / wide_children)
                window = min(window, max(MIN_STALL_GENERATIONS, wide))
            if checked:
                window = max(1, window - 1)
            rules.append(Stalled(window, self.stall_rtol))
        return rules


# gaot: the report's convergence test; suspga: stall, because with a small
# population the convergence test fires on a collapsed, not a converged, population
# (docs/optimisation.md has the measurements)
STOP_DEFAULTS = {
    "gaot": StopRules(converge_rtol=1e-3, stall_generations=0),
    "suspga": StopRules(converge_rtol=0.0, stall_generations=12, model_rtol=1e-5),
}
STALL_PER_GENE = 6  # suspga's stall window: 6 generations a gene, the two genes' 12 at least


def default_stop(mode: str, genes: int) -> StopRules:
    """The mode's stopping rules for ``genes`` free genes: gaot's as the report's;
    suspga's stall window grows with the genes as its population does
    (``ga.default_population``), STALL_PER_GENE generations a gene and no fewer than
    for two (12 for two genes, 24 for four, 36 for six): a narrow generation breeds two
    children whatever the genes, and a window of 12 (24 children) stopped four-gene
    studies short of their optimum (docs/optimisation.md)."""
    base = STOP_DEFAULTS[mode]
    if mode != "suspga":
        return base
    return replace(base, stall_generations=max(base.stall_generations, STALL_PER_GENE * genes))


POLISH_STEP, POLISH_MIN_STEP = 0.02, 0.001  # of each gene's range (GAParams.polish)
POLISH_DIAGONALS = True  # the polish also steps across gene pairs (compass_search)
EDGE_MIN_STEP = 1e-4  # the edge search's last trust radius, of each gene's range
EDGE_WIDE = 0.2  # the edge search's wide trust radius, of each gene's range
# a run the user or a budget cut short ends where it stopped, unpolished
POLISHED_STOPS = ("stalled", "converged", "model_converged", "max_generations")


@dataclass(frozen=True)
class GAResult:
    """Outcome of a GA run.

    Attributes:
        best: (d,) best genes found.
        objective: their objective.
        history: per generation statistics, generation 0 first.
        stop_reason: why it stopped.
        evaluations: evaluations requested.
        simulations: rollouts run.
        rounds: sequential evaluation rounds (calls that simulated anything).
        batch: the batch width W the run was made for (``GAParams.batch``).
        wall_s: wall time, s.
    """

    best: np.ndarray
    objective: float
    history: tuple[GenerationStats, ...]
    stop_reason: str
    evaluations: int
    simulations: int
    rounds: int
    batch: int
    wall_s: float


def run_ga(
    problem: CachedObjective,
    params: GAParams,
    rng: np.random.Generator,
    *,
    stop: StopRules = StopRules(),
    extra_rules: Sequence[StopRule] = (),
    on_generation: Sequence[Callable[[GenerationStats, GeneticAlgorithm], None]] = (),
    clock: Callable[[], float] = time.perf_counter,
    resume: tuple[GAState, Sequence[GenerationStats]] | None = None,
) -> GAResult:
    """Runs the GA until a stopping rule fires, then polishes its best design.

    A wide run whose polish certifies the best in one round (``compass_certifies``:
    every direction at four step lengths in one batch) checks each stall with that
    round: the stall window is one generation shorter, the round is logged as a
    polish generation, and the run ends there if the round improves the best by no
    more than ``stop.stall_rtol`` (it was the polish), else the GA goes on with the
    design it found. So a converged wide run costs one round less and a run that
    stalled short of a minimum is not stopped there.

    Args:
        problem: the cached objective over the design space.
        params: GA settings.
        rng: the run's random stream.
        stop: the standard stopping rules.
        extra_rules: more rules, checked after the standard ones (e.g. a target).
        on_generation: called after every generation with its statistics and the GA.
        clock: time source (seconds).
        resume: a snapshot and the history up to it, to continue a run; the problem's
            cache and counters must hold that run's evaluations (``CachedObjective.preload``).

    Returns:
        The best design, its objective, the trace and the counts.
    """
    ga = GeneticAlgorithm(problem.space.low, problem.space.high, params, rng)
    wide_children = children(params) if is_wide(params) else 0
    # a batch in which one polish round certifies the best checks each stall with it
    checked = bool(
        params.polish
        and wide_children
        and stop.stall_generations > 0
        and compass_certifies(problem.space.dim, params.batch, POLISH_DIAGONALS)
    )
    rules = [*stop.rules(params.generations, wide_children, checked), *extra_rules]
    history: list[GenerationStats] = []
    start = clock()

    def record(polish: bool = False) -> None:
        """Appends the generation just made to the history and reports it."""
        best, mean, std = population_stats(ga.objective)
        stats = GenerationStats(
            generation=ga.generation,
            best=best,
            mean=mean,
            std=std,
            evaluations=problem.evaluations,
            simulations=problem.simulations,
            elapsed_s=clock() - start,
            polish=polish,
            rounds=problem.rounds,
        )
        history.append(stats)
        for callback in on_generation:
            callback(stats, ga)

    def verdict() -> str | None:
        """Why the run stops after the generation just recorded (None: it goes on). A
        stall is first checked by the polish's first round, logged as a generation,
        which ends the run if it improves nothing."""
        reason = first_reason(rules, history) or _model_converged(ga, stop.model_rtol)
        if reason == "stalled" and checked:
            ga.adopt(*_polish(problem, params.batch, *ga.best, step=POLISH_STEP, rounds=1))
            record(polish=True)
            reason = _after_check(rules, history, stop.stall_rtol)
        return reason

    reason = None
    if resume is not None:
        state, previous = resume
        ga.restore(state)
        history = list(previous)
        start -= history[-1].elapsed_s
        if history[-1].polish:  # a polish round: it ended the run, unless a check improved
            before = first_reason(rules, history[:-1])
            reason = before or "model_converged"
            if checked and before == "stalled":
                reason = _after_check(rules, history, stop.stall_rtol)
        else:
            reason = verdict()
    while reason is None:
        x = ga.ask()
        ga.tell(problem(x))
        record()
        reason = verdict()
    best_x, best_f = ga.best
    polished = bool(history) and history[-1].polish
    if params.polish and reason in POLISHED_STOPS and np.isfinite(best_f) and not polished:
        # logged as one more generation, so that the log's counts are the run's
        step = POLISH_MIN_STEP if reason == "model_converged" else POLISH_STEP
        # the generation limit bounds the polish too: at most the simulations the
        # limit allows the GA itself, so a short run stays short
        best_x, best_f = _final_polish(problem, params.batch, best_x, best_f, step,
                                       _budget(history, params))  # fmt: skip
        ga.adopt(best_x, best_f)
        record(polish=True)
    return GAResult(
        best=best_x,
        objective=best_f,
        history=tuple(history),
        stop_reason=reason,
        evaluations=problem.evaluations,
        simulations=problem.simulations,
        rounds=problem.rounds,
        batch=params.batch,
        wall_s=clock() - start,
    )


def _polish(
    problem: CachedObjective,
    batch: int,
    x: np.ndarray,
    f: float,
    *,
    step: float,
    rounds: int | None = None,
    max_simulations: int | None = None,
    until: Callable[[np.ndarray], bool] | None = None,
) -> tuple[np.ndarray, float]:
    """The GA's polish from (x (d,), f): a compass search from ``step`` down to
    POLISH_MIN_STEP of each gene's range, in batches of the run's width, at most
    ``rounds`` rounds (None: to its end) and ``max_simulations`` new designs, ended
    early by a move onto a design for which ``until`` holds."""
    return compass_search(
        problem,
        x,
        f,
        step=step,
        min_step=POLISH_MIN_STEP,
        width=max(1, batch),
        diagonals=POLISH_DIAGONALS,
        rounds=rounds,
        max_simulations=max_simulations,
        until=until,
    )


def _final_polish(
    problem: CachedObjective, batch: int, x: np.ndarray, f: float, step: float, budget: int
) -> tuple[np.ndarray, float]:
    """The polish after the stop, at most ``budget`` new simulations. Off every
    constraint's edge (``polish.on_edge``), the compass from ``step``, handing over to
    the edge search as soon as it reaches an edge (the compass's axes and diagonals
    leave an edge where it curves, and the penalty's cliff refuses them). On an edge,
    the edge search, which follows it, then the compass at its finest step from its end
    (the edge search again if that moves along the edge); then, since an edge can hold
    other local minima, the edge search from the run's best designs elsewhere
    (``polish.other_starts``), each an equal share of a budget of their own as large as
    the polish's, the best answer kept."""
    first = problem.simulations

    def left() -> int:
        return budget - (problem.simulations - first)

    def edge(x: np.ndarray, f: float, spare: int) -> tuple[np.ndarray, float]:
        return edge_search(problem, x, f, step=POLISH_STEP, min_step=EDGE_MIN_STEP,
                           max_simulations=spare, wide=EDGE_WIDE)  # fmt: skip

    if not on_edge(problem, x):
        x, f = _polish(problem, batch, x, f, step=step, max_simulations=left(),
                       until=lambda x: on_edge(problem, x))  # fmt: skip
        if not on_edge(problem, x):
            return x, f
    x, f = edge(x, f, left())
    x_compass, f_compass = _polish(problem, batch, x, f, step=POLISH_MIN_STEP,
                                   max_simulations=left())  # fmt: skip
    if f_compass < f:
        x, f = x_compass, f_compass
        if on_edge(problem, x):
            x, f = edge(x, f, left())
    if on_edge(problem, x):
        second = problem.simulations
        starts = other_starts(problem, x)
        for i, start in enumerate(starts):
            spare = (budget - (problem.simulations - second)) // (len(starts) - i)
            if spare <= 0:
                break
            x_edge, f_edge = edge(start, float(problem(start[None])[0]), spare)
            if f_edge < f:
                x, f = x_edge, f_edge
    return x, f


def _budget(history: Sequence[GenerationStats], params: GAParams) -> int:
    """The simulations a run's generation limit allows: its initial population's and
    every generation's children (``children``)."""
    return history[0].simulations + params.generations * children(params)


def _after_check(
    rules: Sequence[StopRule], history: Sequence[GenerationStats], rtol: float
) -> str | None:
    """The stop reason after a stall's check (the last of ``history``): ``"stalled"``
    if it improved on the generation before it by no more than ``rtol`` * |best| (the
    stall rule over one generation: it was then the polish), else whatever the rules
    say of it (the run goes on, None, unless one stops it)."""
    return Stalled(1, rtol).check(history) or first_reason(rules, history)


def _model_converged(ga: GeneticAlgorithm, rtol: float) -> str | None:
    """``"model_converged"`` when the quadratic fit confirms the best (StopRules.model_rtol)."""
    if rtol <= 0 or not ga.params.quadratic:
        return None
    fit = ga.quadratic()
    return "model_converged" if fit is not None and fit.confirms(rtol) else None
