"""A kind with a scenario's components: their parameters, sensors, metrics, signals,
plots and replay marks added, one object per choice."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles.base import Parameter, Plot, Signal
from suspga.vehicles.components.corner import (
    COMPONENT_PARAMETERS,
    CornerSpec,
    corner_values,
    parameter_names,
)
from suspga.vehicles.components.laws import Fitted
from suspga.vehicles.components.metrics import AIRBORNE_RATIO, METRICS, corner_metrics

_COMPOSED: dict[tuple[str, tuple], Any] = {}


def compose(kind: Any, components: tuple[tuple[str, CornerSpec], ...]) -> Any:
    """The kind with a scenario's nonlinear components: their parameters (usable as
    genes), the sensors the builder adds, the component metrics beside the kind's own,
    their signals and plots (total tyre force; the damper's force against its velocity,
    the dyno view) and a replay that marks a wheel off the road and a stop engaged. No
    components: the kind itself. One object per choice (kept)."""
    chosen = {prefix: spec for prefix, spec in components if spec.nonlinear}
    if not chosen:
        return kind
    key = (kind.name, tuple(sorted(chosen.items())))
    if key not in _COMPOSED:
        _COMPOSED[key] = _compose(kind, chosen)
    return _COMPOSED[key]


def _compose(kind: Any, chosen: dict[str, CornerSpec]) -> Any:
    corners = [c for c in kind.corners if c.prefix in chosen]
    parameters = dict(kind.parameters)
    metrics = dict(kind.metrics)
    sensors = list(kind.sensors)
    signals, plots = list(kind.signals), list(kind.plots)
    for corner in corners:
        spec = chosen[corner.prefix]
        for name in parameter_names(spec):
            unit, description = COMPONENT_PARAMETERS[name]
            key = corner.prefix + name
            # a clearance or a progressive term may be 0 (the loader refuses < 0)
            signed = name.endswith("_clearance") or name.startswith("spring_k")
            parameters[key] = Parameter(key, key, unit, description, None, signed=signed)
        metrics.update({corner.prefix + k: u for k, u in METRICS.items()})
        sensors += [corner.velocity_sensor, corner.tyre_sensor]
        velocity, tyre, damper, spring, stop = corner.fields
        where = corner.prefix.rstrip("_").replace("_", " ")
        group = _sentence(where) if where else "Components"
        where = f"{where} " if where else ""
        signals += [
            Signal(corner.prefix + "susp_vel", velocity, "m/s", f"{where}suspension velocity"),
            Signal(corner.prefix + "tire_load", tyre, "N", f"{where}total tyre force"),
        ]
        plots.append(
            Plot(corner.prefix + "tire_load", _sentence(f"{where}total tyre force (N)"),
                 (corner.prefix + "tire_load",), group=group)
        )  # fmt: skip
        if not corner.line:  # a linkage's spring is the kind's own (its line's length)
            signals.append(
                Signal(corner.prefix + "spring_force", spring, "N", f"{where}spring force")
            )
            forces = [corner.prefix + "spring_force"]
            if spec.bump_stop or spec.rebound_stop:
                signals.append(
                    Signal(corner.prefix + "stop_force", stop, "N", f"{where}stop force (+ = up)")
                )
                forces.append(corner.prefix + "stop_force")
            plots.append(
                Plot(
                    corner.prefix + "spring_stop_force",
                    _sentence(f"{where}spring and stop forces on the body (N)"),
                    tuple(forces),
                    group=group,
                )
            )
        if spec.damper != "linear":
            sensors.append(corner.damper_sensor)
            signals.append(
                Signal(corner.prefix + "damper_force", damper, "N", f"{where}damper force")
            )
            plots.append(
                Plot(
                    corner.prefix + "dyno",
                    _sentence(f"{where}damper force (N) against its velocity (m/s)"),
                    (corner.prefix + "damper_force",),
                    x=corner.prefix + "susp_vel",
                    group=group,
                )
            )
    base_metrics, base_rig = kind.ride_metrics, kind.rig

    def ride_metrics(responses: Any, params: Sequence[Mapping[str, float]], **kw: Any) -> dict:
        out = base_metrics(responses, params, **kw)
        for corner in corners:
            out.update(corner_metrics(corner, chosen[corner.prefix], responses, params))
        return st.blank_failed(out, responses.failure)

    def rig(responses: Any, index: int, params: Mapping[str, float], x_m: np.ndarray) -> Any:
        drawn = base_rig(responses, index, params, x_m)
        springs, airborne = list(drawn.springs), dict(drawn.airborne)
        for corner in corners:
            travel, _, tyre, static = corner.responses(responses)
            if not corner.line:  # (a linkage corner has no stops)
                fitted = Fitted(chosen[corner.prefix], corner_values(corner, params))
                bump, rebound = fitted.stop_force(travel[index])
                s = springs[corner.index]
                springs[corner.index] = replace(s, engaged=(bump > 0) | (rebound > 0))
            wheel = drawn.wheels[corner.index][0]
            airborne[wheel] = tyre[index] <= AIRBORNE_RATIO * static[index]
        return replace(drawn, springs=tuple(springs), airborne=airborne)

    def derive(responses: Any, params: Sequence[Mapping[str, float]]) -> Any:
        """Each corner's spring force (N, + = up on the body, the static load
        included) and its stops' (bump minus rebound), from its travel."""
        changes = {}
        for corner in (c for c in corners if not c.line):
            travel = corner.responses(responses)[0]
            springs, stops = [], []
            for i, p in enumerate(params):
                fitted = Fitted(chosen[corner.prefix], corner_values(corner, p))
                d_s = fitted.static_compression(corner.static_load(p))
                springs.append(fitted.spring_force(d_s - travel[i]))
                bump, rebound = fitted.stop_force(travel[i])
                stops.append(bump - rebound)
            changes[corner.fields[3]] = np.array(springs)
            changes[corner.fields[4]] = np.array(stops)
        return replace(responses, **changes)

    return replace(
        kind,
        parameters=parameters,
        metrics=metrics,
        sensors=tuple(sensors),
        ride_metrics=ride_metrics,
        derive=derive,
        signals=tuple(signals),
        plots=tuple(plots),
        rig=rig,
        components=tuple(sorted(chosen.items())),
    )


def _sentence(text: str) -> str:
    return text[:1].upper() + text[1:]
