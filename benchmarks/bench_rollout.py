"""Throughput of batched quarter-car evaluation (a benchmark, not a test).

100 designs x 22.5 s of road at 1 kHz (2.25 M steps), in one process so that the
ratios are fair on a shared, noisy machine:

- plain Python ``mj_step`` loop, one design after another (baseline);
- minimal ``mujoco.rollout`` of the same MJCF: precomputed states and controls,
  nothing else, 1 and all threads;
- suspga's BatchSimulator (parameters by name, equilibrium, road control,
  response extraction), one model per design and packed (designs as separate trees
  of one model, the pack size chosen as the Evaluator does), and the Evaluator
  (packed, plus all metrics), 1 and all threads;
- MuJoCo's default pipeline (the MJCF's disable flags cleared), for us/step.

Then the timestep sweep: the largest dt whose metrics stay within 0.5 % of the
exact linear solution on the sine and the measured rough road.

Run: python benchmarks/bench_rollout.py [--designs 100] [--seconds 22.5] [--repeat 5]
     [--no-sweep] [--pack-sweep] [--docs]
(--docs writes the output, with the command and date, into docs/performance.md)
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
from _timing import Report
from mujoco import rollout as mj_rollout

from suspga import config
from suspga.config.scenario import Scenario
from suspga.ride.objectives import objective
from suspga.roads.files import read_profile
from suspga.roads.profile import ProfileRoad
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, build_pack, write_parameters
from suspga.sim.rollout import BatchSimulator, default_threads

ROOT = Path(__file__).resolve().parent.parent
FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


def cpu_times() -> np.ndarray | None:
    """This machine's cumulative CPU times (user .. steal) from /proc/stat, or None."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:9]
    except OSError:
        return None
    return np.array([float(v) for v in fields])


def best_of(repeat, fn):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def make_scenario(seconds: float, timestep: float = 0.001) -> Scenario:
    data = {
        "name": "bench",
        "vehicle": {"tire_damping": 850.0},
        "road": {
            "kind": "sine",
            "wavelength": 24.4,
            "amplitude": 0.051,
            "length": 24.4 * seconds,
            "start": "sin",
        },
        "speed": 24.4,
        "simulation": {"timestep": timestep},
        "design": {"ks": [40000, 170000], "cs": [10000, 140000]},
    }
    return config.from_mapping(data)


