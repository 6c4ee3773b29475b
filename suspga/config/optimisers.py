"""The optimisers' sections: ``objective``, ``ga``, and for NSGA-II ``objectives``,
``constraints`` and ``nsga2``."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from suspga.config.scenario import (
    MAX_GENERATIONS,
    MAX_POPULATION,
    GASpec,
)
from suspga.config.yaml_reader import Reader, number
from suspga.errors import InputError
from suspga.optim.driver import StopRules, default_stop
from suspga.optim.ga import MODES, GAParams, default_population, params_for
from suspga.optim.pareto_spec import ParetoSpec
from suspga.ride.objectives import (
    OBJECTIVES,
    PAPER_ALPHA,
    PAPER_LIMITS,
    PAPER_METRICS,
    Constraint,
    ObjectiveSpec,
)
from suspga.vehicles.base import Kind

MAX_WEIGHT = 1e9  # an objective weight or penalty factor; beyond, a typo


def read_objective(data: Any, file: str, kind: Kind) -> ObjectiveSpec:
    r = Reader(
        data, file, "objective", {"kind", "alpha", "limits", "metric", "weights", "constraints"}
    )
    paper = PAPER_METRICS <= set(kind.metrics)  # the report's objective needs its metrics
    objective_kind = r.choice("kind", list(OBJECTIVES), "paper" if paper else "metric")
    if objective_kind == "paper" and not paper:
        raise r.error(
            "kind",
            f"paper needs the metrics {', '.join(sorted(PAPER_METRICS))}; a {kind.name} "
            "has other metrics",
        )
    alpha = PAPER_ALPHA
    if r.has("alpha"):
        raw = r.raw("alpha")
        if not isinstance(raw, list) or len(raw) != 5:
            raise r.error("alpha", "must be a list of five numbers a1..a5")
        alpha = tuple(number(v, r, "alpha", minimum=0.0) for v in raw)
        if max(alpha) > MAX_WEIGHT:
            raise r.error(
                "alpha", f"{max(alpha):g} is beyond any weighting (at most {MAX_WEIGHT:g})"
            )
    lim = Reader(r.raw("limits", {}), file, "objective.limits", set(PAPER_LIMITS))
    limits = {k: lim.number(k, v, positive=True) for k, v in PAPER_LIMITS.items()}
    metric = r.choice("metric", list(kind.metrics), kind.default_metric)
    weights: dict[str, float] = {}
    if r.has("weights"):
        w = Reader(r.raw("weights"), file, "objective.weights", set(kind.metrics))
        weights = {k: w.number(k) for k in w.data}
        for k, value in weights.items():
            if abs(value) > MAX_WEIGHT:
                raise w.error(k, f"{value:g} is beyond any weighting (at most {MAX_WEIGHT:g})")
        if not weights:
            raise r.error("weights", "needs at least one metric")
    elif objective_kind == "weighted":
        raise r.error("weights", "missing (metric -> weight)")
    return ObjectiveSpec(
        kind=objective_kind,
        alpha=alpha,
        limits=limits,
        metric=metric,
        weights=weights,
        constraints=_constraints(r.raw("constraints", {}), file, "objective.constraints", kind),
    )


GA_KEYS = {
    "mode", "population", "generations", "seed", "q", "crossover_rate", "heuristic_share",
    "mutation_rate", "boundary_share", "uniform_share", "b", "elite", "offspring",
    "quadratic", "polish", "batch", "converge_rtol", "stall_generations", "stall_rtol",
    "model_rtol", "corners",
}  # fmt: skip


def _whole(r: Reader, key: str, default: int, *, minimum: int, maximum: int) -> int:
    value = r.number(key, float(default))
    if value != int(value) or not minimum <= value <= maximum:
        raise r.error(key, f"must be a whole number in [{minimum}, {maximum}], got {value:g}")
    return int(value)


def _offspring(r: Reader, default: int) -> int:
    """ga.offspring: 0 (generational) or 2 or more children per generation."""
    value = r.number("offspring", float(default))
    if value != int(value) or not (value == 0 or 2 <= value <= MAX_POPULATION):
        raise r.error(
            "offspring",
            f"must be 0 (generational) or a whole number in [2, {MAX_POPULATION}], got {value:g}",
        )
    return int(value)


def read_ga(data: Any, file: str, genes: int) -> GASpec:
    r = Reader(data, file, "ga", GA_KEYS)
    base = params_for(r.choice("mode", MODES, "suspga"))
    base = replace(base, population=default_population(base.mode, genes))
    rates = {}
    for key in (
        "q",
        "crossover_rate",
        "heuristic_share",
        "mutation_rate",
        "boundary_share",
        "uniform_share",
    ):
        value = r.number(key, getattr(base, key), minimum=0.0)
        if value > 1.0 or (key == "q" and value == 0.0):
            raise r.error(key, f"must be a probability in (0, 1], got {value:g}")
        rates[key] = value
    if rates["boundary_share"] + rates["uniform_share"] > 1.0:
        raise r.error("uniform_share", "boundary_share + uniform_share must not exceed 1")
    population = _whole(r, "population", base.population, minimum=2, maximum=MAX_POPULATION)
    params = GAParams(
        mode=base.mode,
        population=population,
        generations=_whole(r, "generations", base.generations, minimum=1, maximum=MAX_GENERATIONS),
        b=r.number("b", base.b, positive=True),
        elite=_whole(r, "elite", base.elite, minimum=0, maximum=population - 1),
        offspring=_offspring(r, base.offspring),
        quadratic=r.flag("quadratic", base.quadratic),
        polish=r.flag("polish", base.polish),
        corners=r.flag("corners", base.corners),
        batch=_whole(r, "batch", base.batch, minimum=0, maximum=MAX_POPULATION),
        **rates,
    )
    defaults = default_stop(base.mode, genes)
    stop = StopRules(
        converge_rtol=r.number("converge_rtol", defaults.converge_rtol, minimum=0.0),
        stall_generations=_whole(
            r, "stall_generations", defaults.stall_generations, minimum=0, maximum=MAX_GENERATIONS
        ),
        stall_rtol=r.number("stall_rtol", defaults.stall_rtol, minimum=0.0),
        model_rtol=r.number("model_rtol", defaults.model_rtol, minimum=0.0),
    )
    seed = _whole(r, "seed", 0, minimum=0, maximum=2**63 - 1)
    return GASpec(params=params, seed=seed, stop=stop)


ALGORITHMS = ("ga", "nsga2")
NSGA2_KEYS = {"population", "generations", "seed", "eta_crossover", "eta_mutation", "reference"}


def _constraints(data: Any, file: str, key: str, kind: Kind) -> tuple[Constraint, ...]:
    """``metric: {min: ..., max: ...}`` bounds."""
    cons = Reader(data, file, key, set(kind.metrics))
    constraints = []
    for metric in cons.data:
        bound = Reader(cons.raw(metric), file, cons.sub(metric), {"min", "max"})
        low = bound.number("min") if bound.has("min") else None
        high = bound.number("max") if bound.has("max") else None
        if low is None and high is None:
            raise cons.error(metric, "needs min, max or both")
        if low is not None and high is not None and low > high:
            raise cons.error(metric, f"min {low:g} is above max {high:g}")
        constraints.append(Constraint(metric, low, high))
    return tuple(constraints)


def read_pareto(top: Reader, file: str, kind: Kind) -> ParetoSpec:
    """The ``objectives``, ``constraints`` and ``nsga2`` sections of an NSGA-II study."""
    raw = top.raw("objectives")
    if raw is None:
        raise top.error("objectives", "missing (a list of metrics to minimise)")
    if not isinstance(raw, list) or len(raw) < 2:
        raise top.error("objectives", "must be a list of at least two metric names")
    for i, name in enumerate(raw):
        if not isinstance(name, str) or name not in kind.metrics:
            raise InputError(
                f"not a {kind.name} metric: {name!r} (metrics: {', '.join(kind.metrics)})"[:300],
                file=file,
                key=f"objectives[{i}]",
            )
    if len(set(raw)) != len(raw):
        raise top.error("objectives", "names a metric twice")
    constraints = _constraints(top.raw("constraints", {}), file, "constraints", kind)
    r = Reader(top.raw("nsga2", {}), file, "nsga2", NSGA2_KEYS)
    reference = None
    if r.has("reference"):
        ref = r.raw("reference")
        if not isinstance(ref, list) or len(ref) != len(raw):
            raise r.error("reference", f"must be a list of {len(raw)} numbers, one per objective")
        reference = tuple(number(v, r, "reference", positive=True) for v in ref)
    defaults = ParetoSpec(objectives=tuple(raw))
    return ParetoSpec(
        objectives=tuple(raw),
        constraints=tuple(constraints),
        population=_whole(r, "population", defaults.population, minimum=4, maximum=MAX_POPULATION),
        generations=_whole(
            r, "generations", defaults.generations, minimum=1, maximum=MAX_GENERATIONS
        ),
        seed=_whole(r, "seed", 0, minimum=0, maximum=2**63 - 1),
        eta_crossover=r.number("eta_crossover", defaults.eta_crossover, positive=True),
        eta_mutation=r.number("eta_mutation", defaults.eta_mutation, positive=True),
        reference=reference,
    )
