"""Where the default study's wall time goes (a benchmark, not a test).

Runs the default study (``suspga optimize`` without a log: scenarios/paper_pa42.yaml,
seed 0) and splits its wall time into

- rollouts: ``BatchSimulator._record`` (parameters, equilibria, controls, MuJoCo),
- responses and metrics: the rest of ``Evaluator.evaluate``,
- GA bookkeeping: everything else (ask/tell, operators, cache, statistics, stopping),

then checks the best design's metrics against the exact linear solution. Ratios, not
absolute times, are the figures to compare on a shared machine.

Run: python benchmarks/bench_study.py [--rounds 3] [--docs] [SCENARIO]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
from _timing import Report, add_timer  # benchmarks/ is the script folder, on sys.path

import suspga
from suspga import config
from suspga.sim import evaluation, rollout

SPENT = {"rollout": 0.0, "evaluate": 0.0}


add_timer(rollout.BatchSimulator, "_record", SPENT, "rollout")
add_timer(evaluation.Evaluator, "evaluate", SPENT, "evaluate")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(config.default_scenario_path()))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument(
        "--docs", action="store_true", help="also write the output into docs/performance.md"
    )
    args = parser.parse_args()
    out = Report("study", "python benchmarks/bench_study.py " + " ".join(sys.argv[1:]))
    scen = suspga.load(args.scenario)
    rows = []
    for _ in range(args.rounds):
        SPENT.update(rollout=0.0, evaluate=0.0)
        t0 = time.perf_counter()
        study = suspga.optimize(scen)
        wall = time.perf_counter() - t0
        rows.append((wall, SPENT["rollout"], SPENT["evaluate"] - SPENT["rollout"], study))
    out.print(
        f"{scen.name}: {study.simulations} simulations of {scen.nstep} steps, "
        f"{study.evaluations} evaluations, {study.generations} generations\n"
    )
    out.print(f"{'round':<7}{'wall s':>8}{'rollouts':>10}{'metrics':>10}{'GA etc.':>10}")
    for i, (wall, roll, met, _) in enumerate(rows, 1):
        other = wall - roll - met
        out.print(f"{i:<7}{wall:>8.2f}{roll / wall:>10.1%}{met / wall:>10.1%}{other / wall:>10.1%}")
    best = min(rows, key=lambda r: r[0])
    wall, roll, met, study = best
    steps = study.simulations * scen.nstep
    out.print(
        f"\nbest round: {wall:.2f} s wall; rollouts {roll:.2f} s = "
        f"{roll / steps * 1e6 * 2:.2f} us per step per thread (2 threads); "
        f"GA bookkeeping and the rest {(wall - roll - met) / wall:.2%} of the wall time"
    )
    params = [scen.parameters(study.best)]
    exact = scen.kind.ride_metrics(scen.kind.exact(params, scen.road_input), params)
    worst = max(
        (abs(study.metrics[k] / exact[k][0] - 1.0), k)
        for k in exact
        if k != "max_abs_body_jerk" and np.isfinite(exact[k][0]) and exact[k][0] != 0
    )
    out.print(
        f"best design's metrics against the exact solution: worst {worst[0]:.3%} ({worst[1]}; "
        "jerk excluded, docs/design.md)"
    )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
