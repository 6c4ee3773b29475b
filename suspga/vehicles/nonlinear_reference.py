"""An independent reference for nonlinear quarter cars: the equations of motion written
out by hand and integrated with scipy (DOP853, tight tolerances), restarting at every
kink of the forces so that no step straddles one.

It shares nothing with the MuJoCo path but the component force laws of
:class:`~suspga.vehicles.components.Fitted` (the definitions being checked) and the
road's own ``elevation`` function, which it evaluates in continuous time (no sampling,
no hold). With x_s, x_w the body and wheel heights from static equilibrium, travel
t = x_s - x_w (+ = extension), its rate v, zg the road::

    F_susp = S(d_s - t) - D(v) + B(t) - R(t)     spring, damper, bump and rebound stops
    F_tyre = W + kt (zg - x_w) + ct (zg' - x_w')  (max(0, .) for a lift-off tyre)
    ms x_s'' = F_susp - ms g
    mus x_w'' = F_tyre - F_susp - mus g

with S the spring force at compression d (d_s: static, S(d_s) = ms g), D the damper
curve, W = (ms + mus) g the static tyre load. Kinks: the damper curve's breakpoint
velocities, the stop edges, the tyre's touchdown and lift-off, and the road's own
(a profile's samples, an event's edges).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.components import CornerSpec, Fitted
from suspga.vehicles.quarter_car import QuarterCarResponses

RTOL = 1e-11
ATOL = 1e-13


def road_kinks_s(road: Any, speed_mps: float, end_s: float) -> np.ndarray:
    """Times (s) in (0, end_s) where the road's slope jumps, for a point follower."""
    kinks = getattr(road, "kinks_m", None)
    if kinks is not None:
        x = np.asarray(kinks(), dtype=float)
    elif hasattr(road, "profile"):
        x = road.profile.distance_m - road.profile.distance_m[0]
    else:
        x = np.empty(0)
    t = x / speed_mps
    return t[(t > 0) & (t < end_s)]


def quarter_car(
    params: Mapping[str, float],
    spec: CornerSpec,
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
    *,
    lift_off: bool | None = None,
) -> QuarterCarResponses:
    """One nonlinear quarter car over ``road`` from static equilibrium.

    Args:
        params: the design's parameters (``ks, cs, kt, ct, ms, mus`` and the
            components' own).
        spec: its components.
        road: a road with ``elevation(x) -> (zg, slope)`` (any ``suspga.roads`` road).
        speed_mps: speed, m/s.
        time_s: (nstep,) output times, from 0.
        lift_off: overrides ``spec.lift_off``.

    Returns:
        Responses at ``time_s`` (instantaneous values: accelerations and tyre force
        at each time), with ``susp_velocity_mps``.
    """
    g = GRAVITY_MPS2
    ms, mus, kt, ct = params["ms"], params["mus"], params["kt"], params["ct"]
    fitted = Fitted(spec, {**params})
    curve = fitted.damper()
    lift = spec.lift_off if lift_off is None else lift_off
    static = (ms + mus) * g
    d_s = fitted.static_compression(ms * g)
    z0 = road.elevation(np.zeros(1))[0][0]

    def road_at(t: float) -> tuple[float, float]:
        zg, slope = road.elevation(np.array([speed_mps * t]))
        return float(zg[0] - z0), float(slope[0] * speed_mps)

    def forces(t: float, y: np.ndarray) -> tuple[float, float, float]:
        xs, vs, xw, vw = y
        travel, v = xs - xw, vs - vw
        bump, rebound = fitted.stop_force(np.array(travel))
        f_susp = (
            float(fitted.spring_force(np.array(d_s - travel)))
            - float(fitted.damper_force(np.array(v)))
            + float(bump)
            - float(rebound)
        )
        zg, zgd = road_at(t)
        f_tyre = static + kt * (zg - xw) + ct * (zgd - vw)
        return f_susp, (max(f_tyre, 0.0) if lift else f_tyre), f_tyre

    def rhs(t: float, y: np.ndarray) -> list[float]:
        f_susp, f_tyre, _ = forces(t, y)
        return [y[1], f_susp / ms - g, y[3], (f_tyre - f_susp) / mus - g]

    events = []
    if curve is not None:
        for knee in curve.velocity_mps[1:-1]:  # the end points are no kinks
            events.append(lambda t, y, k=knee: (y[1] - y[3]) - k)
    if spec.bump_stop:
        events.append(lambda t, y: (y[0] - y[2]) + params["bump_stop_clearance"])
    if spec.rebound_stop:
        events.append(lambda t, y: (y[0] - y[2]) - params["rebound_stop_clearance"])
    if lift:
        events.append(lambda t, y: forces(t, y)[2])
    for e in events:
        e.terminal = True

    end = float(time_s[-1])
    stops = [*road_kinks_s(road, speed_mps, end), end]
    pieces = []  # (t0, t1, dense solution)
    t0, y0 = 0.0, np.zeros(4)
    for stop in stops:
        while t0 < stop:
            sol = solve_ivp(
                rhs,
                (t0, stop),
                y0,
                method="DOP853",
                rtol=RTOL,
                atol=ATOL,
                events=events or None,
                dense_output=True,
            )
            if sol.status < 0:
                raise RuntimeError(f"reference integration failed at t={t0:.6f} s: {sol.message}")
            t1 = float(sol.t[-1])
            pieces.append((t0, t1, sol.sol))
            # past a kink by a hair, so that its event does not fire again at once
            t_next = min(t1 + 1e-12 * max(1.0, t1), stop) if sol.status == 1 else t1
            y0 = sol.sol(t_next) if sol.status == 1 else sol.y[:, -1]
            t0 = t_next
    starts = np.array([p[0] for p in pieces])
    y = np.empty((len(time_s), 4))
    for k, t in enumerate(time_s):
        i = max(int(np.searchsorted(starts, t, side="right")) - 1, 0)
        y[k] = pieces[i][2](min(max(t, pieces[i][0]), pieces[i][1]))
    acc = np.empty(len(time_s))
    tyre = np.empty(len(time_s))
    for k, t in enumerate(time_s):
        f_susp, f_tyre, _ = forces(float(t), y[k])
        acc[k] = f_susp / ms - g
        tyre[k] = f_tyre - static
    return QuarterCarResponses(
        time_s=np.asarray(time_s),
        timestep_s=float(time_s[1] - time_s[0]),
        body_disp_m=y[None, :, 0],
        wheel_disp_m=y[None, :, 2],
        body_accel_mps2=acc[None],
        susp_travel_m=(y[:, 0] - y[:, 2])[None],
        tire_force_n=tyre[None],
        static_tire_force_n=np.array([static]),
        failure=(None,),
        susp_velocity_mps=(y[:, 1] - y[:, 3])[None],
        tire_load_n=(tyre + static)[None],
    )