def throughput(args, out: Report) -> None:
    scen = make_scenario(args.seconds)
    rng = np.random.default_rng(0)
    designs = [
        {"ks": float(k), "cs": float(c)}
        for k, c in zip(
            rng.uniform(40000, 170000, args.designs),
            rng.uniform(10000, 140000, args.designs),
            strict=True,
        )
    ]
    params = [scen.parameters(d) for d in designs]
    base = build_model(scen)
    road = scen.road_input()
    nstep = road.nstep
    steps = args.designs * nstep
    nthread = default_threads()

    # inputs for the minimal rollout, prepared outside the timing
    models, x0 = [], []
    for p in params:
        m = copy.copy(base)
        write_parameters(m, scen.kind, p)
        models.append(m)
        x0.append(static_equilibrium(m).state)
    x0 = np.array(x0)
    # the tyre replays the road: ctrl = kt*zg + ct*zg', (1, nstep, 1)
    ctrl = (params[0]["kt"] * road.elevation_m + params[0]["ct"] * road.velocity_mps)[None, :, None]

    def plain():
        for m, s in zip(models, x0, strict=True):
            d = mujoco.MjData(m)
            mujoco.mj_setState(m, d, s, FULL)
            for k in range(nstep):
                d.ctrl[0] = ctrl[0, k, 0]
                mujoco.mj_step(m, d)

    default_model = copy.copy(base)
    default_model.opt.disableflags = 0  # MuJoCo's default pipeline
    default_models = []
    for p in params:
        m = copy.copy(default_model)
        write_parameters(m, scen.kind, p)
        default_models.append(m)

    counts = sorted({1, nthread})
    pools = {n: mj_rollout.Rollout(nthread=n) for n in counts}
    datas = {n: [mujoco.MjData(base) for _ in range(n)] for n in counts}
    sims = {n: BatchSimulator(base, scen.kind, road, nthread=n) for n in counts}
    packed = {
        n: BatchSimulator(
            base, scen.kind, road, nthread=n, packer=lambda size: build_pack(scen, size)
        )
        for n in counts
    }
    evaluators = {n: Evaluator(scen, threads=n) for n in counts}
    variants = {"plain mj_step loop": plain}
    for n in counts:
        variants[f"minimal rollout, {n} thread(s)"] = lambda n=n: pools[n].rollout(
            models, datas[n], x0, ctrl, nstep=nstep
        )
        variants[f"suspga BatchSimulator, {n} thread(s)"] = lambda n=n: list(
            sims[n].simulate(params)
        )
        variants[f"suspga packed (auto), {n} thread(s)"] = lambda n=n: list(
            packed[n].simulate(params)
        )
        variants[f"suspga Evaluator (+metrics), {n} thread(s)"] = lambda n=n: evaluators[
            n
        ].evaluate(designs)
    variants["MuJoCo default pipeline, 1 thread"] = lambda: pools[1].rollout(
        default_models, datas[1], x0, ctrl, nstep=nstep
    )
    for fn in variants.values():  # warm up: first calls allocate models and buffers
        fn()
    # interleaved rounds, the median of each: drift on a shared machine hits all alike
    cpu0 = cpu_times()
    times = {name: [] for name in variants}
    for _ in range(args.repeat):
        for name, fn in variants.items():
            times[name].append(best_of(1, fn))
    rows = {name: float(np.median(t)) for name, t in times.items()}
    for n in counts:
        pools[n].__exit__(None, None, None)
        sims[n].close()
        packed[n].close()
        evaluators[n].close()

    base_t = rows["plain mj_step loop"]
    out.print(
        f"{args.designs} designs x {args.seconds} s at 1 kHz = {steps / 1e6:.2f} M steps, "
        f"{nthread} cores, median of {args.repeat} interleaved rounds\n"
    )
    out.print(f"{'path':<44} {'s':>7} {'M steps/s':>10} {'us/step':>8} {'x plain':>8}")
    for name, t in rows.items():
        out.print(
            f"{name:<44} {t:7.3f} {steps / t / 1e6:10.3f} {t / steps * 1e6:8.3f} {base_t / t:8.2f}"
        )
    n = nthread
    minimal_n = rows[f"minimal rollout, {n} thread(s)"]
    sim_1, sim_n = (
        rows["suspga BatchSimulator, 1 thread(s)"],
        rows[f"suspga BatchSimulator, {n} thread(s)"],
    )
    ev_1 = rows["suspga Evaluator (+metrics), 1 thread(s)"]
    ev_n = rows[f"suspga Evaluator (+metrics), {n} thread(s)"]
    min_1 = rows["minimal rollout, 1 thread(s)"]
    pk_1 = rows["suspga packed (auto), 1 thread(s)"]
    pk_n = rows[f"suspga packed (auto), {n} thread(s)"]
    out.print()
    out.print(
        f"packed / one model per design throughput: 1 thread {sim_1 / pk_1:.2f}x, "
        f"{n} threads {sim_n / pk_n:.2f}x"
    )
    if n > 1:
        out.print(
            f"speed-up 1 -> {n} threads: packed {pk_1 / pk_n:.3f}, minimal rollout "
            f"{min_1 / minimal_n:.3f} (ratio {(pk_1 / pk_n) / (min_1 / minimal_n):.3f})"
        )
    out.print(f"BatchSimulator / minimal rollout speed, {n} threads: {minimal_n / sim_n:.3f}")
    out.print(f"Evaluator / minimal rollout speed, {n} threads:      {minimal_n / ev_n:.3f}")
    if n > 1:
        out.print(
            f"speed-up 1 -> {n} threads: minimal {min_1 / minimal_n:.3f}, "
            f"BatchSimulator {sim_1 / sim_n:.3f}, Evaluator {ev_1 / ev_n:.3f}"
        )
    out.print(
        f"us/step, 1 thread: suspga model {min_1 / steps * 1e6:.3f}, "
        f"MuJoCo default pipeline {rows['MuJoCo default pipeline, 1 thread'] / steps * 1e6:.3f}"
    )
    cpu1 = cpu_times()
    if cpu0 is not None and cpu1 is not None:
        # a virtual machine's steal time: what the host gave to others while we ran
        d = cpu1 - cpu0
        out.print(f"CPU steal during the timings: {d[7] / d.sum():.1%} of this machine's CPU time")


