"""The report's Tables 2 and 3 on the stand-in road, in gaot mode (a study, not a test).

Four runs as in the report: population 100, 200, 300, 300 with generation limits
100, 100, 100, 300, the report's convergence test (tol = 1e-3 |best|), seeds 1-4.
Prints generations, evaluations (population x generations, as the report counts
them), simulations (after the cache), wall time, the optimum and its two measures.

Run: python benchmarks/reproduce_tables.py [SCENARIO] [--runs 4 | --only 3 4]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from suspga import config
from suspga.optim.driver import STOP_DEFAULTS, run_ga
from suspga.optim.ga import params_for
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.sim.evaluation import Evaluator

ROOT = Path(__file__).resolve().parent.parent
RUNS = [(100, 100), (200, 100), (300, 100), (300, 300)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--runs", type=int, default=len(RUNS), help="how many of the four runs")
    parser.add_argument("--only", type=int, nargs="+", help="run just these (1-4), e.g. --only 3 4")
    args = parser.parse_args()
    chosen = args.only or list(range(1, args.runs + 1))
    scen = config.load(args.scenario)
    rows = []
    with Evaluator(scen) as ev:
        space = DesignSpace.from_genes(scen.genes)
        for run in chosen:
            population, gmax = RUNS[run - 1]
            problem = CachedObjective(ev.evaluate, space)
            params = params_for("gaot", population=population, generations=gmax)
            result = run_ga(problem, params, np.random.default_rng(run), stop=STOP_DEFAULTS["gaot"])
            _, metrics, _ = problem.lookup(result.best)
            rows.append((run, population, gmax, result, metrics))
            print(f"run {run} done: {result.stop_reason}", flush=True)
    print(f"\n{scen.name}, gaot mode\n")
    header = f"{'':<22}" + "".join(f"{'Run ' + str(r[0]):>12}" for r in rows)
    print(header)
    lines = {
        "Population size": [r[1] for r in rows],
        "Max. generations": [r[2] for r in rows],
        "Generations": [r[3].history[-1].generation for r in rows],
        "Evaluations": [r[3].evaluations for r in rows],
        "Simulations": [r[3].simulations for r in rows],
        "Wall time (s)": [f"{r[3].wall_s:.0f}" for r in rows],
        "Stop reason": [r[3].stop_reason for r in rows],
        "Ks (N/m)": [f"{r[3].best[0]:,.0f}" for r in rows],
        "Cs (N.s/m)": [f"{r[3].best[1]:,.0f}" for r in rows],
        "Max |z1''| (m/s^2)": [f"{r[4]['max_abs_body_accel']:.3f}" for r in rows],
        "Mean |z1| (m)": [f"{r[4]['mean_abs_body_disp']:.4f}" for r in rows],
        "Objective": [f"{r[3].objective:.2f}" for r in rows],
    }
    for label, values in lines.items():
        print(f"{label:<22}" + "".join(f"{v!s:>12}" for v in values))


if __name__ == "__main__":
    main()
