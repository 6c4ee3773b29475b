"""The shipped passive studies, cut short (two generations of a small population, a
fixed batch), with every number of their results: what ``test_passive_unchanged``
holds to the bit against ``tests/data/passive_runs.json``.

Written from a checkout before a change that must leave passive runs alone, on the
floating-point path ``make test`` pins (numpy's and OpenBLAS's AVX2 kernels, the
Makefile's ``PINNED_FP``: AVX-512 ones round sums differently)::

    NPY_DISABLE_CPU_FEATURES=X86_V4,AVX512_ICL,AVX512_SPR OPENBLAS_CORETYPE=Haswell \
        python -m tests.sim.passive_runs --write
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import suspga

ROOT = Path(__file__).resolve().parents[2]
RECORD = ROOT / "tests" / "data" / "passive_runs.json"
SCENARIOS = (
    "paper_pa42.yaml",
    "paper_sine.yaml",
    "quarter_car_pothole.yaml",
    "quarter_car_seat.yaml",
    "quarter_car_pareto.yaml",
    "half_car_iso.yaml",
    "half_car_dampers.yaml",
    "full_car_iso.yaml",
)
SHORT = {"population": 6, "generations": 2}


def run(name: str) -> dict:
    """One study's result, every float as its hex form (exact)."""
    scen = suspga.load(ROOT / "scenarios" / name)
    batch = None if scen.algorithm == "nsga2" else 2
    r = suspga.optimize(scen, seed=1, batch=batch, **SHORT)
    out = {
        "best": {k: float(v).hex() for k, v in r.best.items()},
        "objective": float(r.objective).hex(),
        "simulations": r.simulations,
        "evaluations": r.evaluations,
        "generations": r.generations,
        "metrics": {k: float(v).hex() for k, v in sorted(r.metrics.items())},
    }
    if r.front is not None:
        out["front"] = [
            [float(v).hex() for v in (*p["design"].values(), *p["objectives"].values())]
            for p in r.front
        ]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"write {RECORD}")
    args = parser.parse_args()
    record = {name: run(name) for name in SCENARIOS}
    text = json.dumps(record, indent=1, sort_keys=True) + "\n"
    if args.write:
        RECORD.write_text(text)
    else:
        print(text)


if __name__ == "__main__":
    main()