def pack_sweep(args, out: Report) -> None:
    """Throughput per pack size on one thread, 200 designs (so that a pack of 200 exists)."""
    scen = make_scenario(args.seconds)
    rng = np.random.default_rng(1)
    params = [
        scen.parameters({"ks": float(k), "cs": float(c)})
        for k, c in zip(
            rng.uniform(40000, 170000, 200), rng.uniform(10000, 140000, 200), strict=True
        )
    ]
    base, road = build_model(scen), scen.road_input()
    sizes = (1, 10, 50, 100, 200)
    sims = {
        p: BatchSimulator(
            base,
            scen.kind,
            road,
            nthread=1,
            packer=lambda size: build_pack(scen, size),
            pack_size=p,
            max_batch_bytes=1 << 31,  # all 200 designs in one chunk: a pack of 200 is one
        )
        for p in sizes
    }
    if any(sim.chunk < len(params) for sim in sims.values()):
        raise SystemExit("pack sweep: 200 designs do not fit in one chunk")
    for sim in sims.values():  # the first call allocates each pack size's buffers
        list(sim.simulate(params))
    times = {p: [] for p in sizes}
    for _ in range(args.repeat):
        for p, sim in sims.items():
            times[p].append(best_of(1, lambda sim=sim: list(sim.simulate(params))))
    for sim in sims.values():
        sim.close()
    steps = len(params) * road.nstep
    one = float(np.median(times[1]))
    out.print(f"\npack size sweep: 200 designs x {args.seconds} s at 1 kHz, 1 thread, median")
    out.print(f"{'designs per pack':>17} {'s':>8} {'M car-steps/s':>14} {'x unpacked':>11}")
    for p in sizes:
        t = float(np.median(times[p]))
        out.print(f"{p:>17} {t:8.3f} {steps / t / 1e6:14.3f} {one / t:11.2f}")


def timestep_sweep(out: Report) -> None:
    spread = [
        {"ks": k, "cs": c}
        for k in (40000.0, 105000.0, 170000.0)
        for c in (10000.0, 75000.0, 140000.0)
    ]
    sorel = ROOT / "tests" / "data" / "sorel_profile_1.txt"
    out.print(
        "\nlargest relative error against the exact linear solution, 9 designs over the bounds"
    )
    out.print(
        f"{'road':<12} {'integrator':<12} {'dt (ms)':>8} {'worst metric':<28} {'error %':>8} "
        f"{'worst w/o jerk':<28} {'error %':>8}"
    )
    # (road, tyre contact length m, integrator): the point follower of the report, then a
    # 0.25 m enveloping tyre, whose jerk has a converged peak (docs/design.md)
    cases = [
        ("sine", 0.0, "implicitfast"),
        ("rough", 0.0, "implicitfast"),
        ("rough", 0.25, "implicitfast"),
        ("rough", 0.25, "rk4"),
    ]
    for road_name, envelope, integrator in cases:
        label = road_name if not envelope else f"{road_name}+tyre"
        for dt in (0.004, 0.002, 0.001, 0.0005):
            scen = make_scenario(10.0, dt)
            scen = dataclasses.replace(
                scen,
                road_envelope_m=envelope,
                simulation=dataclasses.replace(scen.simulation, integrator=integrator),
            )
            if road_name == "rough":
                scen = dataclasses.replace(scen, road=ProfileRoad(read_profile(sorel), str(sorel)))
            if dt >= config.max_stable_timestep(scen):
                out.print(f"{label:<12} {integrator:<12} {dt * 1e3:8.2f}  unstable")
                continue
            with Evaluator(scen) as ev:
                sim = ev.evaluate(spread)
            params = [scen.parameters(d) for d in spread]
            exact = scen.kind.ride_metrics(scen.kind.exact(params, scen.road_input), params)
            exact["objective"] = objective(exact, scen.objective)
            err = {k: float(np.max(np.abs(sim.metrics[k] / exact[k] - 1))) * 100 for k in exact}
            worst = max(err, key=err.get)
            rest = {k: v for k, v in err.items() if k != "max_abs_body_jerk"}
            worst2 = max(rest, key=rest.get)
            out.print(
                f"{label:<12} {integrator:<12} {dt * 1e3:8.2f} {worst:<28} {err[worst]:8.3f} "
                f"{worst2:<28} {rest[worst2]:8.3f}"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=100)
    parser.add_argument("--seconds", type=float, default=22.5)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-sweep", action="store_true", help="skip the timestep sweep")
    parser.add_argument("--pack-sweep", action="store_true", help="throughput per pack size")
    parser.add_argument(
        "--docs", action="store_true", help="also write the output into docs/performance.md"
    )
    args = parser.parse_args()
    out = Report("rollout", "python benchmarks/bench_rollout.py " + " ".join(sys.argv[1:]))
    throughput(args, out)
    if args.pack_sweep:
        pack_sweep(args, out)
    if not args.no_sweep:
        timestep_sweep(out)
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
