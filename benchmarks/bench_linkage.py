"""The cost of a step of a linkage corner against a slide-joint corner, in the same
process (a benchmark; docs/performance.md).

The HMMWV front double wishbone and Chrono's generic MacPherson strut as MJCF
(``suspga.linkage.mjcf``: their equality constraints at the settings that close the
loops to 1e-7 m, ``implicitfast`` at 0.2 ms) against the shipped semi-active
study's quarter car (its MJCF, the same integrator and step) with its passive damper;
and the half car on either corner (``scenarios/half_car_linkage_bump.yaml``, its
design's midpoint, the corners' parameters as built) against the slide-joint half car
of the same numbers: ``mj_step`` per step, best of ``--repeats``.

Run: python benchmarks/bench_linkage.py [--steps 20000] [--repeats 5] [--docs]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import mujoco
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import suspga  # noqa: E402
from benchmarks._timing import Report  # noqa: E402
from suspga.linkage import mjcf  # noqa: E402
from suspga.linkage.hardpoints import load  # noqa: E402
from suspga.sim.model import build_model  # noqa: E402

DATA = ROOT / "tests" / "data" / "suspensions"


def per_step_us(model: mujoco.MjModel, steps: int, repeats: int) -> float:
    """The best time of one ``mj_step`` (µs) over ``repeats`` runs of ``steps``."""
    data = mujoco.MjData(model)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=steps)
        best = min(best, (time.perf_counter() - t0) / steps * 1e6)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    out = Report("linkage", "python benchmarks/bench_linkage.py" + " --docs" * args.docs)
    data = yaml.safe_load((ROOT / "scenarios" / "quarter_car_semi_active.yaml").read_text())
    del data["vehicle"]["control"]
    data["design"] = {"ks": data["design"]["ks"], "cs": [500.0, 9000.0]}
    data["simulation"] = {"timestep": mjcf.TIMESTEP_S, "integrator": "implicitfast"}
    slide = build_model(suspga.load(data, base_dir=ROOT))
    half = yaml.safe_load((ROOT / "scenarios" / "half_car_linkage_bump.yaml").read_text())
    half["vehicle"]["hardpoints"] = str(DATA / "HMMWV_DoubleWishboneFront.json")
    half_strut = {
        **half,
        "vehicle": {**half["vehicle"], "hardpoints": str(DATA / "Generic_MacPhersonStrut.json")},
    }
    half_slide = {
        **half,
        "vehicle": {k: v for k, v in half["vehicle"].items() if k != "hardpoints"}
        | {"model": "half_car"},
        "simulation": {"timestep": mjcf.TIMESTEP_S, "integrator": "implicitfast"},
    }
    # (name, model, the slide-joint twin it is measured against)
    models = (
        ("slide-joint quarter car", slide, "slide-joint quarter car"),
        ("double wishbone (HMMWV front)", mjcf.build(load(DATA / "HMMWV_DoubleWishboneFront.json")),
         "slide-joint quarter car"),
        ("MacPherson strut (generic)", mjcf.build(load(DATA / "Generic_MacPhersonStrut.json")),
         "slide-joint quarter car"),
        ("slide-joint half car", build_model(suspga.load(half_slide, base_dir=ROOT)),
         "slide-joint half car"),
        ("half car on HMMWV corners", build_model(suspga.load(half, base_dir=ROOT)),
         "slide-joint half car"),
        ("half car on strut corners", build_model(suspga.load(half_strut, base_dir=ROOT)),
         "slide-joint half car"),
    )  # fmt: skip
    times = {name: per_step_us(model, args.steps, args.repeats) for name, model, _ in models}
    out.print(f"mj_step, {mjcf.TIMESTEP_S * 1e3:g} ms implicitfast, best of {args.repeats} x "
              f"{args.steps} steps; x slide: against the slide-joint twin")  # fmt: skip
    out.print(f"{'model':<32}{'nv':>4}{'neq':>5}{'us/step':>9}{'x slide':>9}")
    for name, model, twin in models:
        t = times[name]
        out.print(f"{name:<32}{model.nv:>4}{model.neq:>5}{t:9.2f}{t / times[twin]:9.2f}")
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
