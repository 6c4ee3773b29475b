"""The half car: body heave and pitch over a front and a rear wheel (pitch plane).

MJCF: ``mjcf/half_car/`` (``chassis`` with joints ``heave`` and ``pitch``, wheels on
``front_suspension``/``rear_suspension``, tyres ``tire_front``/``tire_rear``). Pitch is
positive nose down; a body point x ahead of the CG moves z - x*theta; travel is the
suspension's compression. The rear wheel runs the front's road a + b behind.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from suspga.ride import statistics as st
from suspga.vehicles.base import (
    GRAVITY_MPS2,
    WHEEL_RADIUS_M,
    BatchRows,
    Box,
    Kind,
    Model,
    Parameter,
    Plot,
    Readout,
    Rig,
    Signal,
    Spring,
    Tyre,
    actuator_bias,
    body_inertia,
    body_mass,
    body_pos,
    joint_damping,
    joint_stiffness,
    linear_run,
    registry,
    second_order_state_space,
    site_pos,
)
from suspga.vehicles.components import Corner, preload_springs, sensor_fields


def _axle(axle: str) -> tuple[Parameter, ...]:
    """One axle: suspension, tyre and unsprung mass (names end _f / _r)."""
    s, joint, tire = axle[0], f"{axle}_suspension", f"tire_{axle}"
    return (
        Parameter(
            f"ks_{s}", f"{axle}_suspension_stiffness", "N/m", f"{axle} suspension stiffness",
            joint_stiffness(joint),
        ),
        Parameter(
            f"cs_{s}", f"{axle}_suspension_damping", "N.s/m", f"{axle} suspension damping",
            joint_damping(joint),
        ),
        Parameter(
            f"kt_{s}", f"{axle}_tire_stiffness", "N/m", f"{axle} tyre stiffness",
            actuator_bias(tire, 1), -1.0,
        ),
        Parameter(
            f"ct_{s}", f"{axle}_tire_damping", "N.s/m", f"{axle} tyre damping",
            actuator_bias(tire, 2), -1.0,
        ),
        Parameter(
            f"mus_{s}", f"{axle}_unsprung_mass", "kg", f"{axle} unsprung mass",
            body_mass(f"{axle}_unsprung"), structural=True,
        ),
    )  # fmt: skip


PARAMETERS = registry(
    Parameter(
        "ms", "sprung_mass", "kg", "sprung (body) mass", body_mass("chassis"), structural=True
    ),
    Parameter(
        "iy", "pitch_inertia", "kg.m^2", "body pitch inertia about the CG",
        body_inertia("chassis", 1), structural=True,
    ),
    Parameter(
        "a", "cg_to_front", "m", "CG to front axle", body_pos("front_unsprung", 0), structural=True
    ),
    Parameter(
        "b", "cg_to_rear", "m", "CG to rear axle", body_pos("rear_unsprung", 0), -1.0,
        structural=True,
    ),
    Parameter(
        "xs", "seat_position", "m", "seat point ahead of the CG (behind: negative)",
        site_pos("seat", 0), signed=True,
    ),
    *_axle("front"),
    *_axle("rear"),
)  # fmt: skip

METRICS: dict[str, str] = {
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
BODY_FREQ_METHODS = ("spring", "ride_rate", "modal")


@dataclass(frozen=True)
class HalfCarResponses(BatchRows):
    """Half-car responses, (n, nstep) each, from static equilibrium.

    Attributes:
        time_s: (nstep,) sample times, s.
        timestep_s: dt, s.
        heave_m: CG displacement z, m.
        pitch_rad: pitch angle theta, rad.
        heave_accel_mps2: CG vertical acceleration, m/s^2.
        pitch_accel_radps2: pitch acceleration, rad/s^2.
        seat_accel_mps2: vertical acceleration at the seat point, m/s^2.
        front_wheel_disp_m, rear_wheel_disp_m: wheel (contact point) displacements, m.
        front_travel_m, rear_travel_m: suspension travel, m: the extension (the body
            point above the axle minus the wheel), as the exact reference has it.
        front_tire_force_n, rear_tire_force_n: tyre force change from the static load, N.
        static_tire_force_n: (n, 2) static front and rear tyre loads, N.
        failure: per design, ``None`` or why its rollout is not usable.
        front_susp_velocity_mps, rear_susp_velocity_mps: extension rates, m/s, and
        front_tire_load_n, rear_tire_load_n: total tyre forces, N, when the model
            records them (nonlinear components at that axle), else None;
        front_damper_force_n, rear_damper_force_n: a nonlinear damper's force, N
            (+ = resisting extension), else None;
        front_spring_force_n, ..._stop_force_n: a nonlinear axle's spring and stop
            forces on the body, N (``Kind.derive``), else None.
    """

    time_s: np.ndarray
    timestep_s: float
    heave_m: np.ndarray
    pitch_rad: np.ndarray
    heave_accel_mps2: np.ndarray
    pitch_accel_radps2: np.ndarray
    seat_accel_mps2: np.ndarray
    front_wheel_disp_m: np.ndarray
    rear_wheel_disp_m: np.ndarray
    front_travel_m: np.ndarray
    rear_travel_m: np.ndarray
    front_tire_force_n: np.ndarray
    rear_tire_force_n: np.ndarray
    static_tire_force_n: np.ndarray
    failure: tuple[str | None, ...]
    front_susp_velocity_mps: np.ndarray | None = None
    rear_susp_velocity_mps: np.ndarray | None = None
    front_tire_load_n: np.ndarray | None = None
    rear_tire_load_n: np.ndarray | None = None
    front_damper_force_n: np.ndarray | None = None
    rear_damper_force_n: np.ndarray | None = None
    front_spring_force_n: np.ndarray | None = None
    rear_spring_force_n: np.ndarray | None = None
    front_stop_force_n: np.ndarray | None = None
    rear_stop_force_n: np.ndarray | None = None


def one_design(
    params: Mapping[str, float],
    time_s: np.ndarray,
    q: np.ndarray,
    acc: np.ndarray,
    tyre_load: np.ndarray,
    static: np.ndarray,
    **extra: np.ndarray,
) -> HalfCarResponses:
    """One design's responses from a reference's coordinates (nstep, 4: z, theta, zf,
    zr), heave and pitch accelerations (nstep, 2), total tyre loads (nstep, 2, N) and
    static loads (1, 2, N); ``extra``: further fields, (1, nstep) each."""
    z, th, zf, zr = q.T
    a, b = params["a"], params["b"]
    return HalfCarResponses(
        time_s=np.asarray(time_s),
        timestep_s=float(time_s[1] - time_s[0]),
        heave_m=z[None],
        pitch_rad=th[None],
        heave_accel_mps2=acc[None, :, 0],
        pitch_accel_radps2=acc[None, :, 1],
        seat_accel_mps2=(acc[:, 0] - params["xs"] * acc[:, 1])[None],
        front_wheel_disp_m=zf[None],
        rear_wheel_disp_m=zr[None],
        front_travel_m=(z - a * th - zf)[None],
        rear_travel_m=(z + b * th - zr)[None],
        front_tire_force_n=(tyre_load[:, 0] - static[0, 0])[None],
        rear_tire_force_n=(tyre_load[:, 1] - static[0, 1])[None],
        static_tire_force_n=static,
        failure=(None,),
        **extra,
    )


def body_fields(r: Readout) -> dict[str, np.ndarray]:
    """The body's responses from the chassis's sensors (``cg_pos``, ``cg_vel``,
    ``pitch_angle``, ``pitch_rate``, ``seat_vel``): heave, pitch, their accelerations
    and the seat's, (n, nstep) each, with the sample times."""
    return {
        "time_s": r.time_s,
        "timestep_s": r.timestep_s,
        "heave_m": r.change("cg_pos", 2),
        "pitch_rad": r.change("pitch_angle"),
        "heave_accel_mps2": r.rate("cg_vel", 2),
        "pitch_accel_radps2": r.rate("pitch_rate", 1),
        "seat_accel_mps2": r.rate("seat_vel", 2),
    }


