"""Peak memory of a long measured profile under ``suspga iri``, ``road`` and ``simulate``.

Writes a two-column profile of about ``--megabytes`` MB (0.1 m spacing, a random walk),
then runs each command in its own process and reads its peak resident set size
(``getrusage`` in the child), beside a child that loads the same modules and does
nothing (the baseline). The goal: the commands' peak above the baseline at
most twice the profile's float64 size (two columns of 8 bytes a row).

    python benchmarks/bench_memory.py [--megabytes 185] [--docs]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from _timing import Report

ROW_BYTES = 20  # "123456.700 -0.012345\n"


def write_profile(path: Path, megabytes: float) -> int:
    """A random-walk profile of about ``megabytes`` MB; returns its rows."""
    rows = int(megabytes * 1e6 / ROW_BYTES)
    rng = np.random.default_rng(1)
    with path.open("w") as handle:
        level = 0.0
        for first in range(0, rows, 500_000):
            n = min(500_000, rows - first)
            elevation = level + np.cumsum(rng.normal(0.0, 1e-4, n))
            level = float(elevation[-1])
            np.savetxt(
                handle,
                np.column_stack([(first + np.arange(n)) * 0.1, elevation]),
                fmt=["%.3f", "%.6f"],
            )
    return rows


def peak_mb(argv: list[str]) -> tuple[float, float]:
    """A command's peak resident set (MB) and wall time (s), run in a process of its own."""
    t0 = time.perf_counter()
    run = subprocess.run(
        [sys.executable, "-c", _CHILD, *argv], capture_output=True, text=True, check=False
    )
    wall = time.perf_counter() - t0
    if run.returncode != 0:
        raise SystemExit(f"{argv}: {run.stderr.strip()}")
    return float(run.stdout.strip().splitlines()[-1]), wall


_CHILD = """
import io, resource, sys
from suspga.cli import main
import suspga.api, suspga.report, suspga.sim.evaluation  # what the commands load
if sys.argv[1:] != ["--baseline"]:
    status = main(sys.argv[1:], out=io.StringIO(), err=io.StringIO())
    assert status == 0, status
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--megabytes", type=float, default=185.0)
    parser.add_argument("--docs", action="store_true", help="also write docs/performance.md")
    args = parser.parse_args()
    out = Report("memory", "python benchmarks/bench_memory.py " + " ".join(sys.argv[1:]))
    with tempfile.TemporaryDirectory() as folder:
        profile = Path(folder) / "profile.txt"
        rows = write_profile(profile, args.megabytes)
        scenario = Path(folder) / "long.yaml"
        scenario.write_text(
            yaml.safe_dump(
                {
                    "name": "long-profile",
                    "vehicle": {"tire_damping": 850.0},
                    "road": {"kind": "file", "path": str(profile)},
                    "speed": 20.0,
                    "simulation": {"timestep": 0.001, "duration": 2.0},
                    "design": {"ks": [20000, 170000], "cs": [1000, 20000]},
                }
            )
        )
        size_mb = profile.stat().st_size / 1e6
        float64_mb = rows * 16 / 1e6
        out.print(f"profile: {size_mb:.1f} MB of text, {rows} rows, {float64_mb:.1f} MB as float64")
        base, _ = peak_mb(["--baseline"])
        out.print(f"baseline (suspga loaded, no work): {base:.0f} MB peak")
        out.print(f"{'command':<12}{'peak MB':>9}{'above base':>12}{'x float64':>11}{'wall s':>8}")
        for name, argv in (
            ("iri", ["iri", str(profile)]),
            ("road", ["road", str(scenario)]),
            ("simulate", ["simulate", str(scenario)]),
        ):
            peak, wall = peak_mb(argv)
            above = peak - base
            out.print(
                f"{name:<12}{peak:>9.0f}{above:>12.0f}{above / float64_mb:>11.2f}{wall:>8.1f}"
            )
    out.write_docs(args.docs)


if __name__ == "__main__":
    main()
