"""Every control law against its exact reference, per integrator and timestep (a
benchmark: the test holds the shipped setting, this finds the steps that hold).

The test's cases (tests/control/test_control.py: 1.5 s of an ISO 8608 class C road at
20 m/s, the controller at 500 Hz, five random designs per law), simulated with each
integrator and timestep that divides the 2 ms controller period, each against the
exact reference on the same grid (suspga.reference.controlled). Per law and step: the
worst error over every metric of the five designs (``metric_errors``: relative, shares
of time as a fraction of the run, powers over the power flow); per law the steps that
hold 0.5 %.

Run: python benchmarks/bench_control_accuracy.py [--docs]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import suspga  # noqa: E402
from benchmarks._timing import Report  # noqa: E402
from suspga.reference.controlled import metric_errors, scenario_metrics  # noqa: E402
from tests.control.test_control import LAWS, scenario  # noqa: E402

SETTINGS = [("rk4", dt) for dt in (0.0001, 0.0002, 0.00025, 0.0004, 0.0005, 0.001)] + [
    ("implicitfast", dt) for dt in (0.0001, 0.0002, 0.00025)
]
WITHIN = 0.005


def worst(law: str, integrator: str, dt: float) -> tuple[float, str]:
    """The worst metric error of the law's five designs, and its metric."""
    data = scenario(law)
    data["simulation"] = {"timestep": dt, "integrator": integrator}
    scen = suspga.load(data)
    rng = np.random.default_rng(8)
    designs = [
        {g.name: float(g.low + (g.high - g.low) * u) for g, u in zip(scen.genes, row, strict=True)}
        for row in rng.random((5, len(scen.genes)))
    ]
    error, metric = 0.0, ""
    for design, sim in zip(designs, suspga.simulate(scen, designs), strict=True):
        if sim.failure is not None:
            return np.inf, sim.failure
        for name, e in metric_errors(sim.metrics, scenario_metrics(scen, design)).items():
            if e > error:
                error, metric = e, name
    return error, metric


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    out = Report(
        "control-accuracy", "python benchmarks/bench_control_accuracy.py" + " --docs" * args.docs
    )
    columns = [f"{i[:4]} {dt * 1e3:g}" for i, dt in SETTINGS]
    out.print("worst metric error of five designs, %, per integrator and timestep (ms)")
    out.print(f"{'law':<16}" + "".join(f"{c:>10}" for c in columns) + "   steps within 0.5 % (ms)")
    for law in sorted(LAWS):
        errors = [worst(law, i, dt) for i, dt in SETTINGS]
        # per integrator the steps that hold (a switching law's error is not monotone)
        held: dict[str, list[str]] = {i: [] for i, _ in SETTINGS}
        for (i, dt), (e, _) in zip(SETTINGS, errors, strict=True):
            if e <= WITHIN:
                held[i].append(f"{dt * 1e3:g}")
        shown = "; ".join(f"{i} {' '.join(v) or '-'}" for i, v in held.items())
        out.print(f"{law:<16}" + "".join(f"{100 * e:>10.3f}" for e, _ in errors) + f"   {shown}")
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
