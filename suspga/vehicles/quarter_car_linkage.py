"""A quarter car on a linkage corner: the body on its vertical slide joint, the wheel
carried by a double wishbone or a MacPherson strut built from the scenario's
hardpoints (``vehicle.hardpoints``: Chrono::Vehicle JSON or YAML), the spring and
damper a spatial tendon along their line, so that the wheel rate and damping follow
the geometry (``suspga.linkage.ride``).

MJCF: ``mjcf/quarter_car_linkage/`` (joint ``heave``, body ``body``, tendon ``spring``,
actuator ``tire``; the corner's bodies and the ``hp_<point>`` sites and sensors added
by the simulator from the hardpoints). Coordinates from static equilibrium: z1 the
body's height, z2 the wheel centre's; the travel z1 - z2 (+ extension), as the
slide-joint quarter car's; ks and cs act along the spring's line, so the wheel feels
ks MR^2 + F dMR/dz and cs MR^2 (MR the motion ratio, F the spring's preload).

The kind alone has no geometry: :func:`with_hardpoints` completes it with a corner's
(its point sensors, its exact small-motion reference, its replay), as a scenario's
``kind`` does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles import quarter_car
from suspga.vehicles.base import (
    GRAVITY_MPS2,
    WHEEL_RADIUS_M,
    BatchRows,
    Box,
    Kind,
    Link,
    Parameter,
    Plot,
    Readout,
    Rig,
    Signal,
    Tyre,
    actuator_bias,
    body_mass,
    linear_run,
    registry,
    tendon_damping,
    tendon_stiffness,
)
from suspga.vehicles.components import Corner, sensor_fields, static_weight

PARAMETERS = registry(
    Parameter("ks", "suspension_stiffness", "N/m", "spring rate along the spring's line",
              tendon_stiffness("spring")),
    Parameter("cs", "suspension_damping", "N.s/m", "damping along the spring's line",
              tendon_damping("spring")),
    Parameter("kt", "tire_stiffness", "N/m", "tyre stiffness", actuator_bias("tire", 1), -1.0),
    Parameter("ct", "tire_damping", "N.s/m", "tyre damping", actuator_bias("tire", 2), -1.0),
    Parameter("ms", "sprung_mass", "kg", "sprung mass", body_mass("body"), structural=True),
    Parameter("mus", "unsprung_mass", "kg", "the upright's mass with its wheel and brake",
              body_mass("upright"), structural=True),
)  # fmt: skip
POINT_SENSOR = "hp_"  # hp_<point>: a hardpoint's position (framepos)
MAX_TIMESTEP_S = 0.0002  # the loops close to 1e-7 m at this step (docs/linkage.md)

METRICS: dict[str, str] = {
    **quarter_car.METRICS,
    "max_abs_camber_change_deg": "deg",
    "max_abs_wheel_lateral_m": "m",
}
POINTS_DRAWN_HZ = 50.0  # the replay's frames; the points are kept at this rate


@dataclass(frozen=True)
class LinkageCarResponses(BatchRows):
    """Responses, (n, nstep) each, sample k at t_k = k*dt, from static equilibrium.

    Attributes:
        time_s: (nstep,) sample times, s.
        timestep_s: dt, s.
        body_disp_m: the body's height change z1, m.
        wheel_disp_m: the wheel centre's height change z2, m.
        body_accel_mps2: the body's vertical acceleration z1'', m/s^2.
        susp_travel_m: z1 - z2, m (+ extension).
        tire_force_n: the tyre's force change from its static load, N.
        static_tire_force_n: (n,) the tyre's static load, N.
        failure: per design, ``None`` or why its rollout is not usable.
        camber_deg: the wheel's camber change from rest (deg, SAE J670: + top
            outward), or None (the exact reference has none).
        wheel_lateral_m: the wheel centre's move outward from rest, m, or None.
        spring_length_m: the spring's length, m, or None.
        points_m: (n, nframe, npoint, 3) the hardpoints where the car carries them
            (world frame, m) at :data:`POINTS_DRAWN_HZ`, in ``point_names`` order, for
            the replay; or None.
        point_names: the hardpoints of ``points_m``.
        susp_velocity_mps: with nonlinear components, the spring line's extension
            rate (m/s), else None.
        tire_load_n: with nonlinear components, the tyre's total force (N), else None.
        damper_force_n: a nonlinear damper's force along the line (N, + = resisting
            extension), else None.
        spring_force_n, stop_force_n: None (a joint corner's; a linkage corner has
            its spring on the line and no stops).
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
    camber_deg: np.ndarray | None = None
    wheel_lateral_m: np.ndarray | None = None
    spring_length_m: np.ndarray | None = None
    points_m: np.ndarray | None = None
    point_names: tuple[str, ...] = ()
    susp_velocity_mps: np.ndarray | None = None
    tire_load_n: np.ndarray | None = None
    damper_force_n: np.ndarray | None = None
    spring_force_n: np.ndarray | None = None
    stop_force_n: np.ndarray | None = None


