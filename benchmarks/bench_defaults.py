"""What a user gets from ``suspga optimize`` with its defaults (a benchmark, not a test).

For each two-gene scenario and seed, the GA runs exactly as ``suspga optimize`` runs it
(the scenario's GA settings and stop rules, no target, no budget of ours), and its
final design is scored against the truth: the scenario's landscape optimum
(``suspga landscape``: a grid polished from its best local minima), computed once per
scenario with the same evaluator. Reported per run: the excess of the final objective
over the truth, simulations, evaluations, generations, wall time and stop reason; per
scenario the share of seeds within 0.5 % at stop and the median simulations at stop.

The problems: the suite in benchmarks/problems/ (ten scenarios the defaults were not
tuned on, two to six genes; their truths in benchmarks/problems/truth.json, made by
benchmarks/make_truth.py) with ``--suite``, or the scenarios named (a two-gene one
without a recorded truth gets its landscape here).

Run: python benchmarks/bench_defaults.py [SCENARIO ...] [--suite] [--seeds 10] [--grid 41] [--docs]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import time
from pathlib import Path

from _timing import Report

from suspga import config
from suspga.optim.landscape import landscape
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.sim.evaluation import Evaluator
from suspga.study import run_study

DEFAULT_SCENARIOS = ("scenarios/paper_pa42.yaml", "scenarios/paper_sine.yaml")
PROBLEMS = Path(__file__).resolve().parent / "problems"
WITHIN = 0.005  # 0.5 %


def truth(scen: config.Scenario, grid: int) -> float:
    """The landscape optimum's objective."""
    with Evaluator(scen) as ev:
        problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
        return landscape(problem, grid=grid).optimum_objective


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*")
    parser.add_argument("--suite", action="store_true", help="the problems of benchmarks/problems")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--no-polish", action="store_true", help="the GA without its final polish (before/after)"
    )
    parser.add_argument("--grid", type=int, default=41)
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    out = Report("defaults", "python benchmarks/bench_defaults.py " + " ".join(sys.argv[1:]))
    paths = [Path(p) for p in args.scenarios]
    if args.suite:
        paths += sorted(PROBLEMS.glob("p*.yaml"))
    paths = paths or [Path(p) for p in DEFAULT_SCENARIOS]
    recorded = json.loads((PROBLEMS / "truth.json").read_text())
    summary = []
    for path in paths:
        scen = config.load(path)
        if path.stem in recorded and path.resolve().parent == PROBLEMS:
            f_star = recorded[path.stem]["objective"]
            out.print(f"{scen.name}: {len(scen.genes)} genes, truth {f_star:.6g} (truth.json)")
        elif len(scen.genes) == 2:
            t0 = time.perf_counter()
            f_star = truth(scen, args.grid)
            out.print(
                f"{scen.name}: truth {f_star:.6g} (landscape, grid {args.grid}, "
                f"{time.perf_counter() - t0:.0f} s)"
            )
        else:
            out.print(f"{scen.name}: {len(scen.genes)} genes and no recorded truth, skipped")
            continue
        out.print(
            f"  {'seed':>4} {'excess %':>9} {'sims':>5} {'evals':>6} {'gens':>5} "
            f"{'wall s':>7}  stop"
        )
        rows = []
        for seed in range(args.seeds):
            ga = dataclasses.replace(scen.ga, seed=seed)
            if args.no_polish:
                ga = dataclasses.replace(ga, params=dataclasses.replace(ga.params, polish=False))
            t0 = time.perf_counter()
            study = run_study(scen, ga.params, seed, stop=ga.stop)
            wall = time.perf_counter() - t0
            r = study.result
            excess = r.objective / f_star - 1.0
            rows.append((excess, r.simulations))
            out.print(
                f"  {seed:>4} {100 * excess:9.3f} {r.simulations:>5} {r.evaluations:>6} "
                f"{r.history[-1].generation:>5} {wall:7.2f}  {r.stop_reason}"
            )
        within = sum(e <= WITHIN for e, _ in rows)
        median = statistics.median(s for _, s in rows)
        out.print(
            f"  within 0.5 % at stop: {within}/{len(rows)}; median simulations at stop "
            f"{median:g}; worst excess {100 * max(e for e, _ in rows):.3f} %\n"
        )
        summary.append((scen.name, len(scen.genes), within, len(rows), median))
    out.print(f"{'problem':<30}{'genes':>6}{'within 0.5 %':>14}{'median sims':>13}")
    for name, genes, within, runs, median in summary:
        out.print(f"{name:<30}{genes:>6}{f'{within}/{runs}':>14}{median:>13g}")
    total, runs = sum(w for _, _, w, _, _ in summary), sum(r for _, _, _, r, _ in summary)
    out.print(f"all runs within 0.5 % at stop: {total}/{runs} ({100 * total / max(runs, 1):.0f} %)")
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
