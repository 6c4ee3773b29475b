"""What a controlled damper buys: the shipped semi-active co-design study against its
passive twin, each run as ``suspga optimize`` runs it (a benchmark, not a test).

The semi-active study is ``scenarios/quarter_car_semi_active.yaml`` (ks, c_min, c_max
and c_sky as genes); its passive twin is the same car, road, objective and limits with
a passive damper, ks and cs as genes (cs over the semi-active settings' whole range).
Each study's truth is found with the same evaluator: the passive one's landscape (a
grid polished from its best local minima, ``suspga landscape``'s method), the
semi-active one's a multi-start polish (``make_truth.multistart``: a scrambled Sobol
sample, L-BFGS-B then the compass search from its best points); both optima lie on a
constraint's edge, so each is then refined by the edge search (COBYLA on the objective
and its bounds, ``optim.polish.edge_search``) and the compass. Then the GA runs as
users run it (the scenario's settings and stop rules) for each seed, and each final
design is scored against its own study's truth: within 0.5 % or not.

Run: python benchmarks/bench_codesign.py [--seeds 5] [--grid 41] [--sample 128]
     [--starts 6] [--jobs 1] [--truth semi-active=0.453121] [--docs]

``--jobs``: seeds run in that many processes (each run is serial and deterministic, so
the rows are the same). ``--truth NAME=F``: the study's optimum from an earlier run of
this benchmark (it depends on the study alone, not on the GA), its search skipped.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import yaml
from _timing import Report
from make_truth import multistart

import suspga
from suspga.optim.polish import compass_search, edge_search
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.ride.objectives import design_parts
from suspga.sim.evaluation import Evaluator

ROOT = Path(__file__).resolve().parent.parent
SEMI_ACTIVE = ROOT / "scenarios" / "quarter_car_semi_active.yaml"
WITHIN = 0.005  # 0.5 %
SHOWN = ("wk_rms_body_accel", "max_abs_susp_travel", "rms_dynamic_tire_load_ratio")


def studies() -> dict[str, suspga.Scenario]:
    """The semi-active study and its passive twin."""
    data = yaml.safe_load(SEMI_ACTIVE.read_text())
    passive = copy.deepcopy(data)
    passive["name"] = "quarter-car-passive-twin"
    del passive["vehicle"]["control"]
    low, high = data["design"]["c_min"][0], data["design"]["c_max"][1]
    passive["design"] = {"ks": data["design"]["ks"], "cs": [low, high]}
    return {
        "passive": suspga.load(passive, base_dir=ROOT),
        "semi-active": suspga.load(data, base_dir=ROOT),
    }


def truth(scen: suspga.Scenario, args) -> tuple[dict[str, float], float, int, str]:
    """The study's optimum: design, objective, simulations, method."""
    with Evaluator(scen) as ev:
        problem = CachedObjective(
            ev.evaluate, DesignSpace.from_genes(scen.genes), parts=design_parts(scen.objective)
        )
        if len(scen.genes) == 2:
            land = landscape(problem, grid=args.grid)
            x, f = land.optimum, land.optimum_objective
            method = f"landscape, grid {args.grid}"
        else:
            x, f = multistart(problem, args.sample, args.starts)
            method = f"multi-start: Sobol {args.sample}, polish from the best {args.starts}"
        # the optimum sits on a constraint's edge: the edge search from it, then the compass
        x, f = edge_search(problem, x, f, step=0.02, min_step=1e-5, max_simulations=2000)
        x, f = compass_search(problem, x, f, step=0.001, min_step=1e-6, diagonals=True)
        method += ", then the edge search and the compass from its best"
        sims = problem.simulations
    return {g.name: float(v) for g, v in zip(scen.genes, x, strict=True)}, f, sims, method


def one_seed(label: str, seed: int) -> tuple[float, int, int, str]:
    """A GA run of one study as ``suspga optimize`` runs it: (objective, simulations,
    generations, stop reason)."""
    r = suspga.optimize(studies()[label], seed=seed)
    return r.objective, r.simulations, r.generations, r.stop_reason


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--grid", type=int, default=41)
    parser.add_argument("--sample", type=int, default=128)
    parser.add_argument("--starts", type=int, default=6)
    parser.add_argument("--jobs", type=int, default=1, help="processes for the seeds")
    parser.add_argument(
        "--truth",
        action="append",
        default=[],
        metavar="NAME=F",
        help="a study's optimum from an earlier run (its search skipped)",
    )
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    given = {k: float(v) for k, v in (t.split("=", 1) for t in args.truth)}
    out = Report("codesign", "python benchmarks/bench_codesign.py " + " ".join(sys.argv[1:]))
    best = {}
    for label, scen in studies().items():
        t0 = time.perf_counter()
        if label in given:
            f_star = given[label]
            out.print(f"{label}: truth {f_star:.6g} (given: an earlier run of this benchmark)")
        else:
            design, f_star, sims, method = truth(scen, args)
            [at] = suspga.simulate(scen, [design])
            shown = ", ".join(f"{k} {at.metrics[k]:.4g}" for k in SHOWN)
            out.print(
                f"{label}: truth {f_star:.6g} ({method}, {sims} simulations, "
                f"{time.perf_counter() - t0:.0f} s)\n  at "
                + ", ".join(f"{k} {v:.5g}" for k, v in design.items())
                + f"\n  {shown}"
            )
        out.print(f"  {'seed':>4} {'objective':>10} {'excess %':>9} {'sims':>5} {'gens':>5}  stop")
        rows = []
        seeds = range(args.seeds)
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            runs = pool.map(one_seed, [label] * len(seeds), seeds)
            for seed, (objective, simulations, generations, reason) in zip(
                seeds, runs, strict=True
            ):
                excess = objective / f_star - 1.0
                rows.append((excess, simulations))
                out.print(
                    f"  {seed:>4} {objective:10.6g} {100 * excess:9.3f} {simulations:>5} "
                    f"{generations:>5}  {reason}"
                )
        within = sum(e <= WITHIN for e, _ in rows)
        out.print(
            f"  within 0.5 % of the truth at stop: {within}/{len(rows)}; median simulations "
            f"{statistics.median(s for _, s in rows):g}; worst excess "
            f"{100 * max(e for e, _ in rows):.3f} %\n"
        )
        best[label] = f_star
    gain = 100 * (1 - best["semi-active"] / best["passive"])
    out.print(
        f"semi-active optimum {best['semi-active']:.6g} against passive {best['passive']:.6g}: "
        f"{gain:.1f} % lower Wk r.m.s. body acceleration under the same limits"
    )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
