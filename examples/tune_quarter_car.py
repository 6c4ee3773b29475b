"""Tune the report's quarter car from Python: load, simulate, optimise, read the log.

Run from the repository root:  python examples/tune_quarter_car.py [--generations N]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import suspga


def main(generations: int, folder: Path) -> suspga.Result:
    scenario = suspga.load("scenarios/paper_pa42.yaml")
    softer = suspga.edit(scenario, {"vehicle.sprung_mass": 300.0})  # a lighter car

    # two designs by hand: a soft and a firm damper
    for sim in suspga.simulate(softer, [{"ks": 60000, "cs": 20000}, {"ks": 60000, "cs": 90000}]):
        print(f"cs {sim.design['cs']:>8.0f} N.s/m: objective {sim.objective:.4g}")

    def progress(stats) -> bool:
        print(f"generation {stats.generation}: best {stats.best:.6g}")
        return True  # False would stop the run here, its log finished

    result = suspga.optimize(
        softer, seed=1, generations=generations, log=folder / "run.mcap", callback=progress
    )
    print(f"best {result.best}, objective {result.objective:.6g} ({result.stop_reason})")
    record = suspga.read_log(result.log)
    print(f"log: {len(record.generations)} generations, {len(record.individuals)} designs")
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--generations", type=int, default=30)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        main(args.generations, Path(tmp))
