"""The shipped hardpoint study as ``suspga hardpoints`` runs it, against CMA-ES on the
same problem (a study, not a test; docs/linkage.md).

``scenarios/hardpoints/hmmwv_front_bump_steer.yaml``: the HMMWV front's tie rod ends
and upper-arm pivots as genes, no bump steer and a -15 deg/m camber gain as targets
(each within its scale of 0.5 deg/m), the roll centre and motion ratio in windows. The
GA runs with its defaults and stop rules for each seed; CMA-ES (``cma``, the
``bench`` extra: ``pip install -e '.[bench]'``) minimises the same penalised objective in
the genes' normalised box from the file's points (sigma 0.25, its default population,
bounds handled by ``cma``), stopping on its own rules or at ``--budget`` sweeps. Both
evaluate through the same cached problem, one MuJoCo sweep a design. Reported per run:
the sweeps until a design first meets the study, the sweeps at stop, and the final
design's metrics.

Run: python benchmarks/bench_hardpoints.py [--seeds 3] [--budget 1500]
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from suspga.linkage import study as hardpoints  # noqa: E402

STUDY = ROOT / "scenarios" / "hardpoints" / "hmmwv_front_bump_steer.yaml"
SHOWN = ("bump_steer_deg_per_m", "camber_gain_deg_per_m", "roll_centre_height_design_m",
         "motion_ratio_design")  # fmt: skip


def watched(study):
    """The study's problem and the sweeps until a design first meets it (a list that
    fills in: [sweeps] once met)."""
    problem = hardpoints.problem_of(study)
    first: list[int] = []

    def listen(records) -> None:
        for r in records:
            if (
                not first
                and not r.cached
                and r.failure is None
                and hardpoints.met(study, r.metrics)
            ):
                first.append(problem.simulations)

    problem.listeners.append(listen)
    return problem, first


def cma_run(study, seed: int, budget: int):
    """CMA-ES from the file's points: (best genes, objective, problem, first-met)."""
    import cma

    problem, first = watched(study)
    space = study.space
    start = hardpoints.file_genes(study)
    es = cma.CMAEvolutionStrategy(
        space.normalise(start), 0.25,
        {"bounds": [0.0, 1.0], "seed": seed + 1, "maxfevals": budget, "verbose": -9},
    )  # fmt: skip
    while not es.stop():
        u = np.array(es.ask())
        es.tell(list(u), list(problem(space.denormalise(u))))
    x = problem.best()
    return x, float(problem.lookup(x)[0]), problem, first


def row(label: str, seed: int, f: float, problem, first, study, x) -> tuple:
    metrics = problem.lookup(x)[1]
    shown = "  ".join(f"{metrics[k]:8.4g}" for k in SHOWN)
    reached = first[0] if first else None
    ok = hardpoints.met(study, metrics)
    print(f"  {label:<7} {seed:>4} {f:10.4g} {reached if reached else '-':>7} "
          f"{problem.simulations:>6}  {shown}  {'met' if ok else 'not met'}",
          flush=True)  # fmt: skip
    return reached, problem.simulations, ok


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--budget", type=int, default=1500, help="CMA-ES's sweeps at most")
    args = parser.parse_args()
    study = hardpoints.load(STUDY)
    files = study.space.design(hardpoints.file_genes(study))
    at_file = hardpoints.Evaluator(study).evaluate([files])
    print(f"{study.name}: targets {dict(study.targets)}; at the file's points "
          + ", ".join(f"{k} {at_file.metrics[k][0]:.4g}" for k in SHOWN)
          + f", objective {at_file.metrics['objective'][0]:.4g}")  # fmt: skip
    print(f"  {'optimiser':<7} {'seed':>4} {'objective':>10} {'to meet':>7} {'sweeps':>6}  "
          + "  ".join(f"{k[:8]:>8}" for k in SHOWN))  # fmt: skip
    summary: dict[str, list] = {"GA": [], "CMA-ES": []}
    for seed in range(args.seeds):
        problem, first = watched(study)
        got = hardpoints.run(study, seed, problem)
        summary["GA"].append(row("GA", seed, got.metrics["objective"], problem, first, study,
                                 got.result.best))  # fmt: skip
    for seed in range(args.seeds):
        x, f, problem, first = cma_run(study, seed, args.budget)
        summary["CMA-ES"].append(row("CMA-ES", seed, f, problem, first, study, x))
    for label, rows in summary.items():
        reached = [r for r, _, _ in rows if r is not None]
        print(f"{label}: met in {sum(m for _, _, m in rows)}/{len(rows)} runs; median sweeps "
              f"to meet {statistics.median(reached) if reached else '-'}, at stop "
              f"{statistics.median(s for _, s, _ in rows)}")  # fmt: skip


if __name__ == "__main__":
    main()