TIME_METRICS = ("airborne_time_s", "longest_airborne_s", "bump_stop_time_s", "rebound_stop_time_s")
TOLERANCE = 0.005  # 0.5 %


def agreement(
    simulated: Mapping[str, float], reference: Mapping[str, float], *, dt: float, weight_n: float
) -> dict[str, float]:
    """Each metric's disagreement with the reference in units of its tolerance (<= 1
    agrees): 0.5 % relative; times (counted in samples) within 4 samples, an edge
    pair for each of two intervals; the minimum tyre load ratio and a stop's peak
    force, which are 0 when the tyre lifts or the stop stays clear, within 0.5 % of
    the static load (``weight_n``: the spring's, N) where they are near 0. Jerk is
    left out: a point follower's road slope jumps, so its jerk has no converged peak
    (docs/design.md)."""
    out = {}
    for name, r in reference.items():
        s = simulated[name]
        if name.endswith("_jerk"):
            continue
        base = name.removeprefix("front_").removeprefix("rear_")
        if base in TIME_METRICS:
            out[name] = abs(s - r) / (4 * dt)
        elif base == "min_tire_load_ratio":
            out[name] = abs(s - r) / max(TOLERANCE * abs(r), TOLERANCE)
        elif base.endswith("_stop_force"):
            out[name] = abs(s - r) / max(TOLERANCE * abs(r), TOLERANCE * weight_n)
        elif r == 0.0:
            out[name] = 0.0 if s == 0.0 else np.inf
        else:
            out[name] = abs(s / r - 1.0) / TOLERANCE
    return out


def scenario_metrics(scen: Any, design: Mapping[str, float]) -> dict[str, float]:
    """The reference's metrics of one design of a one-speed quarter-car scenario
    (``config.Scenario.at_speed``), name -> value."""
    p = scen.parameters(design)
    spec = dict(scen.kind.components)[""]
    responses = quarter_car(p, spec, scen.road, scen.speed_mps, scen.road_input().time_s)
    metrics = scen.kind.ride_metrics(responses, [p], body_freq=scen.body_freq)
    return {k: float(v[0]) for k, v in metrics.items()}
