"""The nonlinear quarter car: its cost per step against the linear one, the timesteps
that hold the scipy reference, and the shipped pothole study (a benchmark, not a test).

1. Cost: the same designs over the same road, one thread, the car with every
   component (bilinear damper, both stops, lift-off tyre) against the linear car
   (joint damping, no stops, a linear tyre), interleaved repeats, medians; us per
   car-step and their ratio.
2. Timesteps: for each integrator and timestep, the worst disagreement with the
   scipy reference (``reference.nonlinear.agreement``: 1.0 is the tolerance, 0.5 % or
   4 samples of a time) over five designs (the middle of the bounds and four seeded
   ones) at every speed; the largest timestep that holds per integrator.
3. The study: ``suspga optimize`` as a user runs it (defaults, stop rules on).

Run: python benchmarks/bench_nonlinear.py [SCENARIO] [--repeat 5] [--steps ...] [--docs]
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
from suspga.config.components import section_keys
from suspga.reference import nonlinear as nr
from suspga.sim.evaluation import Evaluator
from suspga.vehicles import KINDS


def linear_twin(scen: config.Scenario, cs: float) -> config.Scenario:
    """The scenario's car with every component at its linear setting, at its first
    speed only."""
    data = {k: v for k, v in scen.raw.items() if k != "speed_combine"}
    data["speed"] = scen.speed_mps
    linear = KINDS[scen.kind_name]
    sections = section_keys(linear.corners)
    vehicle = {k: v for k, v in data["vehicle"].items() if k not in sections}
    for corner in linear.corners:  # a linear damper where a nonlinear one was
        vehicle[linear.parameters[corner.cs].key] = cs
    data["vehicle"] = vehicle
    data["design"] = {k: v for k, v in data["design"].items() if k in linear.parameters}
    data["objective"] = {"kind": "metric", "metric": linear.default_metric}
    return config.from_mapping(data, file=scen.source, base_dir=scen.model_path.parent)


def cost(scen: config.Scenario, designs: list[dict], repeat: int, out: Report) -> None:
    """us per car-step, nonlinear against linear, one thread, interleaved."""
    one = scen.at_speed(scen.speeds[0])
    twin = linear_twin(one, 3000.0)
    steps = len(designs) * one.nstep
    times: dict[str, list[float]] = {"linear": [], "nonlinear": []}
    with Evaluator(twin, threads=1) as lin, Evaluator(one, threads=1) as non:
        ks_only = [{k: v for k, v in d.items() if k in twin.kind.parameters} for d in designs]
        lin.evaluate(ks_only), non.evaluate(designs)  # warm: buffers, packs
        for _ in range(repeat):
            for name, ev, ds in (("linear", lin, ks_only), ("nonlinear", non, designs)):
                t0 = time.perf_counter()
                ev.evaluate(ds)
                times[name].append(time.perf_counter() - t0)
    out.print(
        f"cost: {len(designs)} designs x {one.nstep} steps at {one.speed_mps:g} m/s, "
        f"{one.simulation.integrator} {one.simulation.timestep_s * 1e3:g} ms, 1 thread, "
        f"median of {repeat} interleaved"
    )
    med = {k: statistics.median(v) for k, v in times.items()}
    for name in ("linear", "nonlinear"):
        out.print(f"  {name:<10} {med[name]:7.3f} s  {1e6 * med[name] / steps:6.3f} us/car-step")
    out.print(f"  nonlinear / linear: {med['nonlinear'] / med['linear']:.2f}x\n")


def sweep(scen: config.Scenario, designs: list[dict], steps: list[float], out: Report) -> None:
    """Worst agreement score per integrator and timestep; the largest that holds. The
    reference is computed once per timestep (its output grid) for every integrator."""
    out.print(
        f"timesteps: worst disagreement over {len(designs)} designs x {len(scen.speeds)} speeds"
    )
    rows: dict[str, list[tuple[float, float, str]]] = {}
    for dt in steps:
        at_dt = dataclasses.replace(
            scen, simulation=dataclasses.replace(scen.simulation, timestep_s=dt)
        )
        refs = {
            (speed, i): nr.scenario_metrics(at_dt.at_speed(speed), design)
            for speed in scen.speeds
            for i, design in enumerate(designs)
        }
        for integrator in ("rk4", "implicitfast", "euler"):
            trial = dataclasses.replace(
                at_dt, simulation=dataclasses.replace(at_dt.simulation, integrator=integrator)
            )
            if dt >= config.max_stable_timestep(trial):
                rows.setdefault(integrator, []).append((dt, np.inf, "unstable"))
                continue
            worst, metric = 0.0, ""
            for speed in trial.speeds:
                one = trial.at_speed(speed)
                with Evaluator(one) as ev:
                    sim = ev.evaluate(designs)
                for i, design in enumerate(designs):
                    scores = nr.agreement(
                        sim.row(i),
                        refs[(speed, i)],
                        dt=dt,
                        weight_n=one.parameters(design)["ms"] * 9.81,
                    )
                    name = max(scores, key=scores.get)
                    if scores[name] > worst:
                        worst, metric = scores[name], f"{name} at {speed:g} m/s"
            rows.setdefault(integrator, []).append((dt, worst, metric))
    out.print(f"  {'integrator':<13}{'dt (ms)':>8}{'worst':>8}  metric")
    for integrator, results in rows.items():
        for dt, worst, metric in results:
            out.print(f"  {integrator:<13}{dt * 1e3:8.3g}{worst:8.2f}  {metric}")
        holding = [dt for dt, worst, _ in results if worst <= 1.0]
        out.print(
            f"  {integrator}: largest timestep that holds: "
            + (f"{max(holding) * 1e3:g} ms" if holding else "none of these")
        )
    out.print()


def study(scen: config.Scenario, out: Report) -> None:
    t0 = time.perf_counter()
    r = suspga.optimize(scen)
    wall = time.perf_counter() - t0
    best = ", ".join(f"{k} {v:.4g}" for k, v in r.best.items())
    out.print(
        f"study ({scen.algorithm}, seed {scen.ga.seed}, defaults): {wall:.1f} s, "
        f"{r.simulations} simulations, stopped: {r.stop_reason}\n  best {best}; "
        f"objective {r.objective:.5g}; in the air "
        + ", ".join(f"{k} {v:.4g} s" for k, v in r.metrics.items() if "airborne_time" in k)
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="scenarios/quarter_car_pothole.yaml")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--designs", type=int, default=100, help="designs in the cost run")
    parser.add_argument("--checked", type=int, default=5, help="designs in the timestep sweep")
    parser.add_argument("--steps", type=float, nargs="+", default=[0.00025, 0.0005, 0.001, 0.002])
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    scen = suspga.load(args.scenario)
    out = Report(
        "nonlinear-" + scen.name, "python benchmarks/bench_nonlinear.py " + " ".join(sys.argv[1:])
    )
    rng = np.random.default_rng(14)
    genes = scen.genes
    seeded = [
        {g.name: float(rng.uniform(g.low, g.high)) for g in genes} for _ in range(args.designs)
    ]
    cost(scen, seeded, args.repeat, out)
    checked = [{g.name: g.midpoint for g in genes}, *seeded[: args.checked - 1]]
    sweep(scen, checked, args.steps, out)
    study(scen, out)
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
