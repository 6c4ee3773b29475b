"""An independent reference for a controlled quarter car: the equations of motion
written out by hand and solved exactly (the matrix exponential, ``scipy.linalg.expm``)
between the instants where anything changes: a controller sample, a command taking
effect (the law is applied at each sample, its command held until the next one) and a
sample of the road profile. Between those instants the plant is linear with a constant
command and the road rises at a constant rate, so the solution is exact: no step
straddles a switch. (The road must be a sampled profile: linear between its samples.)

It shares with the MuJoCo path only the control laws (``suspga.control.laws``, the
definitions being checked) and the road's own ``elevation``, evaluated in continuous
time. With x_s, x_w the body and wheel heights from static equilibrium, v their rates,
F the controlled force along the extension, zg the road::

    ms x_s'' = -ks (x_s - x_w) + F
    mus x_w'' = ks (x_s - x_w) - F + kt (zg - x_w) + ct (zg' - x_w')
    F = -c v_rel                   (semi-active, c the held command)
    F = a,  a' = (u - a) / tau     (active with a lag, u the held command; F = u without)
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.linalg import expm

from suspga.control import ACTIVE, ControlSpec, Sensed, command, initial_command, law_values
from suspga.reference.nonlinear import _elevation, road_kinks_s
from suspga.vehicles.base import GRAVITY_MPS2
from suspga.vehicles.quarter_car import QuarterCarResponses


def quarter_car(
    params: Mapping[str, float],
    spec: ControlSpec,
    road: Any,
    speed_mps: float,
    time_s: np.ndarray,
) -> QuarterCarResponses:
    """One controlled quarter car over ``road`` from static equilibrium.

    Args:
        params: the design's parameters (``ks, kt, ct, ms, mus`` and the law's).
        spec: its controller.
        road: a road with ``elevation(x) -> (zg, slope)``.
        speed_mps: speed, m/s.
        time_s: (nstep,) output times from 0, the simulation's grid (the controller
            samples on it).

    Returns:
        Responses at ``time_s``: tyre and controlled forces at each time, with the
        command in force from it on; the body's acceleration over each step, (v_{k+1}
        - v_k) / dt, as the simulator measures it (a held command makes it jump at the
        samples, where an instantaneous value would depend on the side it is read).
    """
    out_time = np.asarray(time_s)
    time_s = np.append(out_time, 2 * out_time[-1] - out_time[-2])  # one step beyond
    ks, kt, ct, ms, mus = (params[k] for k in ("ks", "kt", "ct", "ms", "mus"))
    law = spec.law
    values, why = law_values(law, [params])
    if why[0] is not None:
        raise ValueError(why[0])
    active = law in ACTIVE
    bandwidth = params.get("bandwidth_hz", 0.0) if active else 0.0
    tau = 1.0 / (2 * np.pi * bandwidth) if bandwidth > 0 else 0.0
    dt = float(time_s[1] - time_s[0])
    every = max(1, round(1.0 / (spec.rate_hz * dt)))
    delay = round(spec.delay_s / dt)
    z0 = road.elevation(np.zeros(1))[0][0]

    def road_at(t: float) -> tuple[float, float]:
        z, slope = _elevation(road, speed_mps * t)
        return z - z0, slope * speed_mps

    def controlled_force(y: np.ndarray, held: float) -> float:
        if not active:
            return -held * (y[1] - y[3])
        return y[4] if tau else held

    nx = 5 if tau else 4

    def system(held: float) -> np.ndarray:
        """M of w' = M w over a stretch with the command held: w = [x_s, v_s, x_w, v_w,
        (a), zg, s, 1], the road zg rising at the constant rate s (a profile is linear
        between its samples)."""
        m = np.zeros((nx + 3, nx + 3))
        izg, islope, ione = nx, nx + 1, nx + 2
        c = 0.0 if active else held
        m[0, 1] = m[2, 3] = 1.0
        m[1, [0, 1, 2, 3]] = [-ks / ms, -c / ms, ks / ms, c / ms]
        m[3, [0, 1, 2, 3]] = [ks / mus, c / mus, -(ks + kt) / mus, -(c + ct) / mus]
        m[3, izg], m[3, islope] = kt / mus, ct / mus
        m[izg, islope] = 1.0
        if active and tau:
            m[1, 4], m[3, 4] = 1.0 / ms, -1.0 / mus
            m[4, 4], m[4, ione] = -1.0 / tau, held / tau
        elif active:
            m[1, ione], m[3, ione] = held / ms, -held / mus
        return m

    n = len(time_s)
    end = float(time_s[-1])
    # the instants a command takes effect (grid indices), and the road's kinks
    samples = range(0, n, every)
    changes = sorted({min(k + delay, n - 1) for k in samples})
    instants = {*changes, *samples}
    breaks = sorted({0.0, end, *(time_s[k] for k in instants), *road_kinks_s(road, speed_mps, end)})
    y = np.zeros(nx)
    out = np.empty((n, len(y)))
    held_at = np.empty(n)
    current = float(initial_command(law, values)[0])
    pending: list[tuple[int, float]] = []
    k = 0  # next output sample
    for t0, t1 in itertools.pairwise(breaks):
        # the controller at the samples in [t0, t1): a sample at t0 reads the state there
        while k < n and time_s[k] <= t0 + 1e-12:
            if k % every == 0:  # what the sensors give: see ``suspga.control.Sensed``
                sensed = Sensed(
                    v_body=np.array([y[1]]),
                    v_wheel=np.array([y[3]]),
                    a_body=np.array([(y[1] - out[k - 1, 1]) / dt if k else 0.0]),
                    travel=np.array([y[0] - y[2]]),
                    tire_deflection=np.array([y[2] - road_at(float(time_s[k]))[0]]),
                    actuator_force=np.array([y[4] if tau else current]),
                )
                cmd = command(law, values, sensed)
                pending.append((k + delay, float(cmd[0])))
            while pending and pending[0][0] <= k:
                current = pending.pop(0)[1]
            out[k], held_at[k] = y, current
            k += 1
        inside = time_s[(time_s > t0 + 1e-12) & (time_s < t1 - 1e-12)]
        zg0, _ = road_at(t0)
        slope = road_at(0.5 * (t0 + t1))[1]  # the profile's slope over the stretch
        m = system(current)
        w0 = np.concatenate([y, [zg0, slope, 1.0]])
        for t in inside:
            out[k], held_at[k] = (expm(m * (t - t0)) @ w0)[:nx], current
            k += 1
        y = (expm(m * (t1 - t0)) @ w0)[:nx]  # at t1
    while k < n:
        out[k], held_at[k] = y, current
        k += 1
    acc = np.diff(out[:, 1]) / dt
    out, held_at, time_s, n = out[:-1], held_at[:-1], out_time, n - 1
    force = np.array([controlled_force(out[i], held_at[i]) for i in range(n)])
    zg = np.array([road_at(float(t)) for t in time_s])
    tyre = kt * (zg[:, 0] - out[:, 2]) + ct * (zg[:, 1] - out[:, 3])
    static = (ms + mus) * GRAVITY_MPS2
    return QuarterCarResponses(
        time_s=np.asarray(time_s),
        timestep_s=dt,
        body_disp_m=out[None, :, 0],
        wheel_disp_m=out[None, :, 2],
        body_accel_mps2=acc[None],
        susp_travel_m=(out[:, 0] - out[:, 2])[None],
        tire_force_n=tyre[None],
        static_tire_force_n=np.array([static]),
        failure=(None,),
        susp_velocity_mps=(out[:, 1] - out[:, 3])[None],
        control_force_n=force[None],
        control_command=held_at[None],
        control_velocity_mps=(out[:, 1] - out[:, 3])[None],
    )


def scenario_metrics(scen: Any, design: Mapping[str, float]) -> dict[str, float]:
    """Every metric of one design of a controlled quarter-car scenario, from the
    reference (the scenario's road and grid, its first speed)."""
    params = scen.parameters(design)
    (_, spec), *_ = scen.kind.controls
    time_s = scen.road_input().time_s
    responses = quarter_car(params, spec, scen.road, scen.speed_mps, time_s)
    metrics = scen.kind.ride_metrics(responses, [params], body_freq=scen.body_freq)
    return {k: float(v[0]) for k, v in metrics.items()}


SHARES = ("time_at_c_min", "time_at_c_max", "time_at_force_limit")  # fractions of the run
POWERS = ("mean_actuator_power", "mean_dissipated_power")


def metric_errors(got: Mapping[str, float], reference: Mapping[str, float]) -> dict[str, float]:
    """Each metric's error against the reference: relative, except a share of time
    (its difference, a fraction of the run) and the two powers (their difference over
    the power flow through the corner, their sum: what an actuator delivers is the
    positive part of F v_rel, often a sliver of the flow)."""
    flow = reference["mean_actuator_power"] + reference["mean_dissipated_power"]
    errors = {}
    for name, ref in reference.items():
        diff = abs(got[name] - ref)
        if name in SHARES:
            errors[name] = diff
        elif name in POWERS:
            errors[name] = diff / max(flow, 1e-12)
        else:
            errors[name] = diff / max(abs(ref), 1e-12)
    return errors
