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

import bisect
import re
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.components import CornerSpec, Fitted
from suspga.vehicles.quarter_car import QuarterCarResponses

RTOL = 1e-11
ATOL = 1e-13


def suspension_force(spec: CornerSpec, values: Mapping[str, float]):
    """The suspension's force on the body (N, + = up) at an extension e (m, from ride
    height) and its rate v (m/s), written out for scalars: spring (linear,
    progressive or tabulated), damper, stops.

    The same laws as ``components.Fitted`` (the definitions the MuJoCo build is tested
    against), written again here in plain floats (and faster so): the spring
    ks d + k2 d^2 + k3 d^3 at compression d = d_s - e; the damper's piecewise-linear
    curve, continued with its end slopes (cs v when linear); a stop's rate times its
    penetration beyond its clearance.
    """
    fitted = Fitted(spec, values)
    ks = values["ks"]
    k2 = values.get("spring_k2", 0.0) if spec.spring == "progressive" else 0.0
    k3 = values.get("spring_k3", 0.0) if spec.spring == "progressive" else 0.0
    curve = fitted.damper()
    cs = values["cs"]
    vs = [] if curve is None else [float(x) for x in curve.velocity_mps]
    fs = [] if curve is None else [float(x) for x in curve.force_n]
    cb = values.get("bump_stop_clearance", 0.0)
    cr = values.get("rebound_stop_clearance", 0.0)
    bump_law = _stop_law(spec.bump_stop, spec.bump_table, values.get("bump_stop_stiffness"))
    rebound_law = _stop_law(
        spec.rebound_stop, spec.rebound_table, values.get("rebound_stop_stiffness")
    )
    d_s = fitted.static_compression(values["static_load"])

    def damper(v: float) -> float:
        if not vs:
            return cs * v
        i = min(max(bisect.bisect_right(vs, v) - 1, 0), len(vs) - 2)
        return fs[i] + (v - vs[i]) * (fs[i + 1] - fs[i]) / (vs[i + 1] - vs[i])

    spring_law = _stop_law(spec.spring == "table", spec.spring_table, None)

    def force(e: float, v: float) -> float:
        d = d_s - e
        if spec.spring == "table":
            spring = spring_law(d) if d > 0.0 else 0.0
        else:
            spring = ks * d + k2 * d * d + k3 * d * d * d
        bump = bump_law(-cb - e) if e < -cb else 0.0
        rebound = rebound_law(e - cr) if e > cr else 0.0
        return spring - damper(v) + bump - rebound

    return force, damper


def _stop_law(fitted: bool, table: Any, stiffness: float | None):
    """A stop's force (N) at a deflection beyond contact (m, > 0): its rate times it,
    or its table interpolated (continued with the last slope)."""
    if not fitted:
        return lambda d: 0.0
    if table is None:
        return lambda d: stiffness * d
    xs, fs = [float(x) for x in table[0]], [float(f) for f in table[1]]

    def law(d: float) -> float:
        i = min(bisect.bisect_right(xs, d) - 1, len(xs) - 2)
        return fs[i] + (d - xs[i]) * (fs[i + 1] - fs[i]) / (xs[i + 1] - xs[i])

    return law


def _elevation(road: Any, x_m: float) -> tuple[float, float]:
    """The road at one distance: its scalar ``at`` where it has one (event roads),
    else its ``elevation``."""
    if hasattr(road, "at"):
        return road.at(x_m)
    z, slope = road.elevation(np.array([x_m]))
    return float(z[0]), float(slope[0])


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
    suspension, _ = suspension_force(spec, {**params, "static_load": ms * g})
    lift = spec.lift_off if lift_off is None else lift_off
    static = (ms + mus) * g
    z0 = road.elevation(np.zeros(1))[0][0]

    def road_at(t: float) -> tuple[float, float]:
        z, slope = _elevation(road, speed_mps * t)
        return z - z0, slope * speed_mps

    def forces(t: float, y: np.ndarray) -> tuple[float, float, float]:
        xs, vs, xw, vw = y
        travel, v = xs - xw, vs - vw
        f_susp = suspension(travel, v)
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
    end = float(time_s[-1])
    y = _integrate(rhs, events, list(road_kinks_s(road, speed_mps, end)), end, 4, time_s)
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


