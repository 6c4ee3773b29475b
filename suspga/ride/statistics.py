"""Statistics that every vehicle kind's metrics are built from (pure numpy).

Each takes (n, nstep) time histories along the last axis and returns (n,) values
in the input's units. The kinds' own metric tables live in ``suspga.vehicles``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from suspga.ride import comfort


def rms(x: np.ndarray) -> np.ndarray:
    """Root mean square along the last axis."""
    return np.sqrt(np.mean(x * x, axis=-1))


def max_abs(x: np.ndarray) -> np.ndarray:
    """Peak absolute value along the last axis."""
    return np.max(np.abs(x), axis=-1)


def mean_abs(x: np.ndarray) -> np.ndarray:
    """Mean absolute value along the last axis."""
    return np.mean(np.abs(x), axis=-1)


def max_abs_rate(x: np.ndarray, dt: float) -> np.ndarray:
    """Peak |dx/dt| between consecutive samples ``dt`` s apart (jerk from acceleration)."""
    return np.max(np.abs(np.diff(x, axis=-1)), axis=-1) / dt


def vertical_comfort(
    accel_mps2: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ISO 2631-1 Wk-weighted r.m.s. (m/s^2), VDV (m/s^1.75) and crest factor (-).

    Args:
        accel_mps2: (n, nstep) vertical accelerations sampled every ``dt`` s.
        dt: sample interval, s.

    Returns:
        (wk_rms, vdv, crest), each (n,).
    """
    weighted = comfort.wk_filter(accel_mps2, 1.0 / dt)
    weighted_sq = weighted * weighted  # a_w**4 as a square of squares: pow() is slow
    wk_rms = np.sqrt(np.mean(weighted_sq, axis=-1))
    vdv = np.sqrt(np.sqrt(np.sum(weighted_sq * weighted_sq, axis=-1) * dt))
    crest = np.max(np.abs(weighted), axis=-1) / np.where(wk_rms > 0, wk_rms, np.nan)
    return wk_rms, vdv, crest


PARAMETER_METRICS = ("_freq_hz", "_per_g")  # name endings of metrics of the parameters alone


def from_parameters(name: str) -> bool:
    """Whether a metric comes from the design's parameters alone (natural frequencies,
    a roll gradient), not from its simulated run."""
    return name.endswith(PARAMETER_METRICS)


def blank_failed(
    metrics: dict[str, np.ndarray], failure: Sequence[str | None]
) -> dict[str, np.ndarray]:
    """NaN for the failed designs' simulated metrics, in place; returns ``metrics``.
    Those of the parameters alone (:func:`from_parameters`) are kept."""
    failed = np.array([f is not None for f in failure])
    if failed.any():
        for name, values in metrics.items():
            if not from_parameters(name):
                values[failed] = np.nan
    return metrics