def _every(timestep_s: float) -> int:
    """Samples between two replay frames."""
    return max(1, round(1.0 / (POINTS_DRAWN_HZ * timestep_s)))


def extract(r: Readout) -> LinkageCarResponses:
    """Responses from the MJCF's sensors (``body_pos``, ``body_vel``, ``wheel_pos``,
    ``spin_pos``, ``spring_length``, ``tire_force``, ``hp_<point>``)."""
    body, wheel = r.change("body_pos", 2), r.change("wheel_pos", 2)
    spin = np.stack([r.value("spin_pos", a) - r.value("wheel_pos", a) for a in range(3)])
    side = np.sign(spin[1][:, :1])  # the spin site sits outward of the wheel centre
    camber = _camber(spin, side)
    points, names = points_of(r)
    return LinkageCarResponses(
        time_s=r.time_s,
        timestep_s=r.timestep_s,
        body_disp_m=body,
        wheel_disp_m=wheel,
        body_accel_mps2=r.rate("body_vel", 2),
        susp_travel_m=body - wheel,
        tire_force_n=quarter_car.dynamic_tire_force(r),
        static_tire_force_n=r.static_force_n[:, 0],
        failure=r.failure,
        camber_deg=camber - camber[:, :1],
        wheel_lateral_m=side * r.change("wheel_pos", 1),
        spring_length_m=r.value("spring_length"),
        points_m=points,
        point_names=names,
        **sensor_fields(r, CORNERS),
    )


def points_of(r: Readout, prefix: str = "") -> tuple[np.ndarray | None, tuple[str, ...]]:
    """The hardpoints where the car carries them (world frame, m), (n, nframe, npoint,
    3) at :data:`POINTS_DRAWN_HZ`, from the sensors ``<prefix>hp_<point>``, and their
    names; (None, ()) without them."""
    head = prefix + POINT_SENSOR
    names = tuple(s[len(head) :] for s in r.slices if s.startswith(head))
    if not names:
        return None, ()
    every = _every(r.timestep_s)
    return np.stack(
        [np.stack([r.value(head + n, a)[:, ::every] for a in range(3)], axis=-1) for n in names],
        axis=2,
    ), names


