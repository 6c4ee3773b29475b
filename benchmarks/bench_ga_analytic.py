"""The GA's settings on analytic 2-gene landscapes (a benchmark, not a test).

Median number of distinct designs evaluated until the best is within 0.5 % of the
known optimum, over seeds 0..N-1, for suspga's defaults (population 10 with the
quadratic-approximation child) against population 12 without it and gaot mode:

- bowl: an anisotropic quadratic, minimum inside the box (f* = 1);
- bound: the minimum on a bound with a penalty kink inside the box, like the
  stand-in road's objective (f* = 1);
- rastrigin: a shifted Rastrigin function, many local minima (f* = 10).

Run: python benchmarks/bench_ga_analytic.py [--seeds 20] [--budget 3000]
"""

from __future__ import annotations

import argparse

import numpy as np

from suspga.optim.ga import GeneticAlgorithm, params_for


def bowl(u: np.ndarray) -> np.ndarray:
    return 1.0 + np.sum((u - np.array([0.3, 0.7])) ** 2 * np.array([1.0, 4.0]), axis=1)


def bound(u: np.ndarray) -> np.ndarray:
    return 1.0 + (u[:, 0] - 0.33) ** 2 + 0.5 * u[:, 1] + 3.0 * np.maximum(0.2 - u[:, 0], 0.0)


def rastrigin(u: np.ndarray) -> np.ndarray:
    z = (u - 0.37) * 10.24
    return 10.0 + np.sum(z * z - 2.0 * np.cos(2 * np.pi * z) + 2.0, axis=1)


FUNCTIONS = {"bowl": (bowl, 1.0), "bound": (bound, 1.0), "rastrigin": (rastrigin, 10.0)}


def designs_to_target(f, f_star: float, params, seed: int, budget: int) -> float:
    """Distinct designs evaluated until f <= 1.005 f*, or inf beyond the budget."""
    ga = GeneticAlgorithm(np.zeros(2), np.ones(2), params, np.random.default_rng(seed))
    seen: dict[bytes, float] = {}
    while len(seen) < budget:
        x = ga.ask()
        values = []
        for row in x:
            key = row.tobytes()
            if key not in seen:
                seen[key] = float(f(row[None])[0])
                if seen[key] <= f_star * 1.005:
                    return float(len(seen))
            values.append(seen[key])
        ga.tell(np.array(values))
    return np.inf


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--budget", type=int, default=3000)
    args = parser.parse_args()
    settings = {
        "suspga defaults": params_for("suspga", generations=args.budget),
        "population 12, no quadratic": params_for(
            "suspga", generations=args.budget, population=12, quadratic=False
        ),
        "gaot mode": params_for("gaot", generations=args.budget),
    }
    print(f"{'function':<10} {'settings':<30} {'median':>7} {'max':>7}")
    for name, (f, f_star) in FUNCTIONS.items():
        for label, params in settings.items():
            counts = [
                designs_to_target(f, f_star, params, s, args.budget) for s in range(args.seeds)
            ]
            print(f"{name:<10} {label:<30} {np.median(counts):7.1f} {max(counts):7.0f}")


if __name__ == "__main__":
    main()
