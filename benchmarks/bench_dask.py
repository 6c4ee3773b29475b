"""Dask evaluation against local threads, same run (a benchmark, not a test).

Runs the default study (or SCENARIO) with the same seed on ``local`` and on
``dask-local:2`` (two single-threaded worker processes on 127.0.0.1), interleaved, as
``suspga optimize`` runs it (both executors have width 2 on a two-core machine, so
the GA's batch is the same and so is the run; ``--batch W`` fixes another width for
both). Prints per executor the median over the repeats of the GA's wall time (the run,
evaluations included, cluster start-up excluded), of the whole command's (start-up
included), and per round; their ratios; the rounds. The runs must give the same answer.

``--latency`` instead times one round on ``dask-local:2`` (medians of 40): two trivial
scheduler tasks (map + gather), two trivial actor calls, and ``DaskExecutor.evaluate``
of two designs of the scenario against the local evaluator's.

Run: python benchmarks/bench_dask.py [SCENARIO] [--repeat 3] [--batch W] [--latency] [--docs]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from _timing import Report

import suspga
from suspga.sim.evaluation import Evaluator
from suspga.sim.executors import DaskExecutor

ROOT = Path(__file__).resolve().parent.parent
EXECUTORS = ("local", "dask-local:2")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--batch", type=int, default=0, help="fix the GA's batch width W")
    parser.add_argument("--latency", action="store_true", help="time one round's parts")
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    if args.latency:
        latency(args)
        return
    name = "dask" + (f"-batch{args.batch}" if args.batch else "")
    out = Report(name, "python benchmarks/bench_dask.py " + " ".join(sys.argv[1:]))
    scen = suspga.load(args.scenario)
    batch = args.batch or None
    run_s = {e: [] for e in EXECUTORS}
    whole_s = {e: [] for e in EXECUTORS}
    answers = {}
    for _ in range(args.repeat):
        for executor in EXECUTORS:
            t0 = time.perf_counter()
            r = suspga.optimize(scen, batch=batch, executor=executor)
            whole_s[executor].append(time.perf_counter() - t0)
            run_s[executor].append(r.wall_s)
            answers[executor] = (r.best, r.objective, r.simulations, r.rounds, r.settings.batch)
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


def _echo(x):
    return x


class _Echo:
    def echo(self, x):
        return x


def _median_ms(call, n: int = 40) -> float:
    times = []
    for i in range(n):
        t0 = time.perf_counter()
        call(i)
        times.append(time.perf_counter() - t0)
    return 1000 * statistics.median(times)


def latency(args) -> None:
    """One round's parts on dask-local:2 against the local evaluator (``--latency``)."""
    out = Report("dask-latency", "python benchmarks/bench_dask.py " + " ".join(sys.argv[1:]))
    scen = suspga.load(args.scenario)
    rng = np.random.default_rng(0)
    genes = scen.genes
    low, high = np.array([g.low for g in genes]), np.array([g.high for g in genes])
    pairs = [
        [{g.name: float(v) for g, v in zip(genes, rng.uniform(low, high), strict=True)}
         for _ in range(2)]
        for _ in range(40)
    ]  # fmt: skip
    with Evaluator(scen) as local:
        local_ms = _median_ms(lambda i: local.evaluate(pairs[i]))
    executor = DaskExecutor(scen, "dask-local:2")
    try:
        client = executor.client
        executor.evaluate(pairs[0])  # its actors made
        tasks_ms = _median_ms(lambda i: client.gather(client.map(_echo, [i, -i], pure=False)))
        echoes = [client.submit(_Echo, actor=True, workers=[w]).result()
                  for w in sorted(client.scheduler_info()["workers"])]  # fmt: skip
        actors_ms = _median_ms(lambda i: [c.result() for c in [a.echo(i) for a in echoes]])
        dask_ms = _median_ms(lambda i: executor.evaluate(pairs[i]))
    finally:
        executor.close()
    out.print(f"{scen.name}: one round of two designs, medians of 40, ms")
    out.print(f"  two trivial scheduler tasks (map + gather)   {tasks_ms:7.1f}")
    out.print(f"  two trivial actor calls                      {actors_ms:7.1f}")
    out.print(f"  local evaluator, two designs                 {local_ms:7.1f}")
    out.print(f"  DaskExecutor.evaluate, two designs           {dask_ms:7.1f}"
              f"   ({dask_ms / local_ms:.2f}x local)")  # fmt: skip
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
