"""Logging overhead of the default study (a benchmark, not a test).

Wall and CPU time are both printed: on a shared machine the wall time of identical
runs varies by 20 %, the CPU time much less.

Runs the default study (scenarios/paper_pa42.yaml, seed 0) with and without the MCAP
log, interleaved, and prints the best wall time of each, their ratio and the log size.

Run: python benchmarks/bench_logging.py [--rounds 3] [SCENARIO]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from _timing import add_timer  # benchmarks/ is the script folder, on sys.path when run

import suspga
from suspga.log import writer as runlog
from suspga.sim import evaluation

LOG_COST = {"log": 0.0}  # seconds spent in the log's own code in the logged runs

for _name in ("__init__", "individuals", "state", "generation", "response", "replay", "close"):
    add_timer(runlog.RunLog, _name, LOG_COST, "log")
# the only extra rollouts a log asks for: the harder and softer designs at the end
add_timer(evaluation.Evaluator, "responses", LOG_COST, "log")

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "paper_pa42.yaml"))
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    scen = suspga.load(args.scenario)
    times = {"no log": [], "log": []}
    cpu = {"no log": [], "log": []}
    inside = []
    size = 0
    with tempfile.TemporaryDirectory() as folder:
        for r in range(args.rounds):
            for label in ("no log", "log"):
                path = Path(folder) / f"run{r}.mcap" if label == "log" else None
                t0, c0 = time.perf_counter(), time.process_time()
                study = suspga.optimize(scen, log=path)
                times[label].append(time.perf_counter() - t0)
                cpu[label].append(time.process_time() - c0)
                if path is not None:
                    size = path.stat().st_size
                    inside.append(LOG_COST["log"] / times[label][-1])
                LOG_COST["log"] = 0.0
        sims = study.simulations
    best = {k: min(v) for k, v in times.items()}
    print(f"{scen.name}: {sims} simulations per run, {args.rounds} interleaved rounds")
    for label, t in best.items():
        print(f"  {label:<7} best {t:7.2f} s   all: {', '.join(f'{x:.2f}' for x in times[label])}")
    print(
        f"  time inside the log's code (and its extra rollouts) in the logged runs: "
        f"{', '.join(f'{100 * x:.1f} %' for x in inside)} of the run"
    )
    best_cpu = {k: min(v) for k, v in cpu.items()}
    print(f"  CPU (all threads): no log {best_cpu['no log']:.2f} s, log {best_cpu['log']:.2f} s")
    print(
        f"  overhead: wall {100 * (best['log'] / best['no log'] - 1):+.1f} %, CPU "
        f"{100 * (best_cpu['log'] / best_cpu['no log'] - 1):+.1f} %   log size "
        f"{size / 1e6:.2f} MB"
    )


if __name__ == "__main__":
    main()
