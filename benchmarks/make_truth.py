"""The truth of each problem of the suite (benchmarks/problems/), written to
benchmarks/problems/truth.json (a benchmark's input, not a test).

Two genes: ``suspga landscape``'s method (the objective on a dense grid, polished from
its best local minima by L-BFGS-B and a bound-aware compass search), and the result
checked against the exact linear solution at the truth's design. More genes: a
multi-start polish (a scrambled Sobol sample over the box, seeded; L-BFGS-B then the
compass search from its best points), as no grid is dense in four or six dimensions.

Run: python benchmarks/make_truth.py [PROBLEM ...] [--grid 61] [--sample 128] [--starts 6]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from suspga import config
from suspga.optim.baselines import local_search
from suspga.optim.polish import compass_search
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.ride.objectives import objective
from suspga.sim.evaluation import Evaluator

PROBLEMS = Path(__file__).resolve().parent / "problems"
TRUTH = PROBLEMS / "truth.json"


def exact_objective(scen: config.Scenario, design: dict[str, float]) -> float:
    """The objective of one design from the kind's exact linear reference."""
    p = [scen.parameters(design)]
    kind = scen.kind
    metrics = kind.ride_metrics(kind.exact(p, scen.road_input), p, body_freq=scen.body_freq)
    return float(objective(metrics, scen.objective)[0])


def multistart(problem: CachedObjective, sample: int, starts: int) -> tuple[np.ndarray, float]:
    space = problem.space
    u = qmc.Sobol(space.dim, scramble=True, seed=np.random.default_rng(18)).random(sample)
    x = space.denormalise(u)
    values = problem(x)
    best_x, best_f = x[int(np.argmin(values))], float(np.min(values))
    for i in np.argsort(values)[:starts]:
        polished = local_search(problem, x[i], step=1e-3)
        px, pf = polished.best, polished.objective
        if not pf < values[i]:
            px, pf = x[i], float(values[i])
        px, pf = compass_search(problem, px, pf, step=0.05)
        if pf < best_f:
            best_x, best_f = px, pf
    return best_x, best_f


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*")
    parser.add_argument("--grid", type=int, default=61)
    parser.add_argument("--sample", type=int, default=128)
    parser.add_argument("--starts", type=int, default=6)
    args = parser.parse_args()
    paths = [Path(p) for p in args.problems] or sorted(PROBLEMS.glob("p*.yaml"))
    truth = json.loads(TRUTH.read_text()) if TRUTH.exists() else {}
    for path in paths:
        scen = config.load(path)
        t0 = time.perf_counter()
        with Evaluator(scen) as ev:
            problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
            if len(scen.genes) == 2:
                land = landscape(problem, grid=args.grid)
                x, f = land.optimum, land.optimum_objective
                method = (
                    f"landscape: grid {args.grid} x {args.grid}, polish from 4 minima, "
                    "profile search"
                )
            else:
                x, f = multistart(problem, args.sample, args.starts)
                method = (
                    f"multi-start: Sobol {args.sample}, L-BFGS-B + compass from the best "
                    f"{args.starts}"
                )
            sims = problem.simulations
        design = {g.name: float(v) for g, v in zip(scen.genes, x, strict=True)}
        entry = {
            "objective": f,
            "design": design,
            "method": method,
            "simulations": sims,
            "command": "python benchmarks/make_truth.py " + " ".join(sys.argv[1:]),
        }
        if len(scen.genes) == 2 and not scen.kind.components:
            exact = exact_objective(scen, design)
            entry["exact_objective"] = exact
            entry["exact_relative_difference"] = f / exact - 1.0
        truth[path.stem] = entry
        TRUTH.write_text(json.dumps(truth, indent=2, sort_keys=True) + "\n")
        extra = ""
        if "exact_objective" in entry:
            gap = 100 * entry["exact_relative_difference"]
            extra = f", exact {entry['exact_objective']:.6g} ({gap:+.3f} %)"
        print(
            f"{path.stem}: {f:.6g} at "
            + ", ".join(f"{k} {v:.5g}" for k, v in design.items())
            + f" ({sims} simulations, {time.perf_counter() - t0:.0f} s{extra})",
            flush=True,
        )


if __name__ == "__main__":
    main()
