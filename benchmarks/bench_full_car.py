"""The full car: the timesteps that hold the exact 7-DOF reference, packed against
one-model-per-design throughput, and the shipped NSGA-II study (a benchmark, not a test).

1. Timesteps: for each integrator and timestep, the worst relative error of any
   metric against the exact linear full car over five designs (the middle of the
   bounds and four seeded ones) on the scenario's whole road; the largest that holds
   0.5 % per integrator.
2. Packing: the same designs simulated in packs (the evaluator's default choice)
   and one model per design, one thread, interleaved repeats, medians; us per
   car-step and their ratio.
3. The study: ``suspga optimize`` as a user runs it (its NSGA-II settings).

Run: python benchmarks/bench_full_car.py [SCENARIO] [--repeat 5] [--steps ...] [--docs]
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time

import numpy as np
from _timing import Report

import suspga
from suspga import config
from suspga.sim.evaluation import Evaluator

TOL = 0.005


def exact_metrics(scen: config.Scenario, designs: list[dict]) -> dict[str, np.ndarray]:
    params = [scen.parameters(d) for d in designs]
    kind = scen.kind
    metrics = kind.ride_metrics(kind.exact(params, scen.road_input), params, body_freq="spring")
    return metrics


def sweep(scen: config.Scenario, designs: list[dict], steps: list[float], out: Report) -> None:
    out.print(
        f"timesteps: worst relative error of any metric over {len(designs)} designs, "
        f"{scen.road.length_m:g} m at {scen.speed_mps:g} m/s"
    )
    out.print(f"  {'integrator':<13}{'dt (ms)':>8}{'worst %':>9}  metric")
    holds: dict[str, list[float]] = {}
    for dt in steps:
        at_dt = dataclasses.replace(
            scen, simulation=dataclasses.replace(scen.simulation, timestep_s=dt)
        )
        exact = exact_metrics(at_dt, designs)
        for integrator in ("implicitfast", "euler", "rk4"):
            trial = dataclasses.replace(
                at_dt, simulation=dataclasses.replace(at_dt.simulation, integrator=integrator)
            )
            if dt >= config.max_stable_timestep(trial):
                out.print(f"  {integrator:<13}{dt * 1e3:8.3g}  unstable")
                continue
            with Evaluator(trial) as ev:
                sim = ev.evaluate(designs)
            errors = {k: float(np.max(np.abs(sim.metrics[k] / exact[k] - 1))) for k in exact}
            name = max(errors, key=errors.get)
            out.print(f"  {integrator:<13}{dt * 1e3:8.3g}{100 * errors[name]:9.3f}  {name}")
            if errors[name] <= TOL:
                holds.setdefault(integrator, []).append(dt)
    for integrator in ("implicitfast", "euler", "rk4"):
        best = max(holds.get(integrator, []), default=None)
        out.print(
            f"  {integrator}: largest timestep within 0.5 %: "
            + (f"{best * 1e3:g} ms" if best else "none of these")
        )
    out.print()


def packing(
    scen: config.Scenario, designs: list[dict], repeat: int, sizes: list[int], out: Report
) -> None:
    """us per car-step for each pack size (1: one model per design), one thread,
    interleaved repeats, medians."""
    steps = len(designs) * scen.nstep
    evaluators = {size: Evaluator(scen, threads=1, pack_size=size) for size in sizes}
    times: dict[int, list[float]] = {size: [] for size in sizes}
    try:
        for ev in evaluators.values():
            ev.evaluate(designs[:2])  # warm: buffers, packs
        for _ in range(repeat):
            for size, ev in evaluators.items():
                t0 = time.perf_counter()
                ev.evaluate(designs)
                times[size].append(time.perf_counter() - t0)
    finally:
        for ev in evaluators.values():
            ev.close()
    med = {k: statistics.median(v) for k, v in times.items()}
    out.print(
        f"packing: {len(designs)} designs x {scen.nstep} steps, "
        f"{scen.simulation.integrator} {scen.simulation.timestep_s * 1e3:g} ms, 1 thread, "
        f"median of {repeat} interleaved"
    )
    out.print(f"  {'designs per pack':<18}{'s':>8}{'us/car-step':>13}{'vs 1':>7}")
    for size, t in med.items():
        out.print(f"  {size:<18}{t:8.3f}{1e6 * t / steps:13.3f}{med[sizes[0]] / t:6.2f}x")
    out.print()


def study(scen: config.Scenario, out: Report) -> None:
    t0 = time.perf_counter()
    r = suspga.optimize(scen)
    wall = time.perf_counter() - t0
    spec = scen.pareto
    extra = r.weighted_optimum["simulations"] if r.weighted_optimum else 0
    out.print(
        f"study (suspga optimize: NSGA-II, population {spec.population}, {spec.generations} "
        f"generations, seed {spec.seed}, then the weighted-sum polish): {wall:.1f} s end to "
        f"end; NSGA-II {r.wall_s:.1f} s for {r.simulations} simulations, polish {extra} more; "
        f"front of {len(r.front)} designs"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="scenarios/full_car_iso.yaml")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--designs", type=int, default=100, help="designs in the packing run")
    parser.add_argument("--checked", type=int, default=5, help="designs in the timestep sweep")
    parser.add_argument("--steps", type=float, nargs="+", default=[0.000125, 0.00025, 0.0005])
    parser.add_argument("--packs", type=int, nargs="+", default=[1, 10, 50, 100])
    parser.add_argument("--no-study", action="store_true")
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    scen = suspga.load(args.scenario)
    out = Report("full-car", "python benchmarks/bench_full_car.py " + " ".join(sys.argv[1:]))
    rng = np.random.default_rng(15)
    genes = scen.genes
    seeded = [
        {g.name: float(rng.uniform(g.low, g.high)) for g in genes} for _ in range(args.designs)
    ]
    sweep(scen, [{g.name: g.midpoint for g in genes}, *seeded[: args.checked - 1]], args.steps, out)
    packing(scen, seeded, args.repeat, args.packs, out)
    if not args.no_study:
        study(scen, out)
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
