"""The quarter car of the report: a sprung mass on a suspension over a wheel on a tyre.

MJCF: ``mjcf/quarter_car/`` (joints ``wheel_hop`` and ``suspension``, nested bodies
``unsprung``/``sprung``, actuator ``tire``). Coordinates z1 (body) and z2 (wheel)
from static equilibrium, road input zg::

    ms z1'' = -ks (z1 - z2) - cs (z1' - z2')
    mus z2'' = ks (z1 - z2) + cs (z1' - z2') - kt (z2 - zg) - ct (z2' - zg')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles.base import (
    GRAVITY_MPS2,
    WHEEL_RADIUS_M,
    BatchRows,
    Box,
    Kind,
    Parameter,
    Plot,
    Readout,
    Rig,
    Signal,
    Spring,
    Tyre,
    actuator_bias,
    body_frequency_hz,
    body_mass,
    joint_damping,
    joint_stiffness,
    linear_run,
    registry,
)
from suspga.vehicles.components import Corner, sensor_fields, static_weight

PARAMETERS = registry(
    Parameter(
        "ks", "suspension_stiffness", "N/m", "suspension stiffness", joint_stiffness("suspension")
    ),
    Parameter(
        "cs", "suspension_damping", "N.s/m", "suspension damping", joint_damping("suspension")
    ),
    Parameter("kt", "tire_stiffness", "N/m", "tyre stiffness", actuator_bias("tire", 1), -1.0),
    Parameter("ct", "tire_damping", "N.s/m", "tyre damping", actuator_bias("tire", 2), -1.0),
    Parameter("ms", "sprung_mass", "kg", "sprung mass", body_mass("sprung"), structural=True),
    Parameter(
        "mus", "unsprung_mass", "kg", "unsprung mass", body_mass("unsprung"), structural=True
    ),
)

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


@dataclass(frozen=True)
class QuarterCarResponses(BatchRows):
    """Quarter-car responses, (n, nstep) each, sample k at t_k = k*dt (before step k),
    from static equilibrium.

    Attributes:
        time_s: (nstep,) sample times, s.
        timestep_s: dt, s.
        body_disp_m: sprung-mass displacement z1, m.
        wheel_disp_m: unsprung-mass displacement z2, m.
        body_accel_mps2: sprung-mass acceleration z1'', m/s^2.
        susp_travel_m: suspension deflection z1 - z2, m.
        tire_force_n: tyre force change from the static load, N.
        static_tire_force_n: (n,) static tyre load, N.
        failure: per design, ``None`` or why its rollout is not usable.
        susp_velocity_mps: suspension extension rate, m/s, when the model records it
            (a scenario with nonlinear components), else None.
        tire_load_n: total tyre force at each sample time (the tyre actuator's), N,
            when the model records it (as ``susp_velocity_mps``), else None.
        damper_force_n: a nonlinear damper's force (N, + = resisting extension) when
            the model records it, else None.
        spring_force_n, stop_force_n: with nonlinear components, the spring's force
            (N, up on the body, static load included) and the stops' (N, + = up),
            from the travel and the design (``Kind.derive``), else None.
    """

    time_s: np.ndarray
    timestep_s: float
    body_disp_m: np.ndarray
    wheel_disp_m: np.ndarray
    body_accel_mps2: np.ndarray
    susp_travel_m: np.ndarray
    tire_force_n: np.ndarray
    static_tire_force_n: np.ndarray
    failure: tuple[str | None, ...]
    susp_velocity_mps: np.ndarray | None = None
    tire_load_n: np.ndarray | None = None
    damper_force_n: np.ndarray | None = None
    spring_force_n: np.ndarray | None = None
    stop_force_n: np.ndarray | None = None


def extract(r: Readout) -> QuarterCarResponses:
    """Responses from the MJCF's sensors (``body_pos``, ``body_vel``, ``wheel_pos``,
    ``susp_travel``, ``wheel_vel``, ``tire_force``)."""
    body_accel = r.rate("body_vel", 2)
    return QuarterCarResponses(
        time_s=r.time_s,
        timestep_s=r.timestep_s,
        body_disp_m=r.change("body_pos", 2),
        wheel_disp_m=r.change("wheel_pos"),
        body_accel_mps2=body_accel,
        susp_travel_m=r.change("susp_travel"),
        tire_force_n=dynamic_tire_force(r),
        static_tire_force_n=r.static_force_n[:, 0],
        failure=r.failure,
        **sensor_fields(r, CORNERS),
    )


def dynamic_tire_force(r: Readout) -> np.ndarray:
    """The tyre's force beyond its static load, (n, nstep) in N: what the tyre actuator
    applies at each sample (sensor ``tire_force``) less its static load, so that every
    body a user adds above the wheel (an engine on mounts, a seat) is carried."""
    return r.value("tire_force") - r.static_force_n[:, :1]


def corner_responses(r: QuarterCarResponses) -> tuple[np.ndarray, ...]:
    """The one corner's travel, its rate, total tyre force and static load."""
    return r.susp_travel_m, r.susp_velocity_mps, r.tire_load_n, r.static_tire_force_n


