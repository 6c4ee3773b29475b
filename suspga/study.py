"""A design study: evaluator + cached problem + GA or NSGA-II + run log, wired together.

This is the one place where the optimiser meets the log: the log is a listener
on the cached objective (every individual) and a per-generation callback
(statistics, flush, the best design's response whenever the best improves).
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from suspga.config.scenario import Scenario
from suspga.errors import InputError
from suspga.log.reader import RunRecord
from suspga.log.writer import RunLog
from suspga.optim.baselines import local_search
from suspga.optim.driver import GAResult, StopRules, run_ga
from suspga.optim.ga import GAParams, GAState, GeneticAlgorithm
from suspga.optim.pareto import FrontStats, ParetoResult, Penalised, run_nsga2
from suspga.optim.pareto_spec import ParetoSpec
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.optim.termination import GenerationStats, StopRequest, StopRule
from suspga.ride.objectives import design_parts
from suspga.sim.evaluation import Evaluator
from suspga.sim.executors import make_executor
from suspga.vehicles.base import Responses


@dataclass(frozen=True)
class StudyResult:
    """A finished GA study.

    Attributes:
        result: the GA's result.
        design: the best design, gene name -> value.
        metrics: its metrics (and objective).
        failure: its failure reason, if any.
        log_path: the MCAP log, if one was written.
    """

    result: GAResult
    design: dict[str, float]
    metrics: dict[str, float]
    failure: str | None
    log_path: Path | None


def run_study(
    scen: Scenario,
    params: GAParams,
    seed: int,
    *,
    stop: StopRules,
    threads: int | None = None,
    log_path: Path | None = None,
    argv: Sequence[str] = (),
    on_generation: Sequence[Callable[[GenerationStats, GeneticAlgorithm], None]] = (),
    extra_rules: Sequence[StopRule] = (),
    resume_from: RunRecord | None = None,
    executor: str = "local",
    stop_request: StopRequest | None = None,
) -> StudyResult:
    """Runs the GA on a scenario, logging to ``log_path`` if given.

    Args:
        scen: the scenario.
        params: GA settings.
        seed: seed of the run's random stream.
        stop: stopping rules.
        threads: rollout threads (None: all cores).
        log_path: MCAP file to write, or None for no log.
        argv: the command line, for the log's metadata.
        on_generation: more per-generation callbacks (progress display).
        extra_rules: more stopping rules (a signal's stop request).
        resume_from: a previous run's log to continue from its last completed generation;
            the new log then holds that run's generations too.
        executor: where populations are evaluated (``local``, ``dask-local:N``,
            ``dask://HOST:PORT``); responses for the log are always simulated locally.
        stop_request: the run's stop request, for a generation too long to finish
            (the local evaluator raises ``RunStopped`` once it is overdue).

    Returns:
        The result. A KeyboardInterrupt propagates after the log is finished.
    """

    def settings(width: int) -> dict:
        # the GA's batch: the executor's width unless the settings fix it
        return {
            "ga": replace(params, batch=params.batch or width),
            "stop": stop,
            "threads": threads,
        }

    with _session(scen, threads, executor, log_path, seed, argv, settings, stop_request) as session:
        evaluator, space, problem, log, resolved = session
        resume = None
        if resume_from is not None:
            resume = _restore(resume_from, problem, space)
            if log is not None:
                log.carry_over(resume_from, resume[0].generation)
        callbacks = list(on_generation)
        if log is not None:
            callbacks.insert(0, _log_generation(log, evaluator, space))
        result = run_ga(
            problem,
            resolved["ga"],
            np.random.default_rng(seed),
            stop=stop,
            on_generation=callbacks,
            extra_rules=extra_rules,
            resume=resume,
        )
        if log is not None:
            _log_final(log, evaluator, space, result)
        best = space.design(result.best)
        _, metrics, failure = problem.lookup(result.best)
    return StudyResult(result, best, metrics, failure, log_path)


@contextlib.contextmanager
def _session(
    scen: Scenario,
    threads: int | None,
    executor: str,
    log_path: Path | None,
    seed: int,
    argv: Sequence[str],
    settings: Callable[[int], dict],
    stop_request: StopRequest | None = None,
) -> Iterator[tuple[Evaluator, DesignSpace, CachedObjective, RunLog | None, dict]]:
    """An optimisation's evaluator, executor, cached problem, (optional) log and
    resolved settings, every individual going to the log; all are closed on the way
    out, whatever happens. ``settings(width)`` resolves the run's settings for the
    executor's width (designs it evaluates at once); the log's metadata records them."""
    with Evaluator(scen, threads=threads, stop=stop_request) as evaluator:
        pool = make_executor(executor, scen, evaluator)
        space = DesignSpace.from_genes(scen.genes)
        problem = CachedObjective(pool.evaluate, space, parts=design_parts(scen.objective))
        log = None
        try:
            resolved = settings(pool.width)
            if log_path is not None:
                log = RunLog(log_path, scen, seed=seed, argv=argv, settings=resolved)
                problem.listeners.append(log.individuals)
            yield evaluator, space, problem, log, resolved
        finally:
            if log is not None:
                log.close()
            if pool is not evaluator:
                pool.close()


def _restore(
    record: RunRecord, problem: CachedObjective, space: DesignSpace
) -> tuple[GAState, list[GenerationStats]]:
    """The GA state, history, cache and counters at a log's last completed generation."""
    last_completed(record)
    last = record.states[-1]
    history = _restore_cache(record, problem, space, last["generation"])
    state = GAState(
        generation=last["generation"],
        population=np.array(last["population"], dtype=float),
        objective=np.array([_number(v) for v in last["objective"]]),
        rng_state=json.loads(last["rng_state"]),
    )
    return state, history


def last_completed(record: RunRecord) -> int:
    """A log's last completed generation, where a resume continues: the GA's last
    logged state, NSGA-II's last generation with its front and statistics both in.

    Raises:
        InputError: the log holds no completed generation.
    """
    if record.fronts or "nsga2" in record.metadata.get("settings", ""):
        fronts = {f["generation"] for f in record.fronts}
        done = [g["generation"] for g in record.generations if g["generation"] in fronts]
    else:
        done = [s["generation"] for s in record.states]
    if not done:
        raise InputError(
            "the log holds no completed generation to resume from", file=str(record.path)
        )
    return max(done)


def _number(v: float | None) -> float:
    return float("inf") if v is None else float(v)


def _restore_cache(
    record: RunRecord, problem: CachedObjective, space: DesignSpace, upto: int
) -> list[GenerationStats]:
    """Loads a log's designs of generations 0..upto and its counters at ``upto`` into
    the problem; returns the statistics of those generations."""
    generations = [g for g in record.generations if g["generation"] <= upto]
    if [g["generation"] for g in generations] != list(range(upto + 1)):
        raise InputError("the log's generations are incomplete", file=str(record.path))
    try:
        entries = [
            (
                np.array([i["genes"][n] for n in space.names], dtype=float),
                _number(i["objective"]),
                {k: (float("nan") if v is None else float(v)) for k, v in i["metrics"].items()},
                i["failure"],
            )
            for i in record.individuals
            if i["generation"] <= upto
        ]
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(
            f"the log's designs are unreadable ({exc})", file=str(record.path)
        ) from None
    problem.preload(
        entries,
        evaluations=generations[-1]["evaluations"],
        simulations=generations[-1]["simulations"],
        rounds=int(generations[-1].get("rounds", 0)),
    )
    return [
        GenerationStats(
            g["generation"],
            _number(g["best"]),
            _number(g["mean"]),
            _number(g["std"]),
            g["evaluations"],
            g["simulations"],
            g["elapsed_s"],
            bool(g.get("polish", False)),
            int(g.get("rounds", 0)),
        )
        for g in generations
    ]


def _log_generation(log: RunLog, evaluator: Evaluator, space: DesignSpace):
    def callback(stats: GenerationStats, ga: GeneticAlgorithm) -> None:
        best_x, _ = ga.best
        log.state(ga.snapshot(), stats.elapsed_s)
        if log.generation(stats, best_x):
            design = space.design(best_x)
            responses = _responses_of(evaluator, design)
            log.response(
                "/suspga/response/improvement",
                responses,
                0,
                design,
                generation=stats.generation,
                label="improvement",
                road=evaluator.road,
            )

    return callback


def _responses_of(evaluator: Evaluator, design: dict[str, float]) -> Responses:
    """A design's responses: kept from its evaluation when it was the last call's best
    (always so for a new best on the local executor), else simulated here."""
    if evaluator.last_best is not None and evaluator.last_best[0] == design:
        return evaluator.last_best[1]
    return evaluator.responses([design])


def _log_final(log: RunLog, evaluator: Evaluator, space: DesignSpace, result: GAResult) -> None:
    best = space.design(result.best)
    kind = evaluator.scenario.kind
    others = kind.comparison_designs(best, space.design(space.low), space.design(space.high))
    generation = result.history[-1].generation
    runs = {"best": _responses_of(evaluator, best)}
    if others:
        comparison = evaluator.responses([others["harder"], others["softer"]])
        runs |= {"harder": comparison.row(0), "softer": comparison.row(1)}
    designs = {"best": best, **others}
    for label, responses in runs.items():
        log.response(
            f"/suspga/response/{label}",
            responses,
            0,
            designs[label],
            generation=generation,
            label=label,
            road=evaluator.road,
        )
    log.replay(runs["best"], 0, evaluator.road, evaluator.scenario.parameters(best))
    log.attach_best(best)


@dataclass(frozen=True)
class ParetoStudyResult:
    """A finished NSGA-II study.

    Attributes:
        result: NSGA-II's result (front, history, counts).
        front: per front point, {"design": genes, "objectives": metric -> value}.
        weighted: the scenario's single objective's optimum (``objective`` section,
            the report's weighted sum for the quarter car) under the front's
            constraints, polished from the front's best point by the local optimiser:
            {"design", "objectives", "objective", "simulations"}; None if the study
            stopped early.
        best: the study's one design: the weighted optimum, or (stopped before it)
            the front point with the lowest single objective, or (an empty front: no
            feasible design) the lowest objective of the run: {"design", "objective",
            "metrics", "failure", "feasible"}.
        log_path: the MCAP log, if one was written.
    """

    result: ParetoResult
    front: list[dict]
    weighted: dict | None
    best: dict
    log_path: Path | None


def run_pareto_study(
    scen: Scenario,
    spec: ParetoSpec,
    *,
    threads: int | None = None,
    log_path: Path | None = None,
    argv: Sequence[str] = (),
    on_generation: Sequence[Callable[[FrontStats], None]] = (),
    stop_requested: Callable[[], str | None] = lambda: None,
    executor: str = "local",
    resume_from: RunRecord | None = None,
    stop_request: StopRequest | None = None,
) -> ParetoStudyResult:
    """Runs NSGA-II on a scenario (``algorithm: nsga2``), logging to ``log_path`` if given.

    The arguments are those of :func:`run_study`; ``spec`` holds the objectives,
    constraints, population, generations and seed. After the front, the scenario's
    single objective is minimised from the front's best point (L-BFGS-B, its
    simulations counted apart) so that the weighted-sum optimum can be set beside it.
    ``resume_from``: a previous run's log, continued from its last completed
    generation (replayed from the log's designs, then run on); the new log holds that
    run's generations too.
    """
    settings = {"nsga2": spec, "threads": threads}
    with _session(
        scen, threads, executor, log_path, spec.seed, argv, lambda width: settings, stop_request
    ) as session:
        evaluator, space, problem, log, _ = session
        replay: list[GenerationStats] = []
        if resume_from is not None:
            replay = _restore_cache(resume_from, problem, space, last_completed(resume_from))
            if log is not None:
                log.carry_over(resume_from, replay[-1].generation)
        callbacks = list(on_generation)
        if log is not None:
            callbacks.insert(0, lambda entry: log.front(entry, spec.objectives))
        result = run_nsga2(
            problem,
            spec,
            np.random.default_rng(spec.seed),
            on_generation=callbacks,
            stop_requested=stop_requested,
            resume=replay,
        )
        front = [
            {
                "design": space.design(x),
                "objectives": dict(zip(spec.objectives, map(float, f), strict=True)),
            }
            for x, f in zip(result.genes, result.objectives, strict=True)
        ]
        weighted = None
        if result.stop_reason == "max_generations" and len(result.genes):
            weighted = _weighted_optimum(problem, space, result, spec)
        best = _pareto_best(problem, space, result, weighted)
        if log is not None:
            log.final_front(result, spec.objectives, weighted)
            if len(result.genes):
                best = best["design"]
                responses = _responses_of(evaluator, best)
                log.response(
                    "/suspga/response/best",
                    responses,
                    0,
                    best,
                    generation=result.history[-1].stats.generation,
                    label="best",
                    road=evaluator.road,
                )
                log.replay(responses, 0, evaluator.road, scen.parameters(best))
                log.attach_best(best)
    return ParetoStudyResult(
        result, front, weighted, _pareto_best(problem, space, result, weighted), log_path
    )


def _pareto_best(
    problem: CachedObjective, space: DesignSpace, result: ParetoResult, weighted: dict | None
) -> dict:
    """The NSGA-II study's one design (``ParetoStudyResult.best``)."""
    if weighted is not None:
        x, feasible = np.array([weighted["design"][n] for n in space.names]), True
    elif len(result.genes):
        scalar = [problem.lookup(g)[0] for g in result.genes]
        x, feasible = result.genes[int(np.argmin(scalar))], True
    else:
        x, feasible = problem.best(), False
    objective, metrics, failure = problem.lookup(x)
    return {
        "design": space.design(x),
        "objective": objective,
        "metrics": metrics,
        "failure": failure,
        "feasible": feasible,
    }


def _weighted_optimum(
    problem: CachedObjective, space: DesignSpace, result: ParetoResult, spec: ParetoSpec
) -> dict:
    """The single objective's optimum under the front's constraints, polished from the
    front's best point."""
    scalar = [problem.lookup(x)[0] for x in result.genes]
    start = result.genes[int(np.argmin(scalar))]
    before = problem.simulations
    polished = local_search(Penalised(problem, spec), start)
    objective, metrics, _ = problem.lookup(polished.best)
    return {
        "design": space.design(polished.best),
        "objectives": {name: metrics[name] for name in spec.objectives},
        "objective": objective,
        "simulations": problem.simulations - before,
    }