def extract(r: Readout) -> HalfCarResponses:
    """Responses from the MJCF's sensors."""
    static = r.static_force_n
    return HalfCarResponses(
        **body_fields(r),
        front_wheel_disp_m=r.change("front_wheel_pos", 2),
        rear_wheel_disp_m=r.change("rear_wheel_pos", 2),
        # the joint coordinate is the wheel relative to the body: travel is minus it
        front_travel_m=-r.change("front_travel"),
        rear_travel_m=-r.change("rear_travel"),
        front_tire_force_n=r.value("tire_front_force") - static[:, :1],
        rear_tire_force_n=r.value("tire_rear_force") - static[:, 1:],
        static_tire_force_n=static,
        failure=r.failure,
        **sensor_fields(r, CORNERS),
    )


def _corner(axle: str, index: int) -> Corner:
    """An axle's corner: the wheel nested in the body (joint coordinate = compression),
    its spring preloaded to rest at 0 (:func:`level_ride_height`)."""
    suffix = axle[0]

    def static_load(p: Mapping[str, float]) -> float:
        share = p["b"] if axle == "front" else p["a"]
        return p["ms"] * GRAVITY_MPS2 * share / (p["a"] + p["b"])

    def responses(r: HalfCarResponses) -> tuple[np.ndarray, ...]:
        column = 0 if axle == "front" else 1
        return (
            getattr(r, f"{axle}_travel_m"),
            getattr(r, f"{axle}_susp_velocity_mps"),
            getattr(r, f"{axle}_tire_load_n"),
            r.static_tire_force_n[:, column],
        )

    return Corner(
        f"{axle}_",
        f"{axle}_suspension",
        f"tire_{axle}",
        f"ks_{suffix}",
        f"cs_{suffix}",
        static_load,
        responses,
        (
            f"{axle}_susp_velocity_mps",
            f"{axle}_tire_load_n",
            f"{axle}_damper_force_n",
            f"{axle}_spring_force_n",
            f"{axle}_stop_force_n",
        ),
        index=index,
        sign=-1.0,
        preloaded=True,
        kt=f"kt_{suffix}",
        ct=f"ct_{suffix}",
        mus=f"mus_{suffix}",
    )


