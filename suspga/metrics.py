"""Ride metrics of a batch of responses, quarter and half car (pure numpy/scipy).

Every metric is an (n,) array in SI units, keyed by its JSON name. The
displacements are from static equilibrium; the body natural frequency comes from
the design parameters, not the simulation.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from scipy import linalg

from suspga import comfort
from suspga.responses import HalfCarResponses, Responses

# JSON name -> unit, in report order
METRICS: dict[str, str] = {
    "max_abs_body_accel": "m/s^2",
    "mean_abs_body_disp": "m",
    "max_abs_susp_travel": "m",
    "rms_susp_travel": "m",
    "body_freq_hz": "Hz",
    "rms_body_accel": "m/s^2",
    "wk_rms_body_accel": "m/s^2",
    "vdv_body": "m/s^1.75",
    "crest_factor": "-",
    "max_abs_body_jerk": "m/s^3",
    "rms_dynamic_tire_load_ratio": "-",
}
BODY_FREQ_METHODS = ("spring", "ride_rate", "modal")


def body_frequency_hz(params: Sequence[Mapping[str, float]], method: str = "spring") -> np.ndarray:
    """Natural frequency of the sprung mass, Hz, per design.

    Args:
        params: per design, at least ``ks``, ``kt``, ``ms``, ``mus``.
        method: ``spring``: sqrt(Ks/Ms)/2pi (the report's numbers fit this);
            ``ride_rate``: sqrt(Ks*kt/(Ks+kt)/Ms)/2pi, springs in series;
            ``modal``: the lower undamped eigenfrequency of the 2-DOF system.

    Returns:
        (n,) frequencies, Hz.
    """
    ks = np.array([p["ks"] for p in params], dtype=float)
    kt = np.array([p["kt"] for p in params], dtype=float)
    ms = np.array([p["ms"] for p in params], dtype=float)
    mus = np.array([p["mus"] for p in params], dtype=float)
    if method == "spring":
        omega2 = ks / ms
    elif method == "ride_rate":
        omega2 = ks * kt / (ks + kt) / ms
    elif method == "modal":
        # det(K - w^2 M) = 0 for M = diag(ms, mus), K = [[ks, -ks], [-ks, ks + kt]]
        b = ks / ms + (ks + kt) / mus
        c = ks * kt / (ms * mus)
        omega2 = (b - np.sqrt(b * b - 4 * c)) / 2
    else:
        raise ValueError(f"unknown body frequency method {method!r}")
    return np.sqrt(omega2) / (2 * np.pi)


def ride_metrics(
    responses: Responses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """All ride metrics of a batch.

    Args:
        responses: the batch's time histories, (n, nstep) each.
        params: per design, the full parameter set (``ks``, ``kt``, ``ms``, ``mus``...).
        body_freq: method for ``body_freq_hz`` (see :func:`body_frequency_hz`).

    Returns:
        JSON name -> (n,) values (see :data:`METRICS`); NaN for failed designs.
    """
    dt = float(responses.time_s[1] - responses.time_s[0])
    acc = responses.body_accel_mps2
    wk_rms, vdv, crest = _comfort(acc, dt)
    out = {
        "max_abs_body_accel": np.max(np.abs(acc), axis=-1),
        "mean_abs_body_disp": np.mean(np.abs(responses.body_disp_m), axis=-1),
        "max_abs_susp_travel": np.max(np.abs(responses.susp_travel_m), axis=-1),
        "rms_susp_travel": _rms(responses.susp_travel_m),
        "body_freq_hz": body_frequency_hz(params, body_freq),
        "rms_body_accel": _rms(acc),
        "wk_rms_body_accel": wk_rms,
        "vdv_body": vdv,
        "crest_factor": crest,
        "max_abs_body_jerk": np.max(np.abs(np.diff(acc, axis=-1)), axis=-1) / dt,
        "rms_dynamic_tire_load_ratio": _rms(
            responses.tire_force_n / responses.static_tire_force_n[:, None]
        ),
    }
    return _blank_failed(out, responses.failure)


def _blank_failed(
    out: dict[str, np.ndarray], failure: Sequence[str | None]
) -> dict[str, np.ndarray]:
    """NaN for the failed designs' simulated metrics (frequencies come from parameters)."""
    failed = np.array([f is not None for f in failure])
    if failed.any():
        for name, values in out.items():
            if not name.endswith("_freq_hz"):
                values[failed] = np.nan
    return out


def _comfort(acc: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ISO 2631-1 Wk-weighted r.m.s. (m/s^2), VDV (m/s^1.75) and crest factor (-) of
    (n, nstep) vertical accelerations sampled every ``dt`` s; each (n,)."""
    weighted = comfort.wk_filter(acc, 1.0 / dt)
    weighted_sq = weighted * weighted  # a_w**4 as a square of squares: pow() is slow
    wk_rms = np.sqrt(np.mean(weighted_sq, axis=-1))
    vdv = np.sqrt(np.sqrt(np.sum(weighted_sq * weighted_sq, axis=-1) * dt))
    crest = np.max(np.abs(weighted), axis=-1) / np.where(wk_rms > 0, wk_rms, np.nan)
    return wk_rms, vdv, crest


def _rms(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(x * x, axis=-1))


def _max_abs(x: np.ndarray) -> np.ndarray:
    return np.max(np.abs(x), axis=-1)


HALF_CAR_METRICS: dict[str, str] = {
    "max_abs_heave_accel": "m/s^2",
    "rms_heave_accel": "m/s^2",
    "mean_abs_heave_disp": "m",
    "max_abs_pitch_accel": "rad/s^2",
    "rms_pitch_accel": "rad/s^2",
    "max_abs_pitch": "rad",
    "max_abs_seat_accel": "m/s^2",
    "rms_seat_accel": "m/s^2",
    "wk_rms_seat_accel": "m/s^2",
    "vdv_seat": "m/s^1.75",
    "max_abs_front_travel": "m",
    "max_abs_rear_travel": "m",
    "rms_front_travel": "m",
    "rms_rear_travel": "m",
    "rms_front_dynamic_tire_load_ratio": "-",
    "rms_rear_dynamic_tire_load_ratio": "-",
    "body_freq_hz": "Hz",
    "pitch_freq_hz": "Hz",
}


def body_modes_hz(
    params: Sequence[Mapping[str, float]], method: str = "spring"
) -> tuple[np.ndarray, np.ndarray]:
    """Bounce and pitch natural frequencies of a half car's body, Hz, per design.

    The body (mass ``ms``, pitch inertia ``iy``) on its front and rear springs at
    ``a`` ahead of and ``b`` behind the CG has two coupled modes; the pitch mode is
    the one whose node (the point that stays still) lies nearer the CG.

    Args:
        params: per design, ``ms, iy, a, b, ks_f, ks_r`` (and ``kt_f, kt_r, mus_f, mus_r``).
        method: ``spring``: the suspension springs alone; ``ride_rate``: springs in
            series with the tyres; ``modal``: the two body-dominated modes of the
            undamped 4-DOF half car (wheels free).

    Returns:
        (bounce (n,), pitch (n,)) frequencies, Hz.
    """
    bounce, pitch = [], []
    for p in params:
        if method == "modal":
            m, _, k = half_car_mck(p)
            omega2, shapes = linalg.eigh(k, m)
            omega2, shapes = omega2[:2], shapes[:2, :2]  # the body modes are the two lowest
        elif method in ("spring", "ride_rate"):
            kf, kr = p["ks_f"], p["ks_r"]
            if method == "ride_rate":
                kf, kr = kf * p["kt_f"] / (kf + p["kt_f"]), kr * p["kt_r"] / (kr + p["kt_r"])
            a, b = p["a"], p["b"]
            k = np.array([[kf + kr, -kf * a + kr * b], [-kf * a + kr * b, kf * a * a + kr * b * b]])
            omega2, shapes = linalg.eigh(k, np.diag([p["ms"], p["iy"]]))
        else:
            raise ValueError(f"unknown body frequency method {method!r}")
        # node of mode (z, theta): z - x*theta = 0 at x = z/theta
        node = np.abs(shapes[0]) / np.maximum(np.abs(shapes[1]), 1e-300)
        i_pitch = int(np.argmin(node))
        bounce.append(np.sqrt(omega2[1 - i_pitch]) / (2 * np.pi))
        pitch.append(np.sqrt(omega2[i_pitch]) / (2 * np.pi))
    return np.array(bounce), np.array(pitch)


def half_car_mck(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices (4, 4) of the linear half car.

    Coordinates q = [z, theta, zf, zr]: CG heave (m), pitch (rad, nose down), front
    and rear wheel heights (m). The body point above an axle at x moves z - x*theta.
    """
    a, b = p["a"], p["b"]
    m = np.diag([p["ms"], p["iy"], p["mus_f"], p["mus_r"]])
    c = np.zeros((4, 4))
    k = np.zeros((4, 4))
    for d, ks, cs, kt, ct, wheel in (
        (np.array([-1.0, a, 1.0, 0.0]), p["ks_f"], p["cs_f"], p["kt_f"], p["ct_f"], 2),
        (np.array([-1.0, -b, 0.0, 1.0]), p["ks_r"], p["cs_r"], p["kt_r"], p["ct_r"], 3),
    ):
        # suspension: relative displacement d.q = wheel - body point; tyre: wheel - road
        k += ks * np.outer(d, d)
        c += cs * np.outer(d, d)
        k[wheel, wheel] += kt
        c[wheel, wheel] += ct
    return m, c, k


def half_car_metrics(
    responses: HalfCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """All half-car ride metrics of a batch.

    Args:
        responses: the batch's time histories, (n, nstep) each.
        params: per design, the full parameter set (see ``vehicle.HALF_CAR_PARAMETERS``).
        body_freq: method for ``body_freq_hz`` and ``pitch_freq_hz`` (see :func:`body_modes_hz`).

    Returns:
        JSON name -> (n,) values (see :data:`HALF_CAR_METRICS`); NaN for failed designs.
    """
    dt = float(responses.time_s[1] - responses.time_s[0])
    seat = responses.seat_accel_mps2
    wk_rms, vdv, _ = _comfort(seat, dt)
    static = responses.static_tire_force_n
    bounce, pitch = body_modes_hz(params, body_freq)
    out = {
        "max_abs_heave_accel": _max_abs(responses.heave_accel_mps2),
        "rms_heave_accel": _rms(responses.heave_accel_mps2),
        "mean_abs_heave_disp": np.mean(np.abs(responses.heave_m), axis=-1),
        "max_abs_pitch_accel": _max_abs(responses.pitch_accel_radps2),
        "rms_pitch_accel": _rms(responses.pitch_accel_radps2),
        "max_abs_pitch": _max_abs(responses.pitch_rad),
        "max_abs_seat_accel": _max_abs(seat),
        "rms_seat_accel": _rms(seat),
        "wk_rms_seat_accel": wk_rms,
        "vdv_seat": vdv,
        "max_abs_front_travel": _max_abs(responses.front_travel_m),
        "max_abs_rear_travel": _max_abs(responses.rear_travel_m),
        "rms_front_travel": _rms(responses.front_travel_m),
        "rms_rear_travel": _rms(responses.rear_travel_m),
        "rms_front_dynamic_tire_load_ratio": _rms(responses.front_tire_force_n / static[:, :1]),
        "rms_rear_dynamic_tire_load_ratio": _rms(responses.rear_tire_force_n / static[:, 1:]),
        "body_freq_hz": bounce,
        "pitch_freq_hz": pitch,
    }
    return _blank_failed(out, responses.failure)
