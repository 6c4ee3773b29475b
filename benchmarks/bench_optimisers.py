"""Simulations needed to get within 0.5 % of the true optimum (a benchmark, not a test).

On the report's stand-in road (scenarios/paper_pa42.yaml) by default. The true
optimum comes from the landscape (grid + local polish) on the same evaluator.
Every method runs on a fresh evaluation cache per seed and is stopped the moment
its best-so-far objective is within 0.5 % of the optimum; the count is the number
of distinct designs simulated by then (requested evaluations are printed too).

Methods: this GA in ``gaot`` mode and with suspga's defaults, pymoo's GA, CMA-ES
(``cma``), the local optimiser (L-BFGS-B from a random start per seed) and random
search. Needs the ``bench`` extra: ``pip install -e '.[bench]'``.

Run: python benchmarks/bench_optimisers.py [SCENARIO] [--seeds 20] [--grid 41] [--budget 3000]
         [--methods NAME ...] [--ga KEY=VALUE ...]   (e.g. --ga offspring=0 population=10)
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from suspga import config
from suspga.optim.baselines import local_search, random_search
from suspga.optim.driver import STOP_DEFAULTS, run_ga
from suspga.optim.ga import params_for
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.sim.evaluation import Evaluator

ROOT = Path(__file__).resolve().parent.parent


class Done(Exception):
    """Raised from the evaluation listener to stop a method."""


class Tracker:
    """Listener: stops the method when the best is within rtol of f*, or at the budget."""

    def __init__(self, problem: CachedObjective, target: float, budget: int):
        self.problem, self.target, self.budget = problem, target, budget
        self.hit: tuple[int, int] | None = None

    def __call__(self, records) -> None:
        if min(r.objective for r in records) <= self.target:
            self.hit = (self.problem.simulations, self.problem.evaluations)
            raise Done
        if self.problem.simulations >= self.budget:
            raise Done


def run_pymoo(problem: CachedObjective, seed: int, budget: int) -> None:
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    space = problem.space

    class Wrapped(Problem):
        def __init__(self):
            super().__init__(n_var=space.dim, n_obj=1, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = problem(space.denormalise(x))

    minimize(
        Wrapped(),
        GA(pop_size=20, eliminate_duplicates=True),
        ("n_evals", budget * 4),
        seed=seed,
        verbose=False,
    )


def run_cma(problem: CachedObjective, seed: int, budget: int) -> None:
    import cma

    space = problem.space
    rng = np.random.default_rng(seed)
    es = cma.CMAEvolutionStrategy(
        rng.random(space.dim), 0.3, {"bounds": [0.0, 1.0], "seed": seed + 1, "verbose": -9}
    )
    while not es.stop():
        u = np.array(es.ask())
        es.tell(list(u), list(problem(space.denormalise(u))))
    # restart from the best if it stopped early (rare within the budget)
    while True:
        es = cma.CMAEvolutionStrategy(
            rng.random(space.dim),
            0.3,
            {"bounds": [0.0, 1.0], "seed": int(rng.integers(1 << 30)), "verbose": -9},
        )
        while not es.stop():
            u = np.array(es.ask())
            es.tell(list(u), list(problem(space.denormalise(u))))


def run_local(problem: CachedObjective, seed: int, budget: int) -> None:
    rng = np.random.default_rng(seed)
    while True:  # restarts from new random points until the budget ends
        local_search(problem, problem.space.denormalise(rng.random(problem.space.dim)))


def run_random(problem: CachedObjective, seed: int, budget: int) -> None:
    random_search(problem, np.random.default_rng(seed), budget=budget * 10)


GA_OVERRIDES: dict[str, float] = {}  # --ga KEY=VALUE, for suspga mode


def ga_runner(mode: str) -> Callable[[CachedObjective, int, int], None]:
    def run(problem: CachedObjective, seed: int, budget: int) -> None:
        rng = np.random.default_rng(seed)
        extra = GA_OVERRIDES if mode == "suspga" else {}
        params = params_for(mode, **{"generations": max(100, budget), **extra})
        stop = dataclasses.replace(STOP_DEFAULTS[mode], converge_rtol=0.0, stall_generations=0)
        run_ga(problem, params, rng, stop=stop)

    return run


METHODS = {
    "GA, suspga defaults": ga_runner("suspga"),
    "GA, gaot mode (report)": ga_runner("gaot"),
    "pymoo GA": run_pymoo,
    "CMA-ES": run_cma,
    "local L-BFGS-B": run_local,
    "random search": run_random,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--grid", type=int, default=41)
    parser.add_argument("--budget", type=int, default=3000, help="simulations per run, at most")
    parser.add_argument("--rtol", type=float, default=0.005)
    parser.add_argument("--methods", nargs="*", default=list(METHODS))
    parser.add_argument(
        "--ga",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="suspga-mode GA settings to try, e.g. offspring=0 population=10",
    )
    args = parser.parse_args()
    for item in args.ga:
        key, value = item.split("=")
        kind = type(getattr(params_for("suspga"), key))
        GA_OVERRIDES[key] = value.lower() == "true" if kind is bool else kind(value)

    scen = config.load(args.scenario)
    path = Path(args.scenario).resolve()
    recorded = path.parent / "truth.json"  # a suite problem's (benchmarks/make_truth.py)
    with Evaluator(scen) as ev:
        space = DesignSpace.from_genes(scen.genes)
        t0 = time.perf_counter()
        if recorded.exists() and path.stem in json.loads(recorded.read_text()):
            entry = json.loads(recorded.read_text())[path.stem]
            f_star, where = entry["objective"], entry["design"]
            source = "truth.json"
        else:
            truth = landscape(CachedObjective(ev.evaluate, space), grid=args.grid)
            f_star, where = truth.optimum_objective, space.design(truth.optimum)
            source = f"grid {args.grid}, {time.perf_counter() - t0:.0f} s"
        print(
            f"{scen.name}: optimum {where} objective {f_star:.6g} "
            f"({source}); target "
            f"<= {f_star * (1 + args.rtol):.6g}, budget {args.budget} simulations, "
            f"{args.seeds} seeds\n",
            flush=True,
        )
        print(
            f"{'method':<26} {'median sims':>11} {'median evals':>12} {'reached':>8} "
            f"{'sims (min-max)':>15} {'wall':>6}",
            flush=True,
        )
        for name in args.methods:
            sims, evals = [], []
            t0 = time.perf_counter()
            for seed in range(args.seeds):
                problem = CachedObjective(ev.evaluate, space)
                tracker = Tracker(problem, f_star * (1 + args.rtol), args.budget)
                problem.listeners.append(tracker)
                try:
                    METHODS[name](problem, seed, args.budget)
                except Done:
                    pass
                hit = tracker.hit or (np.inf, np.inf)
                sims.append(hit[0])
                evals.append(hit[1])
            sims, evals = np.array(sims, float), np.array(evals, float)
            ok = np.isfinite(sims)
            spread = f"{sims[ok].min():.0f}-{sims[ok].max():.0f}" if ok.any() else "-"
            med = np.median(sims)
            print(
                f"{name:<26} {med if np.isfinite(med) else f'>{args.budget}':>11} "
                f"{np.median(evals):>12} {ok.sum():>5}/{args.seeds} {spread:>15} "
                f"{time.perf_counter() - t0:5.0f}s",
                flush=True,
            )


if __name__ == "__main__":
    main()