CORNERS = (_corner("front", 0), _corner("rear", 1))


def mck(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices (4, 4) of the linear half car.

    Coordinates q = [z, theta, zf, zr]: CG heave (m), pitch (rad, nose down), front
    and rear wheel heights (m).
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


def body_modes_hz(
    params: Sequence[Mapping[str, float]], method: str = "spring"
) -> tuple[np.ndarray, np.ndarray]:
    """Bounce and pitch natural frequencies of the body, Hz, per design.

    The body (mass ``ms``, pitch inertia ``iy``) on its springs at ``a`` ahead of and
    ``b`` behind the CG has two coupled modes; the pitch mode is the one whose node
    (the point that stays still) lies nearer the CG.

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
            m, _, k = mck(p)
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


def ride_metrics(
    responses: HalfCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """All half-car metrics of a batch (see :data:`METRICS`), (n,) each; NaN for failed
    designs. ``body_freq`` picks the method of :func:`body_modes_hz`."""
    r = responses
    wk_rms, vdv, _ = st.vertical_comfort(r.seat_accel_mps2, r.timestep_s)
    static = r.static_tire_force_n
    bounce, pitch = body_modes_hz(params, body_freq)
    out = {
        "max_abs_heave_accel": st.max_abs(r.heave_accel_mps2),
        "rms_heave_accel": st.rms(r.heave_accel_mps2),
        "mean_abs_heave_disp": st.mean_abs(r.heave_m),
        "max_abs_pitch_accel": st.max_abs(r.pitch_accel_radps2),
        "rms_pitch_accel": st.rms(r.pitch_accel_radps2),
        "max_abs_pitch": st.max_abs(r.pitch_rad),
        "max_abs_seat_accel": st.max_abs(r.seat_accel_mps2),
        "rms_seat_accel": st.rms(r.seat_accel_mps2),
        "wk_rms_seat_accel": wk_rms,
        "vdv_seat": vdv,
        "max_abs_front_travel": st.max_abs(r.front_travel_m),
        "max_abs_rear_travel": st.max_abs(r.rear_travel_m),
        "rms_front_travel": st.rms(r.front_travel_m),
        "rms_rear_travel": st.rms(r.rear_travel_m),
        "rms_front_dynamic_tire_load_ratio": st.rms(r.front_tire_force_n / static[:, :1]),
        "rms_rear_dynamic_tire_load_ratio": st.rms(r.rear_tire_force_n / static[:, 1:]),
        "body_freq_hz": bounce,
        "pitch_freq_hz": pitch,
    }
    return st.blank_failed(out, r.failure)


def matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (8, 8), B (8, 4)): x = [q, q'] with q = [z, theta, zf, zr] (see
    :func:`mck`), u = [zg_f, zg_f', zg_r, zg_r'], the road under the two tyres."""
    m, c, k = mck(p)
    input_k = np.zeros((4, 2))
    input_c = np.zeros((4, 2))
    input_k[2, 0], input_c[2, 0], input_k[3, 1], input_c[3, 1] = (
        p["kt_f"], p["ct_f"], p["kt_r"], p["ct_r"]
    )  # fmt: skip
    return second_order_state_space(m, c, k, input_k, input_c)


def exact(
    params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> HalfCarResponses:
    """Exact responses of linear half cars, from static equilibrium.

    Args:
        params: per design, the half car's parameters (:data:`PARAMETERS`).
        road_behind: distance behind the front wheel (m) -> that wheel's road input;
            the rear wheel runs a + b behind.
    """
    front = road_behind(0.0)
    t = front.time_s
    rows = []
    for p in params:
        rear = road_behind(p["a"] + p["b"])
        u = np.column_stack(
            [front.elevation_m, front.velocity_mps, rear.elevation_m, rear.velocity_mps]
        )
        x, xdot = linear_run(*matrices(p), u, t)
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
        front_load = (p["ms"] * p["b"] / length + p["mus_f"]) * GRAVITY_MPS2
        rear_load = (p["ms"] * p["a"] / length + p["mus_r"]) * GRAVITY_MPS2
        static.append((front_load, rear_load))
    names = (
        "heave_m", "pitch_rad", "heave_accel_mps2", "pitch_accel_radps2", "seat_accel_mps2",
        "front_wheel_disp_m", "rear_wheel_disp_m", "front_travel_m", "rear_travel_m",
        "front_tire_force_n", "rear_tire_force_n",
    )  # fmt: skip
    return HalfCarResponses(
        time_s=t,
        timestep_s=front.timestep_s,
        **dict(zip(names, cols, strict=True)),
        static_tire_force_n=np.array(static),
        failure=(None,) * len(params),
    )


def level_ride_height(model: Model, prefix: str = "") -> None:
    """Preloads the suspension springs so that the car rests at its design ride
    height: suspension joints at zero, wheels level with the CG, body level.

    Each spring carries its axle's share of the body's weight (front ms*g*b/(a+b),
    rear ms*g*a/(a+b)); its reference length (``qpos_spring``) is set so that it does
    at zero deflection. Without the preload a soft spring lets the body sink until the
    wheels stand well above the CG, and their weight then adds a pendulum stiffness
    and inertia to the pitch that the textbook pitch-plane model does not have.
    """
    values = {name: PARAMETERS[name].read(model, prefix) for name in ("ms", "a", "b")}
    preload_springs(model, prefix, CORNERS, values)


SIGNALS = (
    Signal("heave", "heave_m", "m", "heave z"),
    Signal("pitch", "pitch_rad", "rad", "pitch (nose down)"),
    Signal("heave_acc", "heave_accel_mps2", "m/s^2", "CG acceleration"),
    Signal("pitch_acc", "pitch_accel_radps2", "rad/s^2", "pitch acceleration"),
    Signal("seat_acc", "seat_accel_mps2", "m/s^2", "seat acceleration"),
    Signal("front_travel", "front_travel_m", "m", "front travel"),
    Signal("rear_travel", "rear_travel_m", "m", "rear travel"),
    Signal("front_tire_force", "front_tire_force_n", "N", "front tyre force change"),
    Signal("rear_tire_force", "rear_tire_force_n", "N", "rear tyre force change"),
)
PLOTS = (
    Plot("heave", "Heave of the CG (m)", ("heave",), road=True),
    Plot("pitch", "Pitch, nose down (rad)", ("pitch",)),
    Plot("acceleration", "Seat and CG vertical acceleration (m/s^2)", ("seat_acc", "heave_acc")),
    Plot(
        "travel", "Suspension travel, front and rear (m)", ("front_travel", "rear_travel"),
        group="Axles",
    ),
    Plot(
        "tire_force", "Tyre force change, front and rear (N)",
        ("front_tire_force", "rear_tire_force"), group="Axles",
    ),
)  # fmt: skip

BODY_HEIGHT_M = 0.35
BODY_BOTTOM_M = 0.65  # the body's underside above the CG, as drawn: clear of the wheels


def rig(
    responses: HalfCarResponses, index: int, params: Mapping[str, float], x_m: np.ndarray
) -> Rig:
    """The replay: the body heaving and pitching over its two wheels (front at x)."""
    a, b = float(params["a"]), float(params["b"])
    pitch = responses.pitch_rad[index]
    body_z = WHEEL_RADIUS_M + responses.heave_m[index]  # the CG level with the wheels
    wheels, springs = [], []
    for name, offset, disp, arm in (
        ("front_wheel", 0.0, responses.front_wheel_disp_m, a),
        ("rear_wheel", -(a + b), responses.rear_wheel_disp_m, -b),
    ):
        z_wheel = WHEEL_RADIUS_M + disp[index]
        wheels.append((name, x_m + offset, z_wheel))
        # the spring's top: the body's underside above the axle (pitch > 0: nose down)
        top = body_z + BODY_BOTTOM_M * np.cos(pitch) - arm * np.sin(pitch)
        springs.append(Spring(x_m + offset, z_wheel + WHEEL_RADIUS_M, top))  # above the wheel
    body = Box("body", (a + b + 1.4, 0.8, BODY_HEIGHT_M), BODY_BOTTOM_M, x_m - a, body_z, pitch)
    return Rig(boxes=(body,), wheels=tuple(wheels), springs=tuple(springs))


KIND = Kind(
    name="half_car",
    description="pitch-plane half car: body heave and pitch over front and rear wheels",
    parameters=PARAMETERS,
    # a mid-size passenger car in the pitch plane (both wheels of an axle lumped)
    defaults={
        "ms": 1200.0,
        "iy": 1800.0,
        "a": 1.2,
        "b": 1.5,
        "xs": 0.0,
        "mus_f": 80.0,
        "mus_r": 70.0,
        "kt_f": 400000.0,
        "kt_r": 400000.0,
        "ct_f": 200.0,
        "ct_r": 200.0,
    },
    required=("ks_f", "cs_f", "ks_r", "cs_r"),
    tyres=(
        Tyre("tire_front", "kt_f", "ct_f"),
        Tyre("tire_rear", "kt_r", "ct_r", lambda p: p["a"] + p["b"]),
    ),
    elements={
        "joint": ("heave", "pitch", "front_suspension", "rear_suspension"),
        "actuator": ("tire_front", "tire_rear"),
        "body": ("chassis", "front_unsprung", "rear_unsprung"),
        "site": ("cg", "seat", "front_contact", "rear_contact", "road"),
    },
    sensors=(
        "cg_pos",
        "cg_vel",
        "pitch_angle",
        "pitch_rate",
        "seat_vel",
        "front_travel",
        "rear_travel",
        "front_wheel_pos",
        "rear_wheel_pos",
        "tire_front_force",
        "tire_rear_force",
    ),
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=BODY_FREQ_METHODS,
    matrices=matrices,
    exact=exact,
    default_metric="wk_rms_seat_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=rig,
    rest=level_ride_height,
    corners=CORNERS,
)
