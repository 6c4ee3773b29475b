"""Dask evaluation against local threads, same run (a benchmark, not a test).

Runs the default study (or SCENARIO) with the same seed on ``local`` and on
``dask-local:2`` (two single-threaded worker processes on 127.0.0.1), interleaved, as
``suspga optimize`` runs it (both executors have width 2 on a two-core machine, so
the GA's batch is the same and so is the run; ``--batch W`` fixes another width for
both). Prints per executor the median over the repeats of the GA's wall time (the run,
evaluations included, cluster start-up excluded), of the whole command's (start-up
included), and per round; their ratios; the rounds. The runs must give the same answer.

Run: python benchmarks/bench_dask.py [SCENARIO] [--repeat 3] [--batch W] [--docs]
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time
from pathlib import Path

from _timing import Report

from suspga import config
from suspga.study import run_study

ROOT = Path(__file__).resolve().parent.parent
EXECUTORS = ("local", "dask-local:2")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--batch", type=int, default=0, help="fix the GA's batch width W")
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    name = "dask" + (f"-batch{args.batch}" if args.batch else "")
    out = Report(name, "python benchmarks/bench_dask.py " + " ".join(sys.argv[1:]))
    scen = config.load(args.scenario)
    params = dataclasses.replace(scen.ga.params, batch=args.batch)
    run_s = {e: [] for e in EXECUTORS}
    whole_s = {e: [] for e in EXECUTORS}
    answers = {}
    for _ in range(args.repeat):
        for executor in EXECUTORS:
            t0 = time.perf_counter()
            study = run_study(scen, params, scen.ga.seed, stop=scen.ga.stop, executor=executor)
            whole_s[executor].append(time.perf_counter() - t0)
            run_s[executor].append(study.result.wall_s)
            r = study.result
            answers[executor] = (study.design, r.objective, r.simulations, r.rounds, r.batch)
    assert answers["local"] == answers["dask-local:2"], answers
    _, objective, simulations, rounds, batch = answers["local"]
    out.print(
        f"{scen.name}: batch {batch}, {simulations} simulations in {rounds} rounds, "
        f"objective {objective:.6g}; identical answers on both executors"
    )
    out.print(
        f"{'executor':<14}{'run s':>8}{'whole s':>9}{'ms/round':>10}   (medians of {args.repeat})"
    )
    med = {e: (statistics.median(run_s[e]), statistics.median(whole_s[e])) for e in EXECUTORS}
    for e in EXECUTORS:
        out.print(f"{e:<14}{med[e][0]:8.2f}{med[e][1]:9.2f}{1000 * med[e][0] / rounds:10.1f}")
    out.print(
        f"dask-local:2 / local: {med['dask-local:2'][0] / med['local'][0]:.3f} for the run, "
        f"{med['dask-local:2'][1] / med['local'][1]:.3f} for the whole command"
    )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
