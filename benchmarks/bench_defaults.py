"""What a user gets from ``suspga optimize`` with its defaults (a benchmark, not a test).

For each two-gene scenario and seed, the GA runs exactly as ``suspga optimize`` runs it
(the scenario's GA settings and stop rules, no target, no budget of ours), and its
final design is scored against the truth: the scenario's landscape optimum
(``suspga landscape``: a grid polished from its best local minima), computed once per
scenario with the same evaluator. Reported per run: the excess of the final objective
over the truth, simulations, evaluations, generations, wall time and stop reason; per
scenario the share of seeds within 0.5 % at stop and the median simulations at stop.

The problems: the suite in benchmarks/problems/ (ten scenarios the defaults were not
tuned on, two to six genes; their truths in benchmarks/problems/truth.json, made by
benchmarks/make_truth.py) with ``--suite``, or the scenarios named (a two-gene one
without a recorded truth gets its landscape here).

With ``--widths 1 2 8 32`` it runs each two-gene problem at each batch width W (the
designs an executor of that width evaluates at once; widths beyond the cores are run on
this machine's threads, their cost counted in sequential evaluation rounds, a cluster's
round trips) and reports per W: the share within 0.5 % at stop, the median rounds to
within 0.5 % (the first generation whose best is there) and at stop, and the ratios
to W = 2.

Run: python benchmarks/bench_defaults.py [SCENARIO ...] [--suite] [--seeds 10] [--grid 41]
     [--no-polish] [--widths W ...] [--docs]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from _timing import Report

import suspga
from suspga.config.scenario import Scenario
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.sim.evaluation import Evaluator

DEFAULT_SCENARIOS = ("scenarios/paper_pa42.yaml", "scenarios/paper_sine.yaml")
PROBLEMS = Path(__file__).resolve().parent / "problems"
WITHIN = 0.005  # 0.5 %


def truth(scen: Scenario, grid: int) -> float:
    """The landscape optimum's objective."""
    with Evaluator(scen) as ev:
        problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
        return landscape(problem, grid=grid).optimum_objective


def problem_truth(
    out: Report, path: Path, scen: Scenario, recorded: dict, grid: int
) -> float | None:
    """The recorded truth of a suite problem, else a two-gene scenario's landscape."""
    if path.stem in recorded and path.resolve().parent == PROBLEMS:
        f_star = recorded[path.stem]["objective"]
        out.print(f"{scen.name}: {len(scen.genes)} genes, truth {f_star:.6g} (truth.json)")
        return f_star
    if len(scen.genes) == 2:
        t0 = time.perf_counter()
        f_star = truth(scen, grid)
        out.print(
            f"{scen.name}: truth {f_star:.6g} (landscape, grid {grid}, "
            f"{time.perf_counter() - t0:.0f} s)"
        )
        return f_star
    out.print(f"{scen.name}: {len(scen.genes)} genes and no recorded truth, skipped")
    return None