_CORNER_PREFIX = re.compile(r"^(front|rear)_((left|right)_)?")  # a corner's metric names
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
        base = _CORNER_PREFIX.sub("", name)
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
    """The reference's metrics of one design of a one-speed quarter-car, half-car or
    full-car scenario (``config.Scenario.at_speed``), name -> value.

    Raises:
        ValueError: the scenario's tyres envelop the road (the reference is a point
            follower).
    """
    if scen.road_envelope_m:
        raise ValueError("the nonlinear reference follows the road at a point: no envelope")
    p = scen.parameters(design)
    chosen = dict(scen.kind.components)
    t = scen.road_input().time_s
    if scen.kind.name == "full_car":
        responses = full_car(p, chosen, scen.road, scen.speed_mps, t)
    elif scen.kind.name == "half_car":
        responses = half_car(p, chosen, scen.road, scen.speed_mps, t)
    else:
        responses = quarter_car(p, chosen[""], scen.road, scen.speed_mps, t)
    metrics = scen.kind.ride_metrics(responses, [p], body_freq=scen.body_freq)
    return {k: float(v[0]) for k, v in metrics.items()}


def _integrate(rhs, events, kinks_s: list[float], end: float, nx: int, time_s: np.ndarray):
    """DOP853 from rest to ``end``, stopped and restarted at every event and road kink;
    the state (nstep, nx) at ``time_s``."""
    for e in events:
        e.terminal = True
    pieces = []  # (t0, t1, dense solution)
    t0, y0 = 0.0, np.zeros(nx)
    for stop in [*kinks_s, end]:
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
    y = np.empty((len(time_s), nx))
    for k, t in enumerate(time_s):
        i = max(int(np.searchsorted(starts, t, side="right")) - 1, 0)
        y[k] = pieces[i][2](min(max(t, pieces[i][0]), pieces[i][1]))
    return y


def _corner(
    params: Mapping[str, float],
    specs: Mapping[str, CornerSpec],
    prefix: str,
    suffix: str,
    spring_load: float,
) -> dict[str, Any]:
    """One corner of a half or full car: its components' force laws and constants.

    Args:
        params: the design's parameters.
        specs: corner prefix -> its components (absent: linear).
        prefix: the corner's (``front_``, ``front_left_``...).
        suffix: its axle's parameter suffix (``f``, ``r``).
        spring_load: the static force in its spring, N.

    Returns:
        ``fitted``, ``suspension`` (extension, rate -> force on the body, N),
        ``damper``, ``spec``, ``mus``, ``kt``, ``ct`` and ``W`` (static tyre load, N).
    """
    spec = specs.get(prefix, CornerSpec())
    values = {k[len(prefix) :]: v for k, v in params.items() if k.startswith(prefix)}
    values |= {"ks": params[f"ks_{suffix}"], "cs": params[f"cs_{suffix}"]}
    suspension, damper = suspension_force(spec, {**values, "static_load": spring_load})
    return {
        "fitted": Fitted(spec, values),
        "suspension": suspension,
        "damper": damper,
        "spec": spec,
        "mus": params[f"mus_{suffix}"],
        "kt": params[f"kt_{suffix}"],
        "ct": params[f"ct_{suffix}"],
        "W": spring_load + params[f"mus_{suffix}"] * GRAVITY_MPS2,
    }


