"""Which integrator and timestep hold 0.5 % for the least time (a benchmark, not a test).

For a scenario, every integrator at several timesteps: the worst relative error of
any metric against the kind's exact linear reference over the corners and the middle
of the design bounds (jerk left out for a point-follower road, docs/design.md), and
the wall time of evaluating those designs packed, against the scenario's own setting
in the same run.

Run: python benchmarks/bench_integrators.py [SCENARIO] [--steps 0.00025 0.0005 ...]
     [--repeat 3] [--docs]
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import sys
import time

import numpy as np
from _timing import Report

from suspga import config
from suspga.ride.objectives import objective
from suspga.sim.evaluation import Evaluator


def designs_of(scen: config.Scenario) -> list[dict[str, float]]:
    """The corners of the free genes' box and its middle."""
    genes = scen.genes
    corners = [
        dict(zip([g.name for g in genes], values, strict=True))
        for values in itertools.product(*[(g.low, g.high) for g in genes])
    ]
    return [*corners, {g.name: g.midpoint for g in genes}]


def errors_against_exact(
    scen: config.Scenario, designs: list[dict], metrics: dict[str, np.ndarray]
) -> dict[str, float]:
    """Per metric (and the objective), the largest relative error of ``metrics`` (the
    simulated designs') against the kind's exact linear solution; jerk left out for a
    point-follower road (docs/design.md)."""
    params = [scen.parameters(d) for d in designs]
    kind = scen.kind
    exact = kind.ride_metrics(kind.exact(params, scen.road_input), params, body_freq=scen.body_freq)
    exact["objective"] = objective(exact, scen.objective)
    return {
        k: float(np.max(np.abs(metrics[k] / exact[k] - 1.0)))
        for k in exact
        if not (k.endswith("_jerk") and not scen.road_envelope_m)
    }


def worst_error(
    scen: config.Scenario, designs: list[dict], repeat: int = 1
) -> tuple[float, str, float]:
    """(worst relative error, its metric, median wall time of ``repeat`` evaluations
    after a warm-up one, in s)."""
    with Evaluator(scen) as ev:
        sim = ev.evaluate(designs)
        walls = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            ev.evaluate(designs)
            walls.append(time.perf_counter() - t0)
        wall = float(np.median(walls))
    errors = errors_against_exact(scen, designs, sim.metrics)
    worst = max(errors, key=errors.get)
    return errors[worst], worst, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="scenarios/half_car_iso.yaml")
    parser.add_argument(
        "--steps", type=float, nargs="+", default=[0.00025, 0.0005, 0.001, 0.002, 0.004]
    )
    parser.add_argument(
        "--repeat", type=int, default=3, help="timed evaluations per setting (median)"
    )
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    out = Report(
        "integrators-" + config.load(args.scenario).name,
        "python benchmarks/bench_integrators.py " + " ".join(sys.argv[1:]),
    )
    scen = config.load(args.scenario)
    designs = designs_of(scen)
    _, _, reference_wall = worst_error(scen, designs, args.repeat)
    out.print(
        f"{scen.name}: {len(designs)} designs (corners and middle), scenario setting "
        f"{scen.simulation.integrator} at {scen.simulation.timestep_s * 1e3:g} ms: "
        f"{reference_wall:.2f} s"
    )
    out.print(
        f"{'integrator':<13} {'dt (ms)':>8} {'worst error %':>14} {'metric':<34} {'time x':>7}"
    )
    for integrator in ("implicitfast", "euler", "rk4"):
        for dt in args.steps:
            trial = dataclasses.replace(
                scen,
                simulation=dataclasses.replace(
                    scen.simulation, timestep_s=dt, integrator=integrator
                ),
            )
            if dt >= config.max_stable_timestep(trial):
                out.print(f"{integrator:<13} {dt * 1e3:8.3g}  unstable for the stiffest design")
                continue
            error, metric, wall = worst_error(trial, designs, args.repeat)
            out.print(
                f"{integrator:<13} {dt * 1e3:8.3g} {100 * error:14.3f} {metric:<34} "
                f"{wall / reference_wall:7.2f}"
            )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
