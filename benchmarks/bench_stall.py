"""How loose the GA's stall rule may be (a benchmark, not a test).

For each stall length (generations) and tolerance, runs the scenario's GA from 20
seeds and prints the median and worst gap to the landscape optimum (grid + polish
on the same evaluator) and the simulations used. A looser rule stops sooner; too
loose, and some seeds stop on a plateau above the optimum.

Run: python benchmarks/bench_stall.py [SCENARIO] [--seeds 20] [--grid 31] [--rtol 1e-5 5e-4 1e-3]
     [--generations 10 20]
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import numpy as np

from suspga import config
from suspga.optim.driver import StopRules, run_ga
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.sim.evaluation import Evaluator

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--grid", type=int, default=31)
    parser.add_argument("--rtol", type=float, nargs="+", default=[1e-5, 5e-4, 1e-3])
    parser.add_argument(
        "--generations", type=int, nargs="+", default=None, help="stall generations (scenario's)"
    )
    args = parser.parse_args()
    scen = config.load(args.scenario)
    space = DesignSpace.from_genes(scen.genes)
    with Evaluator(scen) as ev:
        f_star = landscape(CachedObjective(ev.evaluate, space), grid=args.grid).optimum_objective
        print(f"{scen.name}: optimum {f_star:.6g} ({args.grid}x{args.grid} grid + polish)")
        for stall, rtol in itertools.product(
            args.generations or [scen.ga.stop.stall_generations], args.rtol
        ):
            gaps, sims = [], []
            for seed in range(args.seeds):
                problem = CachedObjective(ev.evaluate, space)
                stop = StopRules(stall_generations=stall, stall_rtol=rtol)
                result = run_ga(problem, scen.ga.params, np.random.default_rng(seed), stop=stop)
                gaps.append((result.objective - f_star) / abs(f_star))
                sims.append(result.simulations)
            gaps = np.array(gaps)
            print(
                f"stall {stall} generations, rtol {rtol:g}: gap median {np.median(gaps):.3%}, "
                f"worst {gaps.max():.3%}, "
                f"above 0.5 %: {(gaps > 0.005).sum()}/{args.seeds}; simulations median "
                f"{np.median(sims):.0f}, max {max(sims)}",
                flush=True,
            )


if __name__ == "__main__":
    main()
