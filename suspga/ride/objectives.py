"""Objectives: scalar figures of merit (lower is better) built from the metrics.

``paper`` is the report's penalised objective (its first printed form has a sign
typo in the frequency penalty; the constraint is omega > 1 Hz)::

    f = (mean|z1| + a1 max|z1''|) a2 + max(f_lim - omega, 0) a3
        + (max(max|z1''| - acc_lim, 0) + a4 max(max|z1 - z2| - travel_lim, 0)) a5

A failed design gets +inf, the worst possible value.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

PAPER_ALPHA = (3.0, 100.0, 100.0, 1000.0, 10000.0)
PAPER_LIMITS = {"body_accel": 9.8, "body_freq": 1.0, "susp_travel": 0.13}
# the metrics the paper objective is built on
PAPER_METRICS = frozenset(
    {"max_abs_body_accel", "mean_abs_body_disp", "body_freq_hz", "max_abs_susp_travel"}
)


@dataclass(frozen=True)
class Constraint:
    """A bound on a metric: ``low <= metric <= high`` (either may be None)."""

    metric: str
    low: float | None = None
    high: float | None = None


def violations(
    metrics: Mapping[str, np.ndarray], constraints: tuple[Constraint, ...], n: int
) -> np.ndarray:
    """Each bound's violation relative to the bound (dimensionless, <= 0 where met),
    (n, number of bounds), for n designs: constraints of different units weigh alike."""
    columns = []
    for c in constraints:
        values = np.asarray(metrics[c.metric], dtype=float)
        if c.high is not None:
            columns.append((values - c.high) / max(abs(c.high), 1e-300))
        if c.low is not None:
            columns.append((c.low - values) / max(abs(c.low), 1e-300))
    return np.column_stack(columns) if columns else np.zeros((n, 0))


PENALTY = 1000.0  # a single objective's cost per unit of relative constraint violation


@dataclass(frozen=True)
class ObjectiveSpec:
    """Which objective, with its parameters.

    Attributes:
        kind: a name in :data:`OBJECTIVES`.
        alpha: the paper objective's weights a1..a5.
        limits: the paper objective's limits: ``body_accel`` (m/s^2),
            ``body_freq`` (Hz), ``susp_travel`` (m).
        metric: for ``kind: metric``, the metric to minimise.
        weights: for ``kind: weighted``, metric -> weight.
        constraints: bounds on metrics, added to the objective as a static penalty
            of :data:`PENALTY` per unit of relative violation (the report's way).
    """

    kind: str = "paper"
    alpha: tuple[float, ...] = PAPER_ALPHA
    limits: Mapping[str, float] = field(default_factory=lambda: dict(PAPER_LIMITS))
    metric: str = "wk_rms_body_accel"
    weights: Mapping[str, float] = field(default_factory=dict)
    constraints: tuple[Constraint, ...] = ()


def paper(metrics: Mapping[str, np.ndarray], spec: ObjectiveSpec) -> np.ndarray:
    """The report's penalised objective, (n,)."""
    a1, a2, a3, a4, a5 = spec.alpha
    lim = spec.limits
    acc = metrics["max_abs_body_accel"]
    return (
        (metrics["mean_abs_body_disp"] + a1 * acc) * a2
        + np.maximum(lim["body_freq"] - metrics["body_freq_hz"], 0.0) * a3
        + (
            np.maximum(acc - lim["body_accel"], 0.0)
            + a4 * np.maximum(metrics["max_abs_susp_travel"] - lim["susp_travel"], 0.0)
        )
        * a5
    )


def single_metric(metrics: Mapping[str, np.ndarray], spec: ObjectiveSpec) -> np.ndarray:
    """One metric as it is, (n,)."""
    return np.asarray(metrics[spec.metric], dtype=float)


def weighted(metrics: Mapping[str, np.ndarray], spec: ObjectiveSpec) -> np.ndarray:
    """A weighted sum of metrics, (n,)."""
    return sum(w * np.asarray(metrics[m], dtype=float) for m, w in spec.weights.items())


OBJECTIVES: dict[str, Callable[[Mapping[str, np.ndarray], ObjectiveSpec], np.ndarray]] = {
    "paper": paper,
    "metric": single_metric,
    "weighted": weighted,
}


def objective(metrics: Mapping[str, np.ndarray], spec: ObjectiveSpec) -> np.ndarray:
    """The objective of a batch, (n,); +inf where any metric it uses is NaN."""
    values, bounds = parts(metrics, spec)
    if spec.constraints:
        values = values + PENALTY * np.maximum(bounds, 0.0).sum(axis=1)
    return np.where(np.isnan(values), np.inf, values)


def parts(metrics: Mapping[str, np.ndarray], spec: ObjectiveSpec) -> tuple[np.ndarray, np.ndarray]:
    """The objective of a batch before its penalty, (n,), and each constraint bound's
    relative violation (:func:`violations`, <= 0 where met), (n, bounds): what a
    constrained local search (``optim.polish.edge_search``) takes apart."""
    values = np.asarray(OBJECTIVES[spec.kind](metrics, spec), dtype=float)
    return values, violations(metrics, spec.constraints, len(values))


def design_parts(
    spec: ObjectiveSpec,
) -> Callable[[Mapping[str, float]], tuple[float, np.ndarray]] | None:
    """One design's :func:`parts` from its metrics (name -> value): (objective before
    the penalty, bound violations (m,)); None for an objective without constraints."""
    if not spec.constraints:
        return None

    def one(metrics: Mapping[str, float]) -> tuple[float, np.ndarray]:
        values, bounds = parts({k: np.array([v]) for k, v in metrics.items()}, spec)
        return float(values[0]), bounds[0]

    return one
