"""The GA's settings on analytic landscapes of 2 (or more) genes (a benchmark, not a test).

Median number of distinct designs evaluated until the best is within 0.5 % of the
known optimum, over seeds 0..N-1 (counted design by design, as a serial run would
stop), for suspga's defaults (steady state: population 8, two children, one of them
the quadratic-approximation child) against the generational GA with the quadratic
child (population 10), the generational GA without it
(population 12) and gaot mode:

- bowl: an anisotropic quadratic, minimum inside the box (f* = 1);
- bound: the minimum on a bound with a penalty kink inside the box, like the
  stand-in road's objective (f* = 1);
- rastrigin: a shifted Rastrigin function, many local minima (f* = 10).

With ``--genes 4`` the same functions in four genes (the suspga population is then
n_coefficients(4) + 2 = 17; "generational, population 17" isolates that from the
steady state).

Run: python benchmarks/bench_ga_analytic.py [--seeds 20] [--budget 3000] [--genes 2]
"""

from __future__ import annotations

import argparse

import numpy as np

from suspga.optim.ga import GeneticAlgorithm, default_population, params_for

CENTRE = np.array([0.3, 0.7, 0.5, 0.2, 0.6, 0.4])
WEIGHT = np.array([1.0, 4.0, 2.0, 0.5, 1.5, 3.0])


def bowl(u: np.ndarray) -> np.ndarray:
    d = u.shape[1]
    return 1.0 + np.sum((u - CENTRE[:d]) ** 2 * WEIGHT[:d], axis=1)


def bound(u: np.ndarray) -> np.ndarray:
    # gene 0: interior minimum at 0.33 with a penalty kink at 0.2; the odd genes rise
    # from their lower bound, the other even ones have interior minima
    f = 1.0 + (u[:, 0] - 0.33) ** 2 + 3.0 * np.maximum(0.2 - u[:, 0], 0.0)
    for j in range(1, u.shape[1]):
        f = f + (0.5 * u[:, j] if j % 2 else (u[:, j] - CENTRE[j]) ** 2)
    return f


def rastrigin(u: np.ndarray) -> np.ndarray:
    z = (u - 0.37) * 10.24
    return 10.0 + np.sum(z * z - 2.0 * np.cos(2 * np.pi * z) + 2.0, axis=1)


FUNCTIONS = {"bowl": (bowl, 1.0), "bound": (bound, 1.0), "rastrigin": (rastrigin, 10.0)}


def designs_to_target(f, f_star: float, params, seed: int, budget: int, genes: int = 2) -> float:
    """Distinct designs evaluated until f <= 1.005 f*, or inf beyond the budget."""
    ga = GeneticAlgorithm(np.zeros(genes), np.ones(genes), params, np.random.default_rng(seed))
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
    parser.add_argument("--genes", type=int, default=2, choices=range(1, 7))
    args = parser.parse_args()
    n = default_population("suspga", args.genes)  # 8 for 2 genes, 17 for 4
    settings = {
        f"suspga defaults (population {n})": params_for(
            "suspga", generations=args.budget, population=n
        ),
        "generational, population 10": params_for(
            "suspga", generations=args.budget, population=10, offspring=0
        ),
        f"generational, population {n}": params_for(
            "suspga", generations=args.budget, population=n, offspring=0
        ),
        "generational, 12, no quadratic": params_for(
            "suspga", generations=args.budget, population=12, offspring=0, quadratic=False
        ),
        "gaot mode": params_for("gaot", generations=args.budget),
    }
    print(f"{args.genes} genes, {args.seeds} seeds")
    print(f"{'function':<10} {'settings':<34} {'median':>7} {'max':>7}")
    for name, (f, f_star) in FUNCTIONS.items():
        for label, params in settings.items():
            counts = [
                designs_to_target(f, f_star, params, s, args.budget, args.genes)
                for s in range(args.seeds)
            ]
            print(f"{name:<10} {label:<34} {np.median(counts):7.1f} {max(counts):7.0f}")


if __name__ == "__main__":
    main()