CORNERS = (
    Corner(
        "",
        "suspension",
        "tire",
        "ks",
        "cs",
        static_weight("ms"),
        corner_responses,
        ("susp_velocity_mps", "tire_load_n", "damper_force_n", "spring_force_n", "stop_force_n"),
    ),
)


def body_frequencies_hz(
    ks: np.ndarray, kt: np.ndarray, ms: np.ndarray, mus: np.ndarray, method: str
) -> np.ndarray:
    """Natural frequency of a sprung mass ``ms`` on a spring ``ks`` over a wheel ``mus``
    on a tyre ``kt``, Hz, (n,) each.

    Args:
        ks, kt, ms, mus: (n,) arrays, SI units.
        method: ``spring``: sqrt(Ks/Ms)/2pi (the report's numbers fit this);
            ``ride_rate``: sqrt(Ks*kt/(Ks+kt)/Ms)/2pi, springs in series;
            ``modal``: the lower undamped eigenfrequency of the 2-DOF system.
    """
    if method == "spring":
        return body_frequency_hz(ks, ms)
    if method == "ride_rate":
        return body_frequency_hz(ks * kt / (ks + kt), ms)
    if method == "modal":
        # det(K - w^2 M) = 0 for M = diag(ms, mus), K = [[ks, -ks], [-ks, ks + kt]]
        b = ks / ms + (ks + kt) / mus
        c = ks * kt / (ms * mus)
        return np.sqrt((b - np.sqrt(b * b - 4 * c)) / 2) / (2 * np.pi)
    raise ValueError(f"unknown body frequency method {method!r}")


def body_metrics(
    body_accel_mps2: np.ndarray,
    body_disp_m: np.ndarray,
    susp_travel_m: np.ndarray,
    tire_load_ratio: np.ndarray,
    dt: float,
) -> dict[str, np.ndarray]:
    """The report's and ISO 2631's measures of a body on one wheel, (n,) each
    (every quarter-car metric but the body frequency)."""
    wk_rms, vdv, crest = st.vertical_comfort(body_accel_mps2, dt)
    return {
        "max_abs_body_accel": st.max_abs(body_accel_mps2),
        "mean_abs_body_disp": st.mean_abs(body_disp_m),
        "max_abs_susp_travel": st.max_abs(susp_travel_m),
        "rms_susp_travel": st.rms(susp_travel_m),
        "rms_body_accel": st.rms(body_accel_mps2),
        "wk_rms_body_accel": wk_rms,
        "vdv_body": vdv,
        "crest_factor": crest,
        "max_abs_body_jerk": st.max_abs_rate(body_accel_mps2, dt),
        "rms_dynamic_tire_load_ratio": st.rms(tire_load_ratio),
    }


def columns(params: Sequence[Mapping[str, float]], *names: str) -> list[np.ndarray]:
    """(n,) arrays of the named parameters over designs."""
    return [np.array([p[n] for p in params], dtype=float) for n in names]