def _corner_events(corner: Mapping[str, Any], extension, extension_rate, raw_tyre) -> list:
    """The kinks of one corner's forces as solve_ivp event functions of (t, y): its
    damper's breakpoint velocities, its stops' edges, its tyre's touchdown/lift-off
    (``raw_tyre``: the unclamped tyre force)."""
    events = []
    curve = corner["fitted"].damper()
    for knee in () if curve is None else curve.velocity_mps[1:-1]:
        events.append(lambda t, y, k=knee, f=extension_rate: f(t, y) - k)
    v = corner["fitted"].values
    if corner["spec"].bump_stop:
        events.append(lambda t, y, c=v["bump_stop_clearance"], f=extension: f(t, y) + c)
    if corner["spec"].rebound_stop:
        events.append(lambda t, y, c=v["rebound_stop_clearance"], f=extension: f(t, y) - c)
    if corner["spec"].lift_off:
        events.append(raw_tyre)
    return events


def half_car(
    params: Mapping[str, float],
    specs: Mapping[str, CornerSpec],
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
):
    """One nonlinear half car (small-angle pitch plane, as the exact linear reference)
    over ``road`` from static equilibrium, the rear wheel a + b behind the front.

    With z, theta (nose down) the body's heave and pitch, zf, zr the wheels, the axle
    extensions are e_f = z - a theta - zf, e_r = z + b theta - zr, and per axle
    F = S(d_s - e) - D(e') + B(e) - R(e) pushes the body up at its axle::

        ms z'' = F_f + F_r - ms g          Iy theta'' = -a F_f + b F_r
        mus zw'' = T - F - mus g           T = W + kt (zg - zw) + ct (zg' - zw')

    (T clamped at 0 for a lift-off tyre; W the axle's static tyre load).

    Args:
        params: the design's parameters (the half car's and its axles' components,
            prefixed ``front_``/``rear_``).
        specs: ``front_``/``rear_`` -> that axle's components (absent: linear).
        road, speed_mps, time_s: as :func:`quarter_car`.

    Returns:
        ``HalfCarResponses`` at ``time_s``, with every axle's velocity, tyre load and
        damper force.
    """
    from suspga.vehicles.half_car import one_design  # the kind's own record

    g = GRAVITY_MPS2
    ms, iy, a, b = params["ms"], params["iy"], params["a"], params["b"]
    z0 = road.elevation(np.zeros(1))[0][0]
    axles = []
    for axle, arm, share, suffix, delay in (
        ("front", -a, b, "f", 0.0),
        ("rear", b, a, "r", a + b),
    ):
        corner = _corner(params, specs, f"{axle}_", suffix, ms * g * share / (a + b))
        axles.append({**corner, "arm": arm, "delay": delay})

    delays = [ax["delay"] for ax in axles]

    def roads_at(t: float) -> tuple[list[float], list[float]]:
        """Both wheels' road elevation and its rate at t (0 on the flat approach)."""
        zg, zgd = [0.0, 0.0], [0.0, 0.0]
        for i, delay in enumerate(delays):
            x = speed_mps * t - delay
            if x >= 0.0:
                z, slope = _elevation(road, x)
                zg[i], zgd[i] = z - z0, slope * speed_mps
        return zg, zgd

    def forces(t: float, y: np.ndarray) -> list[tuple[float, float, float]]:
        z, th, zf, zr, vz, vth, vf, vr = y
        zg, zgd = roads_at(t)
        out = []
        for i, (ax, zw, vw) in enumerate(((axles[0], zf, vf), (axles[1], zr, vr))):
            e = z + ax["arm"] * th - zw
            ev = vz + ax["arm"] * vth - vw
            f = ax["suspension"](e, ev)
            raw = ax["W"] + ax["kt"] * (zg[i] - zw) + ax["ct"] * (zgd[i] - vw)
            tyre = max(raw, 0.0) if ax["spec"].lift_off else raw
            out.append((f, tyre, raw))
        return out

    def rhs(t: float, y: np.ndarray) -> list[float]:
        (ff, tf, _), (fr, tr, _) = forces(t, y)
        return [
            *y[4:],
            (ff + fr) / ms - g,
            (axles[0]["arm"] * ff + axles[1]["arm"] * fr) / iy,
            (tf - ff) / axles[0]["mus"] - g,
            (tr - fr) / axles[1]["mus"] - g,
        ]

    events = []
    for i, (ax, wheel) in enumerate(zip(axles, (2, 3), strict=True)):
        arm = ax["arm"]

        def extension_rate(t, y, arm=arm, wheel=wheel):
            return y[4] + arm * y[5] - y[4 + wheel]

        def extension(t, y, arm=arm, wheel=wheel):
            return y[0] + arm * y[1] - y[wheel]

        raw_tyre = lambda t, y, i=i: forces(t, y)[i][2]  # noqa: E731
        events += _corner_events(ax, extension, extension_rate, raw_tyre)
    end = float(time_s[-1])
    kinks = sorted(
        {
            *road_kinks_s(road, speed_mps, end),
            *(k + (a + b) / speed_mps for k in road_kinks_s(road, speed_mps, end)),
            (a + b) / speed_mps,
        }
        - {0.0}
    )
    kinks = [k for k in kinks if k < end]
    y = _integrate(rhs, events, kinks, end, 8, time_s)
    n = len(time_s)
    acc = np.empty((n, 2))
    load = np.empty((n, 2))
    for k, t in enumerate(time_s):
        (ff, tf, _), (fr, tr, _) = forces(float(t), y[k])
        acc[k] = ((ff + fr) / ms - g, (axles[0]["arm"] * ff + axles[1]["arm"] * fr) / iy)
        load[k] = (tf, tr)
    evf = y[:, 4] - a * y[:, 5] - y[:, 6]
    evr = y[:, 4] + b * y[:, 5] - y[:, 7]
    static = np.array([[axles[0]["W"], axles[1]["W"]]])
    row = {
        "front": (evf, load[:, 0], axles[0]),
        "rear": (evr, load[:, 1], axles[1]),
    }
    extra = {}
    for axle, (ev, tl, ax) in row.items():
        extra[f"{axle}_susp_velocity_mps"] = ev[None]
        extra[f"{axle}_tire_load_n"] = tl[None]
        extra[f"{axle}_damper_force_n"] = np.array([ax["damper"](float(x)) for x in ev])[None]
    return one_design(params, time_s, y[:, :4], acc, load, static, **extra)


