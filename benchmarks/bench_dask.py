"""Per-generation cost of Dask evaluation against local threads (a benchmark, not a test).

Runs the default study (or SCENARIO) with the same seed on ``local`` and on
``dask-local:2`` (two single-threaded worker processes), interleaved, and prints
the wall time per generation of each (cluster start-up excluded: it is timed
separately) and their ratio. The runs must give the same answer.

Run: python benchmarks/bench_dask.py [SCENARIO] [--rounds 2] [--population N]
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

from suspga import config
from suspga.sim.executors import DaskExecutor
from suspga.study import run_study

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--population", type=int, default=None)
    args = parser.parse_args()
    scen = config.load(args.scenario)
    params = scen.ga.params
    if args.population:
        params = dataclasses.replace(params, population=args.population)
    t0 = time.perf_counter()
    DaskExecutor(scen, "dask-local:2").close()
    startup = time.perf_counter() - t0
    per_generation = {"local": [], "dask-local:2": []}
    answers = {}
    for _ in range(args.rounds):
        for executor in per_generation:
            study = run_study(scen, params, scen.ga.seed, stop=scen.ga.stop, executor=executor)
            gens = study.result.history[-1].generation + 1
            # the GA's own wall time (evaluations included), without cluster start-up
            per_generation[executor].append(study.result.wall_s / gens)
            answers[executor] = (study.design, study.result.objective, study.result.simulations)
    assert answers["local"] == answers["dask-local:2"], answers
    best = {k: min(v) for k, v in per_generation.items()}
    print(
        f"{scen.name}: population {params.population}, {gens} generations, "
        f"{answers['local'][2]} simulations; identical answers on both executors"
    )
    for k, v in best.items():
        print(f"  {k:<13} {1000 * v:8.1f} ms per generation (best of {args.rounds})")
    print(
        f"  dask-local:2 / local = {best['dask-local:2'] / best['local']:.3f}; "
        f"cluster start-up {startup:.1f} s"
    )


if __name__ == "__main__":
    main()