def ride_metrics(
    responses: QuarterCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """All quarter-car metrics of a batch (see :data:`METRICS`), (n,) each; NaN for
    failed designs. ``body_freq`` picks the method of :func:`body_frequencies_hz`."""
    r = responses
    out = body_metrics(
        r.body_accel_mps2,
        r.body_disp_m,
        r.susp_travel_m,
        r.tire_force_n / r.static_tire_force_n[:, None],
        r.timestep_s,
    )
    out["body_freq_hz"] = body_frequencies_hz(*columns(params, "ks", "kt", "ms", "mus"), body_freq)
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


def matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (4, 4), B (4, 2)): x = [z1, z1', z2, z2'], u = [zg, zg']."""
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


def exact(
    params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> QuarterCarResponses:
    """Exact responses of linear quarter cars over a road, from static equilibrium.

    Args:
        params: per design, ``ks, cs, kt, ct, ms, mus``.
        road_behind: distance behind the front wheel (m) -> road input (``RoadInput``).
    """
    road = road_behind(0.0)
    t = road.time_s
    u = np.column_stack([road.elevation_m, road.velocity_mps])
    rows = []
    for p in params:
        x, xdot = linear_run(*matrices(p), u, t)
        tire = p["kt"] * (u[:, 0] - x[:, 2]) + p["ct"] * (u[:, 1] - x[:, 3])
        rows.append((x[:, 0], x[:, 2], xdot[:, 1], x[:, 0] - x[:, 2], tire))
    z1, z2, acc, travel, tire = (np.array(col) for col in zip(*rows, strict=True))
    return QuarterCarResponses(
        time_s=t,
        timestep_s=road.timestep_s,
        body_disp_m=z1,
        wheel_disp_m=z2,
        body_accel_mps2=acc,
        susp_travel_m=travel,
        tire_force_n=tire,
        static_tire_force_n=np.array([(p["ms"] + p["mus"]) * GRAVITY_MPS2 for p in params]),
        failure=(None,) * len(params),
    )


SIGNALS = (
    Signal("z1", "body_disp_m", "m", "body displacement z1"),
    Signal("z2", "wheel_disp_m", "m", "wheel displacement z2"),
    Signal("z1_acc", "body_accel_mps2", "m/s^2", "body acceleration"),
    Signal("travel", "susp_travel_m", "m", "suspension travel z1 - z2"),
    Signal("tire_force", "tire_force_n", "N", "tyre force change"),
)
PLOTS = (
    Plot("fig8_10_displacement", "Body displacement z1 (m)", ("z1",), compared=True, road=True),
    Plot("fig9_11_acceleration", "Body acceleration (m/s^2)", ("z1_acc",), compared=True),
    Plot("travel", "Suspension travel z1 - z2 (m)", ("travel",), group="Wheel"),
    Plot("tire_force", "Tyre force change (N)", ("tire_force",), group="Wheel"),
)
# the report's "harder" design (Figs. 8-9); its "softer" one is misprinted (the same
# numbers), so the softer design mirrors the harder one about the optimum
HARDER = {"ks": 120000.0, "cs": 80000.0}

BODY_HEIGHT_M = 0.9  # the body's centre above the wheel centre, as drawn
BODY_SIZE_M = (1.2, 0.8, 0.3)


def rig(
    responses: QuarterCarResponses, index: int, params: Mapping[str, float], x_m: np.ndarray
) -> Rig:
    """The replay: a wheel on the road, the body above it on its spring."""
    wheel_z = WHEEL_RADIUS_M + responses.wheel_disp_m[index]
    body_z = WHEEL_RADIUS_M + BODY_HEIGHT_M + responses.body_disp_m[index]
    bottom = -BODY_SIZE_M[2] / 2
    return Rig(
        boxes=(Box("body", BODY_SIZE_M, bottom, x_m, body_z, np.zeros_like(x_m)),),
        wheels=(("wheel", x_m, wheel_z),),
        springs=(Spring(x_m, wheel_z, body_z + bottom),),
    )


KIND = Kind(
    name="quarter_car",
    description="the report's quarter car: body and wheel on slide joints, one tyre",
    parameters=PARAMETERS,
    defaults={"ms": 1500.0, "mus": 50.0, "kt": 200000.0, "ct": 876.0},
    required=("ks", "cs"),
    tyres=(Tyre("tire", "kt", "ct"),),
    elements={
        "joint": ("suspension", "wheel_hop"),
        "actuator": ("tire",),
        "body": ("sprung", "unsprung"),
    },
    sensors=("body_pos", "body_vel", "wheel_pos", "susp_travel", "wheel_vel", "tire_force"),
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=BODY_FREQ_METHODS,
    matrices=matrices,
    exact=exact,
    default_metric="wk_rms_body_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=rig,
    population_axes=("max_abs_body_accel", "mean_abs_body_disp"),
    comparison=HARDER,
    corners=CORNERS,
)