def full_car(
    params: Mapping[str, float],
    specs: Mapping[str, CornerSpec],
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
):
    """One nonlinear full car (small angles, as the exact linear reference) over
    ``road`` from static equilibrium: left wheels on its left path, right wheels on its
    right one (a one-track road: both), rear wheels a + b behind the front.

    With z, theta (nose down), phi (left up) the body's heave, pitch and roll and zw
    each wheel, a corner at (x, y) from the CG has extension e = z - x theta + y phi - zw;
    its suspension F = S(d_s - e) - D(e') + B(e) - R(e) and its axle's anti-roll bar
    f = -+ karb (e_left - e_right) (minus on the left) push the body up there::

        ms z'' = sum(F + f) - ms g     Iy theta'' = sum(-x (F + f))   Ix phi'' = sum(y (F + f))
        mus zw'' = T - (F + f) - mus g       T = W + kt (zg - zw) + ct (zg' - zw')

    (T clamped at 0 for a lift-off tyre; W the corner's static tyre load).

    Args:
        params: the design's parameters (the full car's and its corners' components,
            prefixed ``front_left_`` ...).
        specs: corner prefix -> its components (absent: linear).
        road, speed_mps, time_s: as :func:`quarter_car`.

    Returns:
        ``FullCarResponses`` at ``time_s``, with every corner's velocity, tyre load and
        damper force.
    """
    from suspga.roads.two_track import track_of
    from suspga.vehicles.full_car import CORNER_NAMES, one_design

    g = GRAVITY_MPS2
    ms, iy, ix, a, b = (params[k] for k in ("ms", "iy", "ix", "a", "b"))
    corners = []
    for name in CORNER_NAMES:
        axle, side = name.split("_")
        share = (b if axle == "front" else a) / (a + b) / 2.0
        corner = _corner(params, specs, f"{name}_", axle[0], ms * g * share)
        half_track = params[f"t{axle[0]}"] / 2.0
        path = track_of(road, side)
        corners.append(
            {
                **corner,
                "x": a if axle == "front" else -b,
                "y": half_track if side == "left" else -half_track,
                "delay": 0.0 if axle == "front" else a + b,
                "road": path,
                "z0": path.elevation(np.zeros(1))[0][0],
            }
        )
    bars = (params["karb_f"], params["karb_r"])

    def roads_at(t: float) -> tuple[list[float], list[float]]:
        """Each wheel's road elevation and its rate at t (0 on the flat approach)."""
        zg, zgd = [0.0] * 4, [0.0] * 4
        for i, c in enumerate(corners):
            x = speed_mps * t - c["delay"]
            if x >= 0.0:
                z, slope = _elevation(c["road"], x)
                zg[i], zgd[i] = z - c["z0"], slope * speed_mps
        return zg, zgd

    def extensions(y: np.ndarray) -> tuple[list[float], list[float]]:
        z, th, ph = y[0], y[1], y[2]
        vz, vth, vph = y[7], y[8], y[9]
        e = [z - c["x"] * th + c["y"] * ph - y[3 + i] for i, c in enumerate(corners)]
        ev = [vz - c["x"] * vth + c["y"] * vph - y[10 + i] for i, c in enumerate(corners)]
        return e, ev

    def forces(t: float, y: np.ndarray) -> list[tuple[float, float, float]]:
        """Per corner: (force on the body, N: suspension and bar; tyre force; the tyre
        force unclamped)."""
        zg, zgd = roads_at(t)
        e, ev = extensions(y)
        out = []
        for i, c in enumerate(corners):
            bar = bars[i // 2] * (e[i] - e[i ^ 1])  # i ^ 1: the same axle's other wheel
            f = c["suspension"](e[i], ev[i]) - bar
            raw = c["W"] + c["kt"] * (zg[i] - y[3 + i]) + c["ct"] * (zgd[i] - y[10 + i])
            out.append((f, max(raw, 0.0) if c["spec"].lift_off else raw, raw))
        return out

    def accelerations(f: list[tuple[float, float, float]]) -> list[float]:
        body = [ff for ff, _, _ in f]
        return [
            sum(body) / ms - g,
            sum(-c["x"] * fb for c, fb in zip(corners, body, strict=True)) / iy,
            sum(c["y"] * fb for c, fb in zip(corners, body, strict=True)) / ix,
            *((tyre - fb) / c["mus"] - g for c, (fb, tyre, _) in zip(corners, f, strict=True)),
        ]

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [*y[7:], *accelerations(forces(t, y))]

    events = []
    for i in range(4):

        def extension(t, y, i=i):
            return extensions(y)[0][i]

        def extension_rate(t, y, i=i):
            return extensions(y)[1][i]

        raw_tyre = lambda t, y, i=i: forces(t, y)[i][2]  # noqa: E731
        events += _corner_events(corners[i], extension, extension_rate, raw_tyre)
    end = float(time_s[-1])
    kinks = {(a + b) / speed_mps}
    for path in {id(c["road"]): c["road"] for c in corners}.values():
        for k in road_kinks_s(path, speed_mps, end):
            kinks |= {k, k + (a + b) / speed_mps}
    kinks = sorted(k for k in kinks - {0.0} if k < end)
    y = _integrate(rhs, events, kinks, end, 14, time_s)
    n = len(time_s)
    acc = np.empty((n, 7))
    load = np.empty((n, 4))
    for k, t in enumerate(time_s):
        f = forces(float(t), y[k])
        acc[k] = accelerations(f)
        load[k] = [tyre for _, tyre, _ in f]
    e = np.array([extensions(row)[0] for row in y])
    ev = np.array([extensions(row)[1] for row in y])
    static = np.array([[c["W"] for c in corners]])
    dampers = {
        f"{name}_damper_force_n": np.array([c["damper"](float(v)) for v in ev[:, i]])[None]
        for i, (name, c) in enumerate(zip(CORNER_NAMES, corners, strict=True))
    }
    return one_design(params, time_s, y[:, :7], acc, load, static, e, ev, **dampers)
