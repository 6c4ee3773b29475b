"""The NSGA-II study end to end, against an older checkout (a benchmark, not a test).

Runs ``suspga optimize SCENARIO --no-log --json --quiet`` (default: the half-car
study, scenarios/half_car_iso.yaml) as a user does, whole command, and with
``--baseline DIR`` the same command in another checkout of suspga (e.g. a
``git worktree`` of the commit before packing) interleaved with it, round by round,
so that both see the same machine. Prints per round the whole command's wall time,
the study's own ``wall_s``, the simulations and the front's hypervolume, then the
ratios of the medians; then evaluates every design on this checkout's final front
(and its weighted optimum) and checks every metric against the kind's exact linear
solution (jerk left out for a point-follower road, docs/design.md).

Run: python benchmarks/bench_pareto_study.py [SCENARIO] [--baseline DIR] [--rounds 2]
     [--docs]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _timing import Report
from bench_integrators import errors_against_exact

from suspga import config
from suspga.sim.evaluation import Evaluator

ROOT = Path(__file__).resolve().parent.parent


def run(checkout: Path, scenario: str) -> tuple[float, dict]:
    """(whole command's wall time in s, its JSON output) of one run in ``checkout``."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    command = [sys.executable, "-m", "suspga", "optimize", scenario, "--no-log", "--json"]
    t0 = time.perf_counter()
    done = subprocess.run(
        [*command, "--quiet"], cwd=checkout, env=env, capture_output=True, text=True, check=True
    )
    return time.perf_counter() - t0, json.loads(done.stdout)


def front_errors(scen: config.Scenario, output: dict) -> tuple[int, float, str]:
    """(designs checked, worst relative error of any metric, that metric) over the
    front's designs and the weighted optimum against the exact linear solution."""
    designs = [point["design"] for point in output["front"]]
    if output.get("weighted_optimum"):
        designs.append(output["weighted_optimum"]["design"])
    with Evaluator(scen) as ev:
        sim = ev.evaluate(designs)
    errors = errors_against_exact(scen, designs, sim.metrics)
    worst = max(errors, key=errors.get)
    return len(designs), errors[worst], worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="scenarios/half_car_iso.yaml")
    parser.add_argument("--baseline", type=Path, help="another suspga checkout to compare")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    scen = config.load(args.scenario)
    out = Report(
        "pareto-" + scen.name,
        "python benchmarks/bench_pareto_study.py " + " ".join(sys.argv[1:]),
    )
    sides = {"this": ROOT}
    if args.baseline:
        head = subprocess.run(
            ["git", "-C", str(args.baseline), "log", "-1", "--format=%h %s"],
            capture_output=True,
            text=True,
        ).stdout.strip()
        out.print(f"baseline: {args.baseline.name} ({head or 'not a git checkout'})")
        sides = {"baseline": args.baseline.resolve(), "this": ROOT}
    out.print(
        f"{scen.name}: {scen.simulation.integrator} at {scen.simulation.timestep_s * 1e3:g} ms "
        "on this checkout\n"
    )
    out.print(f"{'round':<6}{'side':<10}{'whole s':>9}{'wall_s':>9}{'sims':>7}{'hypervolume':>14}")
    times: dict[str, list[tuple[float, float]]] = {side: [] for side in sides}
    last: dict[str, dict] = {}
    for i in range(1, args.rounds + 1):
        for side, checkout in sides.items():
            whole, output = run(checkout, args.scenario)
            times[side].append((whole, output["wall_s"]))
            last[side] = output
            out.print(
                f"{i:<6}{side:<10}{whole:>9.2f}{output['wall_s']:>9.2f}"
                f"{output['simulations']:>7}{output.get('hypervolume', float('nan')):>14.7f}"
            )
    if args.baseline:
        base = np.median(times["baseline"], axis=0)
        this = np.median(times["this"], axis=0)
        out.print(
            f"\nbaseline / this, medians: whole command {base[0] / this[0]:.2f}x, "
            f"study wall_s {base[1] / this[1]:.2f}x; per round: "
            + ", ".join(
                f"{b[0] / t[0]:.2f}x" for b, t in zip(times["baseline"], times["this"], strict=True)
            )
        )
    n, worst, metric = front_errors(scen, last["this"])
    out.print(
        f"this checkout's front ({n} designs with the weighted optimum) against the exact "
        f"solution: worst {worst:.3%} ({metric})"
    )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
