"""Terminal output: one way to emit a result (one JSON object, or tables), the tables,
and the per-generation progress display (an edge module)."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import IO

import numpy as np

from suspga.optim.termination import GenerationStats
from suspga.vehicles import ALL_PARAMETERS, ALL_UNITS


def emit(
    out: IO[str], payload: Mapping, *, as_json: bool, table: Callable[[IO[str]], None]
) -> None:
    """A command's result: ``payload`` as one JSON object on a line (NaN and inf are
    refused: a failed value is null), or ``table`` writing it for people."""
    if as_json:
        json.dump(payload, out, allow_nan=False)
        out.write("\n")
    else:
        table(out)


def gene_value(value: float) -> str:
    """A gene's value for people: thousands grouped from 100 up, 4 digits below."""
    return f"{value:,.1f}" if abs(value) >= 100 else f"{value:.4g}"


def design_table(out: IO[str], design: Mapping[str, float]) -> None:
    """One line per gene: name, value, unit, description."""
    width = max([5, *map(len, design)])
    for name, value in design.items():
        p = ALL_PARAMETERS[name]
        text = f"{gene_value(value):>14}"
        out.write(f"  {name:<{width}} {text} {p.unit:<7} {p.description}\n")


def metrics_table(out: IO[str], metrics: Mapping[str, float]) -> None:
    """One line per metric with its unit (the objective, if there is one, last)."""
    out.write(f"\n{'metric':<34} {'value':>14}  unit\n")
    names = [n for n in metrics if n != "objective"] + (
        ["objective"] if "objective" in metrics else []
    )
    for name in names:
        out.write(f"{name:<34} {metrics[name]:>14.6g}  {ALL_UNITS.get(name, '-')}\n")


def json_numbers(values: Mapping[str, float]) -> dict[str, float | None]:
    """NaN and inf (a failed design) become null: JSON has no such numbers."""
    return {k: (v if math.isfinite(v) else None) for k, v in values.items()}


def _clock(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:4.1f}s"
    minutes, sec = divmod(round(seconds), 60)
    return f"{minutes}m{sec:02d}s"


class Progress:
    """Per-generation progress: a redrawn bar on a terminal, plain lines otherwise.

    Args:
        stream: where to write (normally stderr, so that stdout stays clean).
        max_generations: the generation limit (for the bar and the ETA).
        tty: redraw in place; default: ``stream.isatty()``.
    """

    def __init__(self, stream: IO[str], max_generations: int, *, tty: bool | None = None):
        self.stream = stream
        self.max_generations = max_generations
        self.tty = stream.isatty() if tty is None else tty

    def __call__(self, stats: GenerationStats, _optimiser: object = None) -> None:
        g = stats.generation
        done = g / self.max_generations if self.max_generations else 1.0
        eta = stats.elapsed_s / g * (self.max_generations - g) if g else float("nan")
        text = (
            f"gen {g:>4}/{self.max_generations}  best {stats.best:.6g}  mean {stats.mean:.6g}  "
            f"std {stats.std:.3g}  evals {stats.evaluations}  sims {stats.simulations}  "
            f"elapsed {_clock(stats.elapsed_s)}  "
            f"ETA {_clock(eta) if math.isfinite(eta) else '   -'}"
            + ("  (polish)" if stats.polish else "")
        )
        if self.tty:
            width = 20
            filled = round(width * min(done, 1.0))
            self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {text}\x1b[K")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Ends the redrawn line."""
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def front_table(
    out: IO[str], front: Sequence[Mapping], weighted: Mapping | None = None, *, rows: int = 21
) -> None:
    """A Pareto front, one design per line (genes, then objectives), in the order given
    (at most ``rows`` of them, evenly spread, ends included), and the single-objective
    optimum below it if there is one.

    Args:
        out: where to write.
        front: points {"design": gene -> value, "objectives": metric -> value}.
        weighted: {"design", "objectives", "objective", "simulations"} or None.
        rows: most designs to print.
    """
    if not front:
        out.write("\nPareto front: empty (no feasible design)\n")
        return
    genes, objectives = list(front[0]["design"]), list(front[0]["objectives"])
    width = max(len(o) for o in objectives) + 2
    gene_width = {n: max(12, len(n) + 2) for n in genes}

    def row(point: Mapping) -> str:
        return (
            "".join(f"{point['design'][n]:>{gene_width[n]}.6g}" for n in genes)
            + "".join(f"{point['objectives'][o]:>{width}.6g}" for o in objectives)
            + "\n"
        )

    shown = sorted({round(i) for i in np.linspace(0, len(front) - 1, min(rows, len(front)))})
    note = "" if len(shown) == len(front) else f"; {len(shown)} shown, --json for all"
    out.write(
        f"\nPareto front ({len(front)} designs{note})\n"
        + "".join(f"{n:>{gene_width[n]}}" for n in genes)
        + "".join(f"{o:>{width}}" for o in objectives)
        + "\n"
    )
    for i in shown:
        out.write(row(front[i]))
    if weighted:
        out.write(
            f"\nsingle-objective optimum under the same constraints (objective "
            f"{weighted['objective']:.6g}, {weighted['simulations']} more simulations)\n"
            + row(weighted)
        )
