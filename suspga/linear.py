"""Exact solutions of the linear quarter and half cars, independent of MuJoCo.

State x = [z1, z1', z2, z2'] from static equilibrium, input u = [zg, zg']::

    ms z1'' = -ks (z1 - z2) - cs (z1' - z2')
    mus z2'' = ks (z1 - z2) + cs (z1' - z2') - kt (z2 - zg) - ct (z2' - zg')

solved by ``scipy.signal.lsim`` (matrix exponential, input linearly interpolated
between samples: exact for a piecewise-linear input). Used by the tests to prove
the MuJoCo numbers, and available to users as a cross-check.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from scipy import signal

from suspga.metrics import half_car_mck
from suspga.responses import HalfCarResponses, Responses
from suspga.roads import RoadInput

GRAVITY_MPS2 = 9.81


def quarter_car_matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State-space matrices (A (4, 4), B (4, 2)) for parameters ``ks, cs, kt, ct, ms, mus``."""
    ks, cs, kt, ct, ms, mus = (p[k] for k in ("ks", "cs", "kt", "ct", "ms", "mus"))
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-ks / ms, -cs / ms, ks / ms, cs / ms],
            [0.0, 0.0, 0.0, 1.0],
            [ks / mus, cs / mus, -(ks + kt) / mus, -(cs + ct) / mus],
        ]
    )
    b = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [kt / mus, ct / mus]])
    return a, b


def linear_responses(
    params: list[Mapping[str, float]], road: RoadInput, *, gravity_mps2: float = GRAVITY_MPS2
) -> Responses:
    """Exact responses of linear quarter cars over a road, from static equilibrium.

    Args:
        params: per design, ``ks, cs, kt, ct, ms, mus`` in SI units.
        road: the road input on the time grid.
        gravity_mps2: for the static tyre load, m/s^2.

    Returns:
        Responses sampled at ``road.time_s``, shaped like MuJoCo's.
    """
    t = road.time_s
    u = np.column_stack([road.elevation_m, road.velocity_mps])
    rows = []
    for p in params:
        a, b = quarter_car_matrices(p)
        _, _, x = signal.lsim((a, b, np.eye(4), np.zeros((4, 2))), u, t)
        xdot = x @ a.T + u @ b.T
        tire = p["kt"] * (u[:, 0] - x[:, 2]) + p["ct"] * (u[:, 1] - x[:, 3])
        rows.append((x[:, 0], x[:, 2], xdot[:, 1], x[:, 0] - x[:, 2], tire))
    z1, z2, acc, travel, tire = (np.array(col) for col in zip(*rows, strict=True))
    return Responses(
        time_s=t,
        body_disp_m=z1,
        wheel_disp_m=z2,
        body_accel_mps2=acc,
        susp_travel_m=travel,
        tire_force_n=tire,
        static_tire_force_n=np.array([(p["ms"] + p["mus"]) * gravity_mps2 for p in params]),
        failure=(None,) * len(params),
    )


def half_car_matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State-space matrices (A (8, 8), B (8, 4)) of the linear half car.

    State x = [q, q'] with q = [z, theta, zf, zr] (see ``metrics.half_car_mck``);
    input u = [zg_f, zg_f', zg_r, zg_r'], the road under the front and rear tyres.
    """
    m, c, k = half_car_mck(p)
    m_inv = np.diag(1.0 / np.diag(m))
    g = np.zeros((4, 4))  # road input -> generalised force on the wheels
    g[2, 0], g[2, 1], g[3, 2], g[3, 3] = p["kt_f"], p["ct_f"], p["kt_r"], p["ct_r"]
    a = np.block([[np.zeros((4, 4)), np.eye(4)], [-m_inv @ k, -m_inv @ c]])
    b = np.vstack([np.zeros((4, 4)), m_inv @ g])
    return a, b


def linear_half_car_responses(
    params: list[Mapping[str, float]],
    road_behind: Callable[[float], RoadInput],
    *,
    gravity_mps2: float = GRAVITY_MPS2,
) -> HalfCarResponses:
    """Exact responses of linear half cars, from static equilibrium.

    Args:
        params: per design, the half car's parameters (``vehicle.HALF_CAR_PARAMETERS``).
        road_behind: distance behind the front wheel (m) -> that wheel's road input
            (``Scenario.road_input``); the rear wheel runs a + b behind.
        gravity_mps2: for the static tyre loads, m/s^2.

    Returns:
        Responses sampled at the road's time grid, shaped like MuJoCo's.
    """
    front = road_behind(0.0)
    t = front.time_s
    rows = []
    for p in params:
        rear = road_behind(p["a"] + p["b"])
        u = np.column_stack(
            [front.elevation_m, front.velocity_mps, rear.elevation_m, rear.velocity_mps]
        )
        a_mat, b_mat = half_car_matrices(p)
        _, _, x = signal.lsim((a_mat, b_mat, np.eye(8), np.zeros((8, 4))), u, t)
        xdot = x @ a_mat.T + u @ b_mat.T
        z, theta, zf, zr = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
        zdd, thdd = xdot[:, 4], xdot[:, 5]
        a, b = p["a"], p["b"]
        rows.append(
            (
                z,
                theta,
                zdd,
                thdd,
                zdd - p["xs"] * thdd,
                zf,
                zr,
                (z - a * theta) - zf,
                (z + b * theta) - zr,
                p["kt_f"] * (u[:, 0] - zf) + p["ct_f"] * (u[:, 1] - x[:, 6]),
                p["kt_r"] * (u[:, 2] - zr) + p["ct_r"] * (u[:, 3] - x[:, 7]),
            )
        )
    cols = [np.array(col) for col in zip(*rows, strict=True)]
    static = []
    for p in params:  # the body's weight splits b : a between the axles
        length = p["a"] + p["b"]
        front_load = (p["ms"] * p["b"] / length + p["mus_f"]) * gravity_mps2
        rear_load = (p["ms"] * p["a"] / length + p["mus_r"]) * gravity_mps2
        static.append((front_load, rear_load))
    return HalfCarResponses(
        t, *cols, static_tire_force_n=np.array(static), failure=(None,) * len(params)
    )
