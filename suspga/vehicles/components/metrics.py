"""A corner's road-holding, stop and damper metrics from its responses."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from suspga.vehicles.components.corner import Corner, CornerSpec, corner_values
from suspga.vehicles.components.laws import Fitted

AIRBORNE_RATIO = 1e-6  # a tyre force below this share of its static load is none
# metric (without the corner prefix) -> unit
METRICS: dict[str, str] = {
    "min_tire_load_ratio": "-",
    "airborne_time_s": "s",
    "longest_airborne_s": "s",
    "bump_stop_time_s": "s",
    "rebound_stop_time_s": "s",
    "max_bump_stop_force": "N",
    "max_rebound_stop_force": "N",
    "max_abs_damper_force": "N",
    "max_abs_damper_velocity": "m/s",
}


def longest_run(mask: np.ndarray) -> np.ndarray:
    """The longest run of consecutive True samples per row of ``mask`` (n, nstep), (n,)."""
    out = np.zeros(len(mask), dtype=int)
    for i, row in enumerate(mask):
        if row.any():
            edges = np.diff(np.concatenate(([0], row.astype(np.int8), [0])))
            out[i] = int(np.max(np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)))
    return out


def corner_metrics(
    corner: Corner,
    chosen: CornerSpec,
    responses: Any,
    params: Sequence[Mapping[str, float]],
) -> dict[str, np.ndarray]:
    """A corner's road-holding, stop and damper metrics, (n,) each (names prefixed
    with the corner's): the minimum total tyre force over the static load; the time
    with the tyre off the road (force below :data:`AIRBORNE_RATIO` of static) and its
    longest interval; each stop's engaged time and peak force; the damper's peak
    force and velocity. Times count samples times dt."""
    travel, velocity, tyre, static = corner.responses(responses)
    dt = responses.timestep_s
    off = tyre <= AIRBORNE_RATIO * static[:, None]
    out = {
        "min_tire_load_ratio": np.min(tyre, axis=1) / static,
        "airborne_time_s": off.sum(axis=1) * dt,
        "longest_airborne_s": longest_run(off) * dt,
    }
    bump, rebound, damper = [], [], []
    for i, p in enumerate(params):
        fitted = Fitted(chosen, corner_values(corner, p))
        b, r = fitted.stop_force(travel[i])
        bump.append((np.count_nonzero(b > 0) * dt, np.max(b)))
        rebound.append((np.count_nonzero(r > 0) * dt, np.max(r)))
        damper.append(np.max(np.abs(fitted.damper_force(velocity[i]))))
    out["bump_stop_time_s"], out["max_bump_stop_force"] = np.array(bump).T
    out["rebound_stop_time_s"], out["max_rebound_stop_force"] = np.array(rebound).T
    out["max_abs_damper_force"] = np.array(damper)
    out["max_abs_damper_velocity"] = np.max(np.abs(velocity), axis=1)
    return {corner.prefix + k: v for k, v in out.items()}
