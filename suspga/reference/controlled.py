"""An independent reference for controlled cars: the linear equations of motion
written out by hand and solved exactly (the matrix exponential, ``scipy.linalg.expm``)
between the instants where anything changes: a controller sample, a command taking
effect (the law is applied at each sample, its command held until the next one), a
sample of the road profile under any tyre and a tyre reaching the road's start.
Between those instants the plant is linear with constant commands and each tyre's road
rises at a constant rate, so the solution is exact: no step straddles a switch. (The
road must be a sampled profile: linear between its samples.)

It shares with the MuJoCo path only the control laws (``suspga.control.laws``, the
definitions being checked) and the road's own ``elevation``, evaluated in continuous
time. With q the coordinates from static equilibrium (M, C, K the car's linear mass,
damping and stiffness, the controlled corners' passive damping removed), a controlled
corner with body point b.q above wheel q_w (extension e = b.q - q_w) and F its force
along the extension, zg_i the road under tyre i (on wheel coordinate w_i)::

    M q'' + C q' + K q = sum_i e_{w_i} (kt_i zg_i + ct_i zg_i') + sum_j (b_j - e_{w_j}) F_j
    F = -c e'                      (semi-active, c the held command)
    F = a,  a' = (u - a) / tau     (active with a lag, u the held command; F = u without)

The quarter car: q = [x_s, x_w], b = [1, 0] (with a seat: q = [x_s, x_w, x_seat],
b = [1, 0, 0]). The half car: q = [z, theta, zf, zr]
(pitch nose down), b = [1, -a, 0, 0] at the front and [1, b, 0, 0] at the rear; the
full car: q = [z, theta, phi, four wheels], b = [1, -x, y, 0, ...] at a corner (x, y)
from the CG, each side's tyres on their track. Rear tyres run a + b behind the front,
on the flat approach until they reach the road's start.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.linalg import expm

from suspga.control import ACTIVE, ControlSpec, Sensed, command, initial_command, law_values
from suspga.control.compose import with_controls
from suspga.reference.nonlinear import _elevation, road_kinks_s
from suspga.vehicles import half_car as hc
from suspga.vehicles import quarter_car as qc
from suspga.vehicles import quarter_car_seat as qcs
from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.quarter_car import QuarterCarResponses
from suspga.vehicles.quarter_car_seat import SeatCarResponses


@dataclass(frozen=True)
class Tyre:
    """A tyre: its wheel coordinate, stiffness (N/m), damping (N.s/m), how far it runs
    behind the front tyre (m) and its road (None: the car's)."""

    wheel: int
    kt: float
    ct: float
    behind_m: float = 0.0
    road: Any = None


@dataclass(frozen=True)
class ControlledCorner:
    """A controlled corner: its parameter prefix and controller, the body point above
    it (b, (n,): its height b.q), its tyre's index and, for ``lqr``, the design's
    parameters -> its quarter car's (``Corner.quarter_car``; None: the parameters
    are the quarter car's)."""

    prefix: str
    spec: ControlSpec
    body: np.ndarray
    tyre: int
    plant_of: Callable[[Mapping[str, float]], Mapping[str, float]] | None = None


def run(
    m: np.ndarray,
    c: np.ndarray,
    k: np.ndarray,
    tyres: Sequence[Tyre],
    corners: Sequence[ControlledCorner],
    params: Mapping[str, float],
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> dict[str, np.ndarray]:
    """One linear car with controlled corners over ``road`` from static equilibrium.

    Args:
        m, c, k: (n, n) mass, damping (without the controlled corners' passive
            damping) and stiffness matrices, tyres included.
        tyres, corners: as :class:`Tyre`, :class:`ControlledCorner`.
        params: the design's parameters (the laws' numbers, with their prefixes).
        road: a road with ``elevation(x) -> (zg, slope)``.
        speed_mps: speed, m/s.
        time_s: (nstep,) output times from 0, the simulation's grid (the controllers
            sample on it).

    Returns:
        ``q``, ``v`` (nstep, n) coordinates and rates, ``acc`` (nstep, n) each rate's
        change over the step after each time / dt (as the simulator measures), ``zg``,
        ``zgd`` (nstep, ntyre) the road under each tyre, and per corner prefix
        ``<prefix>force``, ``<prefix>command``, ``<prefix>rate`` (nstep,): its force,
        the command in force from each time on, its extension rate.
    """
    out_time = np.asarray(time_s)
    grid = np.append(out_time, 2 * out_time[-1] - out_time[-2])  # one step beyond
    n, ntyre = len(m), len(tyres)
    dt = float(grid[1] - grid[0])
    paths = [tyre.road if tyre.road is not None else road for tyre in tyres]
    z0 = [path.elevation(np.zeros(1))[0][0] for path in paths]
    minv = np.linalg.inv(m)
    laws = []
    for corner in corners:
        values, why = law_values(corner.spec.law, [params], corner.prefix, corner.plant_of)
        if why[0] is not None:
            raise ValueError(why[0])
        active = corner.spec.law in ACTIVE
        bandwidth = params.get(corner.prefix + "bandwidth_hz", 0.0) if active else 0.0
        tau = 1.0 / (2 * np.pi * bandwidth) if bandwidth > 0 else 0.0
        every = max(1, round(1.0 / (corner.spec.rate_hz * dt)))
        delay = round(corner.spec.delay_s / dt)
        d = corner.body.copy()
        d[tyres[corner.tyre].wheel] -= 1.0  # the extension e = d.q; F acts along +d
        laws.append({"values": values, "active": active, "tau": tau, "every": every,
                     "delay": delay, "d": d})  # fmt: skip
    lags = [j for j, law in enumerate(laws) if law["tau"]]
    nx = 2 * n + len(lags)
    izg = nx  # then per tyre: zg, slope; then 1
    ione = nx + 2 * ntyre

    def roads_at(t: float) -> tuple[np.ndarray, np.ndarray]:
        """Each tyre's road and its rate at t (0 on the flat approach)."""
        zg, zgd = np.zeros(ntyre), np.zeros(ntyre)
        for i, tyre in enumerate(tyres):
            x = speed_mps * t - tyre.behind_m
            if x >= 0.0:
                z, slope = _elevation(paths[i], x)
                zg[i], zgd[i] = z - z0[i], slope * speed_mps
        return zg, zgd

    def system(held: Sequence[float]) -> np.ndarray:
        """M of w' = M w over a stretch with the commands held: w = [q, q', the lagged
        forces, (zg, s) per tyre, 1], each road rising at its constant rate s."""
        a = np.zeros((ione + 1, ione + 1))
        a[:n, n : 2 * n] = np.eye(n)
        damping = c.copy()
        force_in = np.zeros((n, ione + 1))  # generalised forces from the inputs
        for j, (law, u) in enumerate(zip(laws, held, strict=True)):
            d = law["d"]
            if not law["active"]:
                damping = damping + u * np.outer(d, d)  # F = -c e' acts along d
            elif law["tau"]:
                i = 2 * n + lags.index(j)
                force_in[:, i] += d
                a[i, i], a[i, ione] = -1.0 / law["tau"], u / law["tau"]
            else:
                force_in[:, ione] += d * u
        for i, tyre in enumerate(tyres):
            force_in[tyre.wheel, izg + 2 * i] += tyre.kt
            force_in[tyre.wheel, izg + 2 * i + 1] += tyre.ct
            a[izg + 2 * i, izg + 2 * i + 1] = 1.0
        a[n : 2 * n, :n] = -minv @ k
        a[n : 2 * n, n : 2 * n] = -minv @ damping
        a[n : 2 * n] += minv @ force_in
        return a

    nrec = len(grid)
    end = float(grid[-1])
    samples = {j: range(0, nrec, law["every"]) for j, law in enumerate(laws)}
    instants = set()
    for j, law in enumerate(laws):
        instants |= {*samples[j], *(min(s + law["delay"], nrec - 1) for s in samples[j])}
    kinks = {0.0, end, *(grid[i] for i in instants)}
    for tyre, path in zip(tyres, paths, strict=True):
        start = tyre.behind_m / speed_mps
        kinks |= {start, *(start + t for t in road_kinks_s(path, speed_mps, end))}
    breaks = sorted(t for t in kinks if 0.0 <= t <= end)
    y = np.zeros(nx)
    out = np.empty((nrec, nx))
    held_at = np.empty((nrec, len(laws)))
    current = [
        float(initial_command(corner.spec.law, law["values"])[0])
        for corner, law in zip(corners, laws, strict=True)
    ]
    pending: list[list[tuple[int, float]]] = [[] for _ in laws]
    idx = 0  # next output sample
    for t0, t1 in itertools.pairwise(breaks):
        # the controllers at the samples in [t0, t1): a sample at t0 reads the state there
        while idx < nrec and grid[idx] <= t0 + 1e-12:
            zg_now, _ = roads_at(float(grid[idx]))
            for j, (corner, law) in enumerate(zip(corners, laws, strict=True)):
                if idx % law["every"] == 0:
                    sensed = _sensed(y, out, idx, dt, n, corner, law, tyres, zg_now, lags, j,
                                     current[j])  # fmt: skip
                    cmd = command(corner.spec.law, law["values"], sensed)
                    pending[j].append((idx + law["delay"], float(cmd[0])))
                while pending[j] and pending[j][0][0] <= idx:
                    current[j] = pending[j].pop(0)[1]
            out[idx], held_at[idx] = y, current
            idx += 1
        zg0, _ = roads_at(t0)
        _, slope = roads_at(0.5 * (t0 + t1))  # each profile's slope over the stretch
        w0 = np.concatenate([y, np.ravel(np.column_stack([zg0, slope])), [1.0]])
        a = system(current)
        inside = np.flatnonzero((grid > t0 + 1e-12) & (grid < t1 - 1e-12))
        if inside.size:  # the grid inside the stretch: exact steps of dt from the first
            w = expm(a * (grid[inside[0]] - t0)) @ w0
            step = expm(a * dt)
            for i in inside:
                out[i], held_at[i] = w[:nx], current
                idx = i + 1
                w = step @ w
        y = (expm(a * (t1 - t0)) @ w0)[:nx]  # at t1
    while idx < nrec:
        out[idx], held_at[idx] = y, current
        idx += 1
    q, v = out[:, :n], out[:, n : 2 * n]
    acc = np.diff(v, axis=0) / dt
    roads = [roads_at(float(t)) for t in out_time]
    result = {
        "q": q[:-1], "v": v[:-1], "acc": acc,
        "zg": np.array([r[0] for r in roads]), "zgd": np.array([r[1] for r in roads]),
    }  # fmt: skip
    for j, (corner, law) in enumerate(zip(corners, laws, strict=True)):
        rate = v[:-1] @ law["d"]
        if not law["active"]:
            force = -held_at[:-1, j] * rate
        elif law["tau"]:
            force = out[:-1, 2 * n + lags.index(j)]
        else:
            force = held_at[:-1, j]
        result[corner.prefix + "force"] = force
        result[corner.prefix + "command"] = held_at[:-1, j]
        result[corner.prefix + "rate"] = rate
    return result


def _sensed(y, out, idx, dt, n, corner, law, tyres, zg_now, lags, j, held) -> Sensed:
    """What corner j's sensors give at sample ``idx`` (state y there)."""
    b, w = corner.body, tyres[corner.tyre].wheel
    v_body = float(b @ y[n : 2 * n])
    before = float(b @ out[idx - 1, n : 2 * n]) if idx else v_body
    force = y[2 * n + lags.index(j)] if law["tau"] else held
    return Sensed(
        v_body=np.array([v_body]),
        v_wheel=np.array([y[n + w]]),
        a_body=np.array([(v_body - before) / dt]),
        travel=np.array([float(b @ y[:n]) - y[w]]),
        tire_deflection=np.array([y[w] - zg_now[corner.tyre]]),
        actuator_force=np.array([force]),
    )


def _one_wheel(
    params: Mapping[str, float],
    spec: ControlSpec,
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
    seat: bool,
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """One controlled corner on one wheel (q = [x_s, x_w], and x_seat on its cushion
    over the body with ``seat``): the engine's run and the responses fields the quarter
    car and the seat car share."""
    ks, kt, ct, ms, mus = (params[key] for key in ("ks", "kt", "ct", "ms", "mus"))
    cs = params.get("cs", 0.0)
    masses = [ms, mus] + ([params["m_seat"]] if seat else [])
    n = len(masses)
    suspension = np.array([1.0, -1.0, 0.0][:n])  # x_s - x_w
    k = ks * np.outer(suspension, suspension)
    c = cs * np.outer(suspension, suspension)
    k[1, 1] += kt
    c[1, 1] += ct
    if seat:
        cushion = np.array([-1.0, 0.0, 1.0])  # x_seat - x_s
        k += params["ks_seat"] * np.outer(cushion, cushion)
        c += params["cs_seat"] * np.outer(cushion, cushion)
    body = np.eye(n)[0]
    own = (qcs if seat else qc).CORNERS[0]
    corner = ControlledCorner("", spec, body, 0, own.quarter_car)
    r = run(np.diag(masses), c, k, [Tyre(1, kt, ct)], [corner], params, road, speed_mps, time_s)
    q, v = r["q"], r["v"]
    common = {
        "time_s": np.asarray(time_s),
        "timestep_s": float(time_s[1] - time_s[0]),
        "body_disp_m": q[None, :, 0],
        "wheel_disp_m": q[None, :, 1],
        "body_accel_mps2": r["acc"][None, :, 0],
        "susp_travel_m": (q[:, 0] - q[:, 1])[None],
        "tire_force_n": (kt * (r["zg"][:, 0] - q[:, 1]) + ct * (r["zgd"][:, 0] - v[:, 1]))[None],
        "static_tire_force_n": np.array([sum(masses) * GRAVITY_MPS2]),
        "failure": (None,),
        "susp_velocity_mps": (v[:, 0] - v[:, 1])[None],
    }
    return r, common


def quarter_car(
    params: Mapping[str, float],
    spec: ControlSpec,
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> Any:
    """One controlled quarter car (q = [x_s, x_w]) over ``road``: its responses, with
    the controlled corner's force, command (in force from each time on) and extension
    rate; the body's acceleration over each step, as the simulator measures it."""
    r, common = _one_wheel(params, spec, road, speed_mps, time_s, seat=False)
    return _with_corners(QuarterCarResponses(**common), r, [("", spec)])


def seat_car(
    params: Mapping[str, float],
    spec: ControlSpec,
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> Any:
    """One controlled quarter car with a seat (q = [x_s, x_w, x_seat], the cushion
    between body and seat) over ``road``: its responses with the controlled corner's
    force, command and extension rate (the controller senses the body, not the seat)."""
    r, common = _one_wheel(params, spec, road, speed_mps, time_s, seat=True)
    q = r["q"]
    passive = SeatCarResponses(
        **common,
        seat_disp_m=q[None, :, 2],
        seat_accel_mps2=r["acc"][None, :, 2],
        seat_travel_m=(q[:, 2] - q[:, 0])[None],
    )
    return _with_corners(passive, r, [("", spec)])


def half_car(
    params: Mapping[str, float],
    controls: Sequence[tuple[str, ControlSpec]],
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> Any:
    """One half car with controlled axles (q = [z, theta, zf, zr], small-angle pitch
    as the exact linear reference) over ``road``, the rear tyre a + b behind: its
    responses with each controlled axle's force, command and extension rate."""
    m, c, k = hc.mck(params)  # the controlled axles' cs are 0 (the loader's rule)
    a, b = params["a"], params["b"]
    tyres = [
        Tyre(2, params["kt_f"], params["ct_f"]),
        Tyre(3, params["kt_r"], params["ct_r"], a + b),
    ]
    bodies = {
        "front_": (np.array([1.0, -a, 0.0, 0.0]), 0),
        "rear_": (np.array([1.0, b, 0.0, 0.0]), 1),
    }
    own = {c.prefix: c.quarter_car for c in hc.CORNERS}
    corners = [ControlledCorner(prefix, spec, *bodies[prefix], own[prefix])
               for prefix, spec in controls]  # fmt: skip
    r = run(m, c, k, tyres, corners, params, road, speed_mps, time_s)
    q, v, acc = r["q"], r["v"], r["acc"]
    zf, zr = q[:, 2], q[:, 3]
    tyre_f = tyres[0].kt * (r["zg"][:, 0] - zf) + tyres[0].ct * (r["zgd"][:, 0] - v[:, 2])
    tyre_r = tyres[1].kt * (r["zg"][:, 1] - zr) + tyres[1].ct * (r["zgd"][:, 1] - v[:, 3])
    length = a + b
    static = np.array([[
        (params["ms"] * b / length + params["mus_f"]) * GRAVITY_MPS2,
        (params["ms"] * a / length + params["mus_r"]) * GRAVITY_MPS2,
    ]])  # fmt: skip
    passive = hc.one_design(
        params, time_s, q, acc, np.column_stack([tyre_f, tyre_r]) + static, static,
        front_susp_velocity_mps=(v[:, 0] - a * v[:, 1] - v[:, 2])[None],
        rear_susp_velocity_mps=(v[:, 0] + b * v[:, 1] - v[:, 3])[None],
        front_tire_load_n=(tyre_f + static[0, 0])[None],
        rear_tire_load_n=(tyre_r + static[0, 1])[None],
    )  # fmt: skip
    return _with_corners(passive, r, controls)


def full_car(
    params: Mapping[str, float],
    controls: Sequence[tuple[str, ControlSpec]],
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> Any:
    """One full car with controlled corners (q = [z, theta, phi, z_fl, z_fr, z_rl, z_rr],
    small-angle pitch and roll, anti-roll bars, as the exact linear reference) over
    ``road`` (each side's wheels on their track of a two-track road), the rear tyres a
    + b behind: its responses with each controlled corner's force, command and
    extension rate."""
    from suspga.roads.two_track import track_of
    from suspga.vehicles import full_car as fc

    m, c, k = fc.mck(params)  # the controlled axles' cs are 0 (the loader's rule)
    a, b = params["a"], params["b"]
    tyres, bodies = [], {}
    for i, name in enumerate(fc.CORNER_NAMES):
        axle, side = name.split("_")
        x, y = fc._corner_xy(params, name)
        tyres.append(
            Tyre(3 + i, params[f"kt_{axle[0]}"], params[f"ct_{axle[0]}"],
                 0.0 if axle == "front" else a + b, track_of(road, side))
        )  # fmt: skip
        body = np.zeros(7)
        body[:3] = 1.0, -x, y  # the body point above the wheel: z - x theta + y phi
        bodies[f"{name}_"] = (body, i)
    own = {c.prefix: c.quarter_car for c in fc.CORNERS}
    corners = [ControlledCorner(prefix, spec, *bodies[prefix], own[prefix])
               for prefix, spec in controls]  # fmt: skip
    r = run(m, c, k, tyres, corners, params, road, speed_mps, time_s)
    q, v = r["q"], r["v"]
    body_points = np.array([bodies[f"{n}_"][0] for n in fc.CORNER_NAMES])  # (4, 7)
    extension = q @ body_points.T - q[:, 3:]
    rate = v @ body_points.T - v[:, 3:]
    tyre_force = np.column_stack(
        [t.kt * (r["zg"][:, i] - q[:, 3 + i]) + t.ct * (r["zgd"][:, i] - v[:, 3 + i])
         for i, t in enumerate(tyres)]
    )  # fmt: skip
    static = np.array([[fc._spring_share(params, n) + params[f"mus_{n[0]}"] * GRAVITY_MPS2
                        for n in fc.CORNER_NAMES]])  # fmt: skip
    passive = fc.one_design(
        params, time_s, q, r["acc"], tyre_force + static, static, extension, rate
    )
    return _with_corners(passive, r, controls)


def _with_corners(passive: Any, r: Mapping[str, np.ndarray], controls: Sequence) -> Any:
    """The responses with each controlled corner's force, command and extension rate
    from a :func:`run` (``controls``: (prefix, spec) pairs)."""
    return with_controls(
        passive,
        {p: tuple(r[p + name][None] for name in ("force", "command", "rate")) for p, _ in controls},
    )


def scenario_metrics(scen: Any, design: Mapping[str, float]) -> dict[str, float]:
    """Every metric of one design of a controlled scenario (any controlled kind),
    from the reference (the scenario's road and grid, its first speed)."""
    params = scen.parameters(design)
    time_s = scen.road_input().time_s
    if scen.kind.name in ("half_car", "full_car"):
        car = half_car if scen.kind.name == "half_car" else full_car
        responses = car(params, scen.kind.controls, scen.road, scen.speed_mps, time_s)
    else:
        (_, spec), *_ = scen.kind.controls
        car = seat_car if scen.kind.name == "quarter_car_seat" else quarter_car
        responses = car(params, spec, scen.road, scen.speed_mps, time_s)
    metrics = scen.kind.ride_metrics(responses, [params], body_freq=scen.body_freq)
    return {k: float(v[0]) for k, v in metrics.items()}


SHARES = ("time_at_c_min", "time_at_c_max", "time_at_force_limit")  # fractions of the run
POWERS = ("mean_actuator_power", "mean_dissipated_power")


def metric_errors(got: Mapping[str, float], reference: Mapping[str, float]) -> dict[str, float]:
    """Each metric's error against the reference: relative, except a share of time
    (its difference, a fraction of the run) and a corner's two powers (their
    difference over the power flow through that corner, their sum: what an actuator
    delivers is the positive part of F v_rel, often a sliver of the flow)."""
    errors = {}
    for name, ref in reference.items():
        diff = abs(got[name] - ref)
        power = next((p for p in POWERS if name.endswith(p)), None)
        if any(name.endswith(share) for share in SHARES):
            errors[name] = diff
        elif power is not None:
            prefix = name[: -len(power)]
            flow = sum(reference[prefix + p] for p in POWERS)
            errors[name] = diff / max(flow, 1e-12)
        else:
            errors[name] = diff / max(abs(ref), 1e-12)
    return errors