def corner_links(
    frames: np.ndarray,
    names: Sequence[str],
    template: str,
    x_m: np.ndarray,
    timestep_s: float,
    prefix: str = "",
    *,
    y_m: float = 0.0,
) -> tuple[tuple[Link, ...], float, float]:
    """One corner's arms, upright, tie rod (or strut) and spring as lines between its
    hardpoints where the car carries them (``frames``: (nframe, npoint, 3), MuJoCo's
    world, in ``names`` order), each sample (nstep,) drawn with the latest frame, its
    wheel centre at rest drawn at (x_m, y_m, the drawn wheel's radius); link names
    prefixed ``prefix``. Also where the body is drawn over them: the chassis pivots'
    mean lateral offset from the wheel centre and the highest one's height above it
    (m, at rest)."""
    from suspga.linkage.hardpoints import COLOURS, LINKS, SPRING

    at = {n: i for i, n in enumerate(names)}
    centre = frames[0, at["wheel_centre"]]
    hold = np.minimum(np.arange(len(x_m)) // _every(timestep_s), len(frames) - 1)
    drawn = frames[hold] - centre + np.array([0.0, 0.0, WHEEL_RADIUS_M])
    drawn[..., 0] += x_m[:, None]
    drawn[..., 1] += y_m

    def link(name: str, points: Sequence[str], rgb, width: float = 0.03) -> Link:
        return Link(prefix + name, drawn[:, [at[p] for p in points]], rgb, width)

    links = tuple(link(n, pts, COLOURS[n]) for n, pts in LINKS[template].items())
    links += (link("spring", SPRING[template], SPRING_RGB, 0.05),)
    chassis = frames[0, [at[n] for n in at if n.endswith(("_front", "_back", "_chassis"))]]
    offset = chassis - centre
    return links, float(np.mean(offset[:, 1])), float(np.max(offset[:, 2]))


def corner_responses(r: LinkageCarResponses) -> tuple[np.ndarray, ...]:
    """The corner's spring line: its extension from rest (= design) and its rate, then
    the total tyre force and the static load."""
    line = r.spring_length_m - r.spring_length_m[:, :1]
    return line, r.susp_velocity_mps, r.tire_load_n, r.static_tire_force_n


# a damper, linear stops and a tyre that cannot pull attach along the spring's line
CORNERS = (
    Corner(
        "", "spring", "tire", "ks", "cs", static_weight("ms"), corner_responses,
        ("susp_velocity_mps", "tire_load_n", "damper_force_n", "spring_force_n", "stop_force_n"),
        line=("spring_top", "spring_bottom"),
    ),
)  # fmt: skip


def _camber(spin: np.ndarray, side: np.ndarray) -> np.ndarray:
    """Camber (deg) from the outward spin axis (3, n, nstep) on ``side`` (n, 1)."""
    from suspga.linkage.kinematics import camber_of  # (suspga.linkage loads this package)

    return camber_of(spin, side)


def wheel_rates(
    params: Sequence[Mapping[str, float]], ratio: float, ratio_rate: float
) -> np.ndarray:
    """The wheel rate at design, ks MR^2 + F dMR/dz (N/m), (n,), with the preload F
    taken as the body's weight over MR (the links' and wheel's own weight aside)."""
    ks, ms = quarter_car.columns(params, "ks", "ms")
    return ks * ratio**2 + ms * GRAVITY_MPS2 / ratio * ratio_rate


def ride_metrics(
    responses: LinkageCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
    ratio: tuple[float, float] = (1.0, 0.0),
) -> dict[str, np.ndarray]:
    """The quarter car's metrics (its body frequency on the wheel rate, ``ratio`` = (MR,
    dMR/dz) at design) and the wheel's camber and lateral peaks, (n,) each; NaN for
    failed designs."""
    r = responses
    out = quarter_car.body_metrics(
        r.body_accel_mps2, r.body_disp_m, r.susp_travel_m,
        r.tire_force_n / r.static_tire_force_n[:, None], r.timestep_s,
    )  # fmt: skip
    kt, ms, mus = quarter_car.columns(params, "kt", "ms", "mus")
    rate = wheel_rates(params, *ratio)
    out["body_freq_hz"] = quarter_car.body_frequencies_hz(rate, kt, ms, mus, body_freq)
    nan = np.full(len(r), np.nan)
    out["max_abs_camber_change_deg"] = nan if r.camber_deg is None else st.max_abs(r.camber_deg)
    out["max_abs_wheel_lateral_m"] = (
        nan if r.wheel_lateral_m is None else st.max_abs(r.wheel_lateral_m)
    )
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


def _matrices(p: Mapping[str, float], ratio: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """The slide-joint quarter car of the wheel rate and c MR^2 (the stability check's
    model): x = [z1, z1', z2, z2'], u = [zg, zg']."""
    rate = float(wheel_rates([p], *ratio)[0])
    return quarter_car.matrices({**p, "ks": rate, "cs": p["cs"] * ratio[0] ** 2})


def _no_geometry(*_: object) -> object:
    raise ValueError("a linkage quarter car needs its hardpoints (with_hardpoints)")


SIGNALS = (
    *quarter_car.SIGNALS,
    Signal("camber", "camber_deg", "deg", "camber change"),
    Signal("wheel_lateral", "wheel_lateral_m", "m", "wheel centre outward"),
    Signal("spring_length", "spring_length_m", "m", "spring length"),
)
PLOTS = (
    Plot("displacement", "Body displacement z1 (m)", ("z1",), road=True),
    Plot("acceleration", "Body acceleration (m/s^2)", ("z1_acc",)),
    Plot("travel", "Suspension travel z1 - z2 (m)", ("travel",), group="Wheel"),
    Plot("tire_force", "Tyre force change (N)", ("tire_force",), group="Wheel"),
    Plot("camber", "Camber change (deg)", ("camber",), group="Linkage"),
    Plot("wheel_lateral", "Wheel centre outward (m)", ("wheel_lateral",), group="Linkage"),
    Plot("spring_length", "Spring length (m)", ("spring_length",), group="Linkage"),
)
BODY_SIZE_M = (0.8, 0.6, 0.1)
SPRING_RGB = (0.80, 0.15, 0.15)


def rig(
    responses: LinkageCarResponses,
    index: int,
    params: Mapping[str, float],
    x_m: np.ndarray,
    *,
    template: str = "",
) -> Rig:
    """The replay: the wheel on the road, its arms, upright, tie rod (or strut) and
    spring as lines between the hardpoints where the car carries them, the body a box
    over the chassis's pivots; x along the road, y across (the wheel centre at 0 at
    rest), z up (the wheel centre at the drawn wheel's radius at rest)."""
    r = responses
    wheel_z = WHEEL_RADIUS_M + r.wheel_disp_m[index]
    rigs = Rig(boxes=(), wheels=(("wheel", x_m, wheel_z),), springs=())
    if r.points_m is None or not template:
        return dataclasses.replace(rigs, boxes=(_body(r, index, x_m, None),))
    frames = r.points_m[index]  # (nframe, npoint, 3), MuJoCo's world
    links, inboard, top = corner_links(frames, r.point_names, template, x_m, r.timestep_s)
    return dataclasses.replace(rigs, boxes=(_body(r, index, x_m, (inboard, top)),), links=links)


def _body(r: LinkageCarResponses, index: int, x_m: np.ndarray, over) -> Box:
    """The body as a box over the chassis's pivots (``over``: their lateral offset from
    the wheel centre and the highest one's height above it, m), or over the wheel
    without them."""
    inboard, top = (0.0, 0.4) if over is None else over
    z0 = WHEEL_RADIUS_M + top + 0.1
    return Box("body", BODY_SIZE_M, -BODY_SIZE_M[2] / 2, x_m, z0 + r.body_disp_m[index],
               np.zeros_like(x_m), y=inboard)  # fmt: skip


def exact_with(
    h, params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> LinkageCarResponses:
    """The exact responses of each design's small-motion linear car over a road: the
    geometric reference's motion ratio and its rate (``reference.linkage``), the wheel
    rate k MR^2 + F dMR/dz and damping c MR^2, the linkage's inertia and the spring's
    preload F at rest (``linkage.ride.build``, ``masses``); the camber, the wheel's
    outward move and the spring's length linear in the wheel's travel relative to the
    body, at the reference's gradients (``reference.linkage.gradients``). For small
    motions the MuJoCo car equals it (tests); over large ones the geometry's
    nonlinearity shows."""
    from suspga.linkage import ride
    from suspga.reference import linkage

    road = road_behind(0.0)
    t = road.time_s
    u = np.column_stack([road.elevation_m, road.velocity_mps])
    ratio, _ = linkage.motion_ratio(h)
    camber_gain, outward, _, _ = linkage.gradients(h)
    rows, static = [], []
    for p in params:
        car = ride.LinkageCar(
            sprung_mass=p["ms"], unsprung_mass=p["mus"], spring_rate=p["ks"], damping=p["cs"],
            tire_stiffness=p["kt"], tire_damping=p["ct"], timestep=road.timestep_s,
        )  # fmt: skip
        built = ride.build(h, car)
        rate = linkage.wheel_rate(h, p["ks"], built.preload_n)
        a, b = linkage.small_motion(ride.masses(built), rate, p["cs"] * ratio**2, p["kt"], p["ct"])
        x, xdot = linear_run(a, b, u, t)
        tyre = p["kt"] * (u[:, 0] - x[:, 1]) + p["ct"] * (u[:, 1] - x[:, 3])
        wheel = x[:, 1] - x[:, 0]  # the wheel's travel relative to the body, + up
        length = np.linalg.norm(_spring_ends(built)) - ratio * wheel
        rows.append((x[:, 0], x[:, 1], xdot[:, 2], -wheel, tyre, camber_gain * wheel,
                     outward * wheel, length))  # fmt: skip
        static.append(built.static_n)
    z1, z2, acc, travel, tyre, camber, lateral, length = (
        np.array(col) for col in zip(*rows, strict=True)
    )
    return LinkageCarResponses(
        time_s=t, timestep_s=road.timestep_s, body_disp_m=z1, wheel_disp_m=z2,
        body_accel_mps2=acc, susp_travel_m=travel, tire_force_n=tyre,
        static_tire_force_n=np.array(static), failure=(None,) * len(params),
        camber_deg=camber, wheel_lateral_m=lateral, spring_length_m=length,
    )  # fmt: skip


def _spring_ends(built) -> np.ndarray:
    """The spring's line at rest (3,), m: its top site less its bottom one."""
    import mujoco

    data = mujoco.MjData(built.model)
    data.qpos[:] = built.rest_qpos
    mujoco.mj_kinematics(built.model, data)
    return data.site("spring_top").xpos - data.site("spring_bottom").xpos


_RATIOS: dict[int, tuple[object, tuple[float, float]]] = {}  # id -> (hardpoints, MR, dMR/dz)


def ratio_of(h) -> tuple[float, float]:
    """The geometric reference's motion ratio and its rate at design (solved once per
    hardpoints object: a scenario's kind is composed on every use)."""
    from suspga.reference import linkage

    if id(h) not in _RATIOS or _RATIOS[id(h)][0] is not h:
        _RATIOS[id(h)] = (h, linkage.motion_ratio(h))
    return _RATIOS[id(h)][1]


def with_hardpoints(kind: Kind, h) -> Kind:
    """The kind completed with a corner's geometry (``linkage.hardpoints.Hardpoints``):
    its point sensors, its body frequency and stability model on the wheel rate at
    design, its exact small-motion reference and its replay's linkage."""
    ratio = ratio_of(h)
    points = tuple(POINT_SENSOR + n for n in h.points)

    base = kind.ride_metrics  # with a scenario's components' metrics, if any

    def metrics(responses, params, *, body_freq: str = "spring"):
        return base(responses, params, body_freq=body_freq, ratio=ratio)

    return dataclasses.replace(
        kind,
        sensors=(*kind.sensors, *points),
        ride_metrics=metrics,
        matrices=lambda p: _matrices(p, ratio),
        exact=lambda params, road_behind: exact_with(h, params, road_behind),
        rig=lambda r, i, p, x: rig(r, i, p, x, template=h.template),
    )


KIND = Kind(
    name="quarter_car_linkage",
    description="a quarter car on a double wishbone or MacPherson strut from hardpoints",
    parameters=PARAMETERS,
    defaults={"ms": 400.0, "mus": 40.0, "kt": 200000.0, "ct": 100.0},
    required=("ks", "cs"),
    tyres=(Tyre("tire", "kt", "ct"),),
    elements={
        "joint": ("heave",),
        "actuator": ("tire",),
        "body": ("body", "upright"),
        "tendon": ("spring",),
    },
    sensors=(
        "body_pos",
        "body_vel",
        "wheel_pos",
        "wheel_vel",
        "spin_pos",
        "spring_length",
        "tire_force",
    ),
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=quarter_car.BODY_FREQ_METHODS,
    matrices=_no_geometry,
    exact=_no_geometry,
    default_metric="wk_rms_body_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=rig,
    population_axes=("max_abs_body_accel", "mean_abs_body_disp"),
    rest=lambda model, prefix: _rest(model, prefix),  # the spring's free length, tyre_ref
    corners=CORNERS,
    max_pack=1,
    max_timestep_s=MAX_TIMESTEP_S,
    linkage=True,
    geometry=with_hardpoints,
)


def _rest(model, prefix: str) -> None:
    from suspga.linkage import ride  # (suspga.linkage loads this package)

    ride.rest(model, prefix)