def widths_table(out: Report, paths: list[Path], recorded: dict, args) -> None:
    """Rounds per batch width over the two-gene problems (``--widths``)."""
    per_width = {w: {"within": 0, "runs": 0, "to": [], "stop": [], "sims": []} for w in args.widths}
    for path in paths:
        scen = suspga.load(path)
        if len(scen.genes) != 2:
            continue
        f_star = problem_truth(out, path, scen, recorded, args.grid)
        out.print(f"  {'W':>3} {'within':>7} {'rounds to 0.5 %':>16} {'at stop':>8} {'sims':>6}")
        for w in args.widths:
            rows = []
            for seed in range(args.seeds):
                r = suspga.optimize(scen, seed=seed, batch=w)
                reached = [g.rounds for g in r.history if g.best <= f_star * (1 + WITHIN)]
                rows.append((r.objective / f_star - 1.0, reached[0] if reached else None, r))
            within = sum(e <= WITHIN for e, _, _ in rows)
            to = [t for _, t, _ in rows if t is not None]
            med_to = statistics.median(to) if len(to) > len(rows) / 2 else float("inf")
            med_stop = statistics.median(r.rounds for _, _, r in rows)
            med_sims = statistics.median(r.simulations for _, _, r in rows)
            out.print(
                f"  {w:>3} {f'{within}/{len(rows)}':>7} {med_to:>16g} {med_stop:>8g} {med_sims:>6g}"
            )
            acc = per_width[w]
            acc["within"] += within
            acc["runs"] += len(rows)
            acc["to"].append(med_to)
            acc["stop"].append(med_stop)
            acc["sims"].append(med_sims)
    out.print("\nmedian over the two-gene problems of each problem's median:")
    out.print(f"{'W':>3} {'within 0.5 %':>13} {'rounds to 0.5 %':>16} {'at stop':>8} {'sims':>6}")
    base = per_width.get(2)
    for w, acc in per_width.items():
        to, stop = statistics.median(acc["to"]), statistics.median(acc["stop"])
        ratio = ""
        if base is not None:
            ratio = (
                f"   W=2 / W={w}: {statistics.median(base['to']) / to:.2f}x to 0.5 %, "
                f"{statistics.median(base['stop']) / stop:.2f}x at stop"
            )
        share = f"{acc['within']}/{acc['runs']}"
        out.print(
            f"{w:>3} {share:>13} {to:>16g} {stop:>8g} {statistics.median(acc['sims']):>6g}{ratio}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*")
    parser.add_argument("--suite", action="store_true", help="the problems of benchmarks/problems")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--no-polish", action="store_true", help="the GA without its final polish (before/after)"
    )
    parser.add_argument("--grid", type=int, default=41)
    parser.add_argument(
        "--widths", type=int, nargs="+", default=None, help="batch widths W (rounds table)"
    )
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    name = "defaults-widths" if args.widths else "defaults"
    out = Report(name, "python benchmarks/bench_defaults.py " + " ".join(sys.argv[1:]))
    paths = [Path(p) for p in args.scenarios]
    if args.suite:
        paths += sorted(PROBLEMS.glob("p*.yaml"))
    paths = paths or [Path(p) for p in DEFAULT_SCENARIOS]
    recorded = json.loads((PROBLEMS / "truth.json").read_text())
    if args.widths:
        widths_table(out, paths, recorded, args)
        out.write_docs(args.docs)
        return
    summary = []
    for path in paths:
        scen = suspga.load(path)
        f_star = problem_truth(out, path, scen, recorded, args.grid)
        if f_star is None:
            continue
        out.print(
            f"  {'seed':>4} {'excess %':>9} {'sims':>5} {'evals':>6} {'gens':>5} "
            f"{'wall s':>7}  stop"
        )
        rows = []
        for seed in range(args.seeds):
            run = suspga.edit(scen, {"ga.polish": False}) if args.no_polish else scen
            t0 = time.perf_counter()
            r = suspga.optimize(run, seed=seed)
            wall = time.perf_counter() - t0
            excess = r.objective / f_star - 1.0
            rows.append((excess, r.simulations))
            out.print(
                f"  {seed:>4} {100 * excess:9.3f} {r.simulations:>5} {r.evaluations:>6} "
                f"{r.generations:>5} {wall:7.2f}  {r.stop_reason}"
            )
        within = sum(e <= WITHIN for e, _ in rows)
        median = statistics.median(s for _, s in rows)
        out.print(
            f"  within 0.5 % at stop: {within}/{len(rows)}; median simulations at stop "
            f"{median:g}; worst excess {100 * max(e for e, _ in rows):.3f} %\n"
        )
        summary.append((scen.name, len(scen.genes), within, len(rows), median))
    out.print(f"{'problem':<30}{'genes':>6}{'within 0.5 %':>14}{'median sims':>13}")
    for name, genes, within, runs, median in summary:
        out.print(f"{name:<30}{genes:>6}{f'{within}/{runs}':>14}{median:>13g}")
    total, runs = sum(w for _, _, w, _, _ in summary), sum(r for _, _, _, r, _ in summary)
    out.print(f"all runs within 0.5 % at stop: {total}/{runs} ({100 * total / max(runs, 1):.0f} %)")
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
