"""Throughput of controlled rollouts against packed passive ones, in the same process.

The shipped semi-active study's car and road (``scenarios/quarter_car_semi_active.yaml``,
cut to ``--seconds`` of road), 100 designs on one thread: the skyhook law at 500 Hz
(``mujoco.batch`` rollouts between controller samples, one NumPy call per sample) against
the same car with a passive damper (``cs`` a gene: the packed ``mujoco.rollout`` path).
Where the controlled time goes: the batch's rollouts (MuJoCo's steps and recording),
the law, the rest (the Python loop per sample, the inputs and outputs arranged).

    python benchmarks/bench_control.py [--docs]
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import suspga  # noqa: E402
from benchmarks._timing import Report, add_timer  # noqa: E402
from suspga import control  # noqa: E402
from suspga.sim.evaluation import Evaluator  # noqa: E402


def scenarios(seconds: float) -> tuple[suspga.Scenario, suspga.Scenario]:
    data = yaml.safe_load((ROOT / "scenarios" / "quarter_car_semi_active.yaml").read_text())
    data["road"]["length"] = data["speed"] * seconds
    passive = copy.deepcopy(data)
    del passive["vehicle"]["control"]
    passive["design"] = {"ks": data["design"]["ks"], "cs": [500.0, 9000.0]}
    return suspga.load(data, base_dir=ROOT), suspga.load(passive, base_dir=ROOT)


def timed(scen: suspga.Scenario, designs: list[dict], repeats: int) -> float:
    """The best of ``repeats`` wall times (s) of simulating ``designs`` on one thread."""
    best = np.inf
    with Evaluator(scen, threads=1) as ev:
        full = [scen.parameters(d) for d in designs]
        for _ in range(repeats):
            t0 = time.perf_counter()
            list(ev.simulator.simulate(full))
            best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="road duration, s")
    parser.add_argument("--designs", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--docs", action="store_true", help="write docs/performance.md")
    args = parser.parse_args()
    report = Report("control", "python benchmarks/bench_control.py" + (" --docs" * args.docs))
    controlled, passive = scenarios(args.seconds)
    rng = np.random.default_rng(0)
    designs_c = [
        {g.name: float(g.low + (g.high - g.low) * rng.random()) for g in controlled.genes}
        for _ in range(args.designs)
    ]
    designs_p = [
        {g.name: float(g.low + (g.high - g.low) * rng.random()) for g in passive.genes}
        for _ in range(args.designs)
    ]
    steps = controlled.nstep
    t_passive = timed(passive, designs_p, args.repeats)
    t_control = timed(controlled, designs_c, args.repeats)
    # where the controlled time goes, one more run with timers on the batch and the law
    import mujoco.batch

    totals = {"step": 0.0, "law": 0.0}
    add_timer(mujoco.batch.Batch, "rollout", totals, "step")
    add_timer(control.laws, "command", totals, "law")
    control.command = control.laws.command
    t_timed = timed(controlled, designs_c, 1)
    report.print(
        f"{args.designs} designs, {steps} steps of {controlled.simulation.timestep_s * 1e3:g} ms "
        f"({controlled.simulation.integrator}), one thread, best of {args.repeats}"
    )
    report.print(f"passive, packed rollout        {t_passive:8.3f} s")
    report.print(f"skyhook at 500 Hz, batch       {t_control:8.3f} s")
    report.print(f"controlled / passive throughput {t_passive / t_control:7.2f}")
    other = t_timed - totals["step"] - totals["law"]
    report.print(
        f"controlled time: batch rollouts {100 * totals['step'] / t_timed:.0f} %, "
        f"the law {100 * totals['law'] / t_timed:.0f} %, "
        f"the rest {100 * other / t_timed:.0f} %"
    )
    report.write_docs(args.docs)


if __name__ == "__main__":
    main()
