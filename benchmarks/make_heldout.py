"""Random two-gene quarter-car problems nobody tuned on, from a seed (a benchmark's input).

Each problem draws a corner of 250 to 2,500 kg (log-uniform) with its unsprung mass and a
tyre that sags 8-14 % of 0.3 m, a speed of 10-33 m/s, a road (a sine, ISO 8608 class A-D
or the measured Sorel profile), bounds of Ks from body frequencies of 0.6-1.3 Hz to
1.5-3 Hz and of Cs from damping ratios of 0.03-0.25 to 0.45-1.2, and an objective: the
report's with each weight moved up to tenfold either way, one metric, a weighted pair,
or Wk comfort with a constraint on travel or tyre load set, from the exact linear
solution on an 11 x 11 grid, between the constrained metric's least value and its value
at the comfort optimum (so that it binds). The same seed writes the same files.

``python benchmarks/bench_defaults.py DIR/*.yaml --seeds 10`` then scores the default
GA on them against each problem's landscape (docs/optimisation.md, "Held-out problems").

Run: python benchmarks/make_heldout.py DIR [--seed 101] [--count 12]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import yaml

from suspga import config
from suspga.ride.objectives import PAPER_ALPHA

ROOT = Path(__file__).resolve().parent.parent
SOREL = ROOT / "tests" / "data" / "sorel_profile_1.txt"
# a weighted pair's first weight: each metric's size on a typical car, so terms compare
SCALE = {
    "wk_rms_body_accel": 1.0,
    "rms_dynamic_tire_load_ratio": 5.0,
    "rms_susp_travel": 100.0,
    "max_abs_susp_travel": 20.0,
    "vdv_body": 1.0,
}


def sig3(x: float) -> float:
    """x to three significant figures (bounds a person would write)."""
    return float(f"{x:.3g}")


def problem(rng: np.random.Generator, name: str) -> dict:
    """One random problem as a scenario mapping; a constraint's bound is left None."""
    ms = float(np.round(np.exp(rng.uniform(np.log(250), np.log(2500)))))
    mus = float(np.round(rng.uniform(20, 120) * (0.6 + 0.4 * ms / 2500)))
    kt = max(float(np.round(rng.uniform(8, 14) * (ms + mus) * 9.81 / 0.3 / 10) * 10), 120000.0)
    ct = float(rng.choice([100.0, 200.0, 500.0]))
    speed = float(np.round(rng.uniform(10, 33), 1))
    kind = rng.choice(["sine", "iso", "iso", "file"])
    simulation = {"timestep": 0.001}
    if kind == "sine":
        wavelength = float(np.round(rng.uniform(3, 25), 1))
        road = {
            "kind": "sine",
            "wavelength": wavelength,
            "amplitude": float(np.round(rng.uniform(0.005, 0.03), 3)),
            "length": float(max(80.0, 6 * wavelength)),
            "start": "one_minus_cos",
        }
    elif kind == "iso":
        road = {
            "kind": "iso8608",
            "class": str(rng.choice(list("ABCD"))),
            "length": 160.0,
            "spacing": 0.1,
            "seed": int(rng.integers(1000)),
        }
    else:
        road = {"kind": "file", "path": str(SOREL)}
        simulation["duration"] = 8.0
    f_low, f_high = rng.uniform(0.6, 1.3), rng.uniform(1.5, 3.0)
    ks_low, ks_high = (2 * math.pi * f_low) ** 2 * ms, (2 * math.pi * f_high) ** 2 * ms
    critical = 2 * math.sqrt(math.sqrt(ks_low * ks_high) * ms)
    zeta_low, zeta_high = rng.uniform(0.03, 0.25), rng.uniform(0.45, 1.2)
    design = {
        "ks": [sig3(ks_low), sig3(ks_high)],
        "cs": [sig3(zeta_low * critical), sig3(zeta_high * critical)],
    }
    which = rng.choice(["paper", "metric", "weighted", "weighted", "constrained"])
    if which == "paper":
        objective = {
            "kind": "paper",
            "alpha": [sig3(a * 10 ** rng.uniform(-1, 1)) for a in PAPER_ALPHA],
        }
    elif which == "metric":
        metric = rng.choice(
            ["wk_rms_body_accel", "rms_dynamic_tire_load_ratio", "vdv_body", "rms_body_accel"]
        )
        objective = {"kind": "metric", "metric": str(metric)}
    elif which == "weighted":
        a, b = (str(m) for m in rng.choice(sorted(SCALE), 2, replace=False))
        weights = {a: SCALE[a], b: sig3(SCALE[b] * 10 ** rng.uniform(-0.7, 0.7))}
        objective = {"kind": "weighted", "weights": weights}
    else:
        metric = str(rng.choice(["max_abs_susp_travel", "rms_dynamic_tire_load_ratio"]))
        objective = {
            "kind": "metric",
            "metric": "wk_rms_body_accel",
            "constraints": {metric: {"max": None}},
        }
    return {
        "name": name,
        "vehicle": {
            "model": "quarter_car",
            "sprung_mass": ms,
            "unsprung_mass": mus,
            "tire_stiffness": kt,
            "tire_damping": ct,
        },
        "road": road,
        "speed": speed,
        "simulation": simulation,
        "design": design,
        "objective": objective,
    }


def bind(data: dict, rng: np.random.Generator) -> None:
    """Sets a constraint's bound between the metric's least value on an 11 x 11 grid and
    its value at that grid's comfort optimum (exact linear solution)."""
    ((metric, bound),) = data["objective"]["constraints"].items()
    scen = config.from_mapping({**data, "objective": {"kind": "metric"}})
    (k0, k1), (c0, c1) = data["design"]["ks"], data["design"]["cs"]
    grid = [(k, c) for k in np.linspace(k0, k1, 11) for c in np.linspace(c0, c1, 11)]
    params = [scen.parameters({"ks": float(k), "cs": float(c)}) for k, c in grid]
    kind = scen.kind
    m = kind.ride_metrics(kind.exact(params, scen.road_input), params, body_freq=scen.body_freq)
    values = np.asarray(m[metric])
    at_comfort = values[int(np.argmin(m["wk_rms_body_accel"]))]
    bound["max"] = sig3(values.min() + (at_comfort - values.min()) * rng.uniform(0.3, 0.7))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("--seed", type=int, default=101)
    parser.add_argument("--count", type=int, default=12)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    for i in range(args.count):
        data = problem(rng, f"h{args.seed}-{i:02d}")
        if "constraints" in data["objective"]:
            bind(data, rng)
        path = args.out / f"h{args.seed}_{i:02d}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        print(path)


if __name__ == "__main__":
    main()
