"""The half car on two linkage corners: the body's heave and pitch (pitch plane) over a
front and a rear wheel, each carried by a double wishbone or a MacPherson strut built
from the scenario's hardpoints (``vehicle.hardpoints``: the same corner at both
axles), its spring and damper a spatial tendon along their line, so that each axle's
wheel rate and damping follow the geometry (``suspga.linkage.ride``).

MJCF: ``mjcf/half_car_linkage/`` (``chassis`` with joints ``heave`` and ``pitch``; the
corners attached under ``front_mount`` and ``rear_mount``, their names prefixed
``front_``/``rear_``: tendons ``front_spring``, ``rear_spring``, tyres ``front_tire``,
``rear_tire``). Pitch positive nose down; a body point x ahead of the CG moves
z - x*theta; travel is the extension (the body's point above the axle minus the
wheel centre), as the slide-joint half car's. The rear wheel runs the front's road
a + b behind.

The kind alone has no geometry: :func:`with_hardpoints` completes it with a corner's
(its body frequencies and stability model on the wheel rates at design, its exact
small-motion reference), as a scenario's ``kind`` does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles import half_car
from suspga.vehicles import quarter_car_linkage as qcl
from suspga.vehicles.base import (
    GRAVITY_MPS2,
    WHEEL_RADIUS_M,
    Kind,
    Parameter,
    Plot,
    Readout,
    Rig,
    Signal,
    Tyre,
    actuator_bias,
    body_inertia,
    body_mass,
    body_pos,
    linear_run,
    registry,
    second_order_state_space,
    tendon_damping,
    tendon_stiffness,
)
from suspga.vehicles.components import Corner, sensor_fields

AXLES = ("front", "rear")
BODY_CLEARANCE_M = 0.1  # the drawn body's underside over the highest chassis pivot
BODY_SLAB_M = 0.1  # the drawn body's thickness
BODY_OVERHANG_M = 0.3  # how far the drawn body reaches past each axle
MAX_TIMESTEP_S = 0.0002  # the loops close to 1e-7 m at this step (docs/linkage.md)


def _axle(axle: str) -> tuple[Parameter, ...]:
    """One axle's spring and damper along its line, tyre and unsprung mass."""
    s, line, tire = axle[0], f"{axle}_spring", f"{axle}_tire"
    return (
        Parameter(f"ks_{s}", f"{axle}_suspension_stiffness", "N/m",
                  f"{axle} spring rate along the spring's line", tendon_stiffness(line)),
        Parameter(f"cs_{s}", f"{axle}_suspension_damping", "N.s/m",
                  f"{axle} damping along the spring's line", tendon_damping(line)),
        Parameter(f"kt_{s}", f"{axle}_tire_stiffness", "N/m", f"{axle} tyre stiffness",
                  actuator_bias(tire, 1), -1.0),
        Parameter(f"ct_{s}", f"{axle}_tire_damping", "N.s/m", f"{axle} tyre damping",
                  actuator_bias(tire, 2), -1.0),
        Parameter(f"mus_{s}", f"{axle}_unsprung_mass", "kg",
                  f"{axle} upright's mass with its wheel and brake",
                  body_mass(f"{axle}_upright"), structural=True),
    )  # fmt: skip


# the body has no yaw freedom: its yaw inertia follows the pitch inertia, so that the
# three stay a physical body's (A + B >= C) for any pitch and roll inertia written
PITCH_INERTIA = dataclasses.replace(
    half_car.PARAMETERS["iy"], also=((body_inertia("chassis", 2), 1.0),)
)
PARAMETERS = registry(
    half_car.PARAMETERS["ms"],
    PITCH_INERTIA,
    Parameter("a", "cg_to_front", "m", "CG to front axle", body_pos("front_mount", 0),
              structural=True),
    Parameter("b", "cg_to_rear", "m", "CG to rear axle", body_pos("rear_mount", 0), -1.0,
              structural=True),
    half_car.PARAMETERS["xs"],
    *_axle("front"),
    *_axle("rear"),
)  # fmt: skip

METRICS: dict[str, str] = {
    **half_car.METRICS,
    "max_abs_front_camber_change_deg": "deg",
    "max_abs_rear_camber_change_deg": "deg",
}


@dataclass(frozen=True)
class HalfCarLinkageResponses(half_car.HalfCarResponses):
    """The half car's responses (``half_car.HalfCarResponses``), with each axle's
    camber change from rest (deg, SAE J670: + top outward) and spring length (m),
    (n, nstep) each, and its hardpoints where the car carries them (n, nframe,
    npoint, 3; world frame, m; ``quarter_car_linkage.points_of``) in ``point_names``
    order, for the replay (None: not recorded)."""

    front_camber_deg: np.ndarray | None = None
    rear_camber_deg: np.ndarray | None = None
    front_spring_length_m: np.ndarray | None = None
    rear_spring_length_m: np.ndarray | None = None
    front_points_m: np.ndarray | None = None
    rear_points_m: np.ndarray | None = None
    point_names: tuple[str, ...] = ()


def corner_fields(r: Readout, corner: str, index: int) -> dict[str, object]:
    """One linkage corner's responses from its sensors (``<corner>_axle_pos``,
    ``_wheel_pos``, ``_spin_pos``, ``_spring_length``, ``_tire_force``,
    ``_hp_<point>``), (n, nstep) each: the wheel centre's height change, the travel
    (the body's point over it less the wheel centre), the tyre's force change from its
    static load (tyre ``index``), the camber change (SAE J670), the spring's length, and
    the hardpoints (``quarter_car_linkage.points_of``) with their names."""
    from suspga.linkage.kinematics import camber_of  # (suspga.linkage loads this package)

    wheel = r.change(f"{corner}_wheel_pos", 2)
    spin = np.stack(
        [r.value(f"{corner}_spin_pos", a) - r.value(f"{corner}_wheel_pos", a) for a in range(3)]
    )
    camber = camber_of(spin, np.sign(spin[1][:, :1]))
    points, names = qcl.points_of(r, f"{corner}_")
    return {
        f"{corner}_wheel_disp_m": wheel,
        f"{corner}_travel_m": r.change(f"{corner}_axle_pos", 2) - wheel,
        f"{corner}_tire_force_n": r.value(f"{corner}_tire_force")
        - r.static_force_n[:, index : index + 1],
        f"{corner}_camber_deg": camber - camber[:, :1],
        f"{corner}_spring_length_m": r.value(f"{corner}_spring_length"),
        f"{corner}_points_m": points,
        "point_names": names,
    }


def extract(r: Readout) -> HalfCarLinkageResponses:
    """Responses from the MJCF's sensors (``cg_pos``, ``cg_vel``, ``pitch_angle``,
    ``pitch_rate``, ``seat_vel``; per axle ``<axle>_axle_pos``, ``<axle>_wheel_pos``,
    ``<axle>_spin_pos``, ``<axle>_spring_length``, ``<axle>_tire_force`` and
    ``<axle>_hp_<point>``)."""
    fields = {}
    for i, axle in enumerate(AXLES):
        fields |= corner_fields(r, axle, i)
    return HalfCarLinkageResponses(
        **half_car.body_fields(r),
        static_tire_force_n=r.static_force_n,
        failure=r.failure,
        **fields,
        **sensor_fields(r, CORNERS),
    )


def _corner(axle: str, index: int) -> Corner:
    """An axle's corner: a damper, linear stops and a tyre that cannot pull attach
    along its spring's line (``config.components``)."""
    s = axle[0]

    def responses(r: HalfCarLinkageResponses) -> tuple[np.ndarray, ...]:
        """The spring line's extension from rest (= design) and its rate, the total
        tyre force and the static load."""
        length = getattr(r, f"{axle}_spring_length_m")
        return (
            length - length[:, :1],
            getattr(r, f"{axle}_susp_velocity_mps"),
            getattr(r, f"{axle}_tire_load_n"),
            r.static_tire_force_n[:, index],
        )

    return Corner(
        f"{axle}_", f"{axle}_spring", f"{axle}_tire", f"ks_{s}", f"cs_{s}",
        lambda p: axle_loads(p)[index], responses,
        tuple(f"{axle}_{f}" for f in ("susp_velocity_mps", "tire_load_n", "damper_force_n",
                                      "spring_force_n", "stop_force_n")),
        index=index, kt=f"kt_{s}", ct=f"ct_{s}", mus=f"mus_{s}",
        line=(f"{axle}_spring_top", f"{axle}_spring_bottom"),
    )  # fmt: skip


CORNERS = (_corner("front", 0), _corner("rear", 1))


def axle_loads(p: Mapping[str, float]) -> tuple[float, float]:
    """The body's weight on the front and rear springs, N: ms g b/(a+b), ms g a/(a+b)
    (the corners' own weight aside)."""
    length = p["a"] + p["b"]
    return p["ms"] * GRAVITY_MPS2 * p["b"] / length, p["ms"] * GRAVITY_MPS2 * p["a"] / length


def at_wheel(p: Mapping[str, float], ratio: tuple[float, float]) -> dict[str, float]:
    """The design with each axle's ks and cs as the wheel feels them at design: the
    wheel rate ks MR^2 + F dMR/dz (F the spring's preload, the axle's load over MR)
    and cs MR^2; ``ratio`` = (MR, dMR/dz) at design."""
    mr, rate = ratio
    out = dict(p)
    for axle, load in zip(AXLES, axle_loads(p), strict=True):
        s = axle[0]
        out[f"ks_{s}"] = p[f"ks_{s}"] * mr**2 + load / mr * rate
        out[f"cs_{s}"] = p[f"cs_{s}"] * mr**2
    return out


def ride_metrics(
    responses: HalfCarLinkageResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
    ratio: tuple[float, float] = (1.0, 0.0),
) -> dict[str, np.ndarray]:
    """The half car's metrics (its body modes on the wheel rates at design, ``ratio``
    = (MR, dMR/dz)) and each axle's camber peak, (n,) each; NaN for failed designs."""
    r = responses
    wheel = [at_wheel(p, ratio) for p in params]
    out = half_car.ride_metrics(r, wheel, body_freq=body_freq)
    nan = np.full(len(r), np.nan)
    for axle in AXLES:
        camber = getattr(r, f"{axle}_camber_deg")
        out[f"max_abs_{axle}_camber_change_deg"] = nan if camber is None else st.max_abs(camber)
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


@dataclass(frozen=True)
class Axle:
    """One axle's corner for the exact reference (``reference.linkage``, ``linkage.ride``).

    Attributes:
        masses: (the corner's parts' mass M, the wheel's effective mass m_w, their
            coupling m_c), kg, against (the body's point above the axle, the wheel's
            travel s relative to it): 1/2 (M v^2 + 2 m_c v s' + m_w s'^2).
        rate: the wheel rate at design, N/m.
        damping: c MR^2, N.s/m.
        forward: the wheel centre's forward move per unit of travel, m/m.
    """

    masses: tuple[float, float, float]
    rate: float
    damping: float
    forward: float


def mck(p: Mapping[str, float], axles: Sequence[Axle]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices (4, 4) of the small-motion half car on
    linkage corners: q = [z, theta, s_f, s_r], the CG's heave (m), the pitch (rad,
    nose down) and each wheel centre's travel relative to the body's point above its
    axle (m, + up); the wheel centre's height is z - x theta + s (x = a, -b).

    Each corner's parts ride the body's point above their axle (``Axle.masses``);
    each wheel's tyre (kt, ct) acts on its height; its wheel rate and c MR^2 on its
    travel. As the wheel moves forward by ``forward`` per unit of travel, the
    vertical load through the linkage (the tyre's static load less the upright's
    weight) turns with the pitch: a stiffness (F_t - m_u g) * forward between the
    travel and the pitch.
    """
    m = np.diag([p["ms"], p["iy"], 0.0, 0.0])
    c = np.zeros((4, 4))
    k = np.zeros((4, 4))
    loads = static_loads(p, axles)
    for i, (x, axle) in enumerate(zip((p["a"], -p["b"]), axles, strict=True)):
        s = AXLES[i][0]
        total, wheel, coupling = axle.masses
        body = np.array([1.0, -x, 0.0, 0.0])  # the body's point above the axle
        travel = np.eye(4)[2 + i]
        m += total * np.outer(body, body) + wheel * np.outer(travel, travel)
        m += coupling * (np.outer(body, travel) + np.outer(travel, body))
        k += axle.rate * np.outer(travel, travel)
        c += axle.damping * np.outer(travel, travel)
        tyre = body + travel  # the wheel centre's height
        k += p[f"kt_{s}"] * np.outer(tyre, tyre)
        c += p[f"ct_{s}"] * np.outer(tyre, tyre)
        turn = (loads[i] - p[f"mus_{s}"] * GRAVITY_MPS2) * axle.forward
        k[1, 2 + i] += turn
        k[2 + i, 1] += turn
    return m, c, k


def static_loads(p: Mapping[str, float], axles: Sequence[Axle]) -> tuple[float, float]:
    """The tyres' static loads, N: the body's share and the corner's own parts."""
    return tuple(
        share + axle.masses[0] * GRAVITY_MPS2
        for share, axle in zip(axle_loads(p), axles, strict=True)
    )


def matrices_of(p: Mapping[str, float], axles: Sequence[Axle]) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (8, 8), B (8, 4)) of :func:`mck`: x = [q, q'], u = [zg_f, zg_f',
    zg_r, zg_r'], the road under the two tyres."""
    m, c, k = mck(p, axles)
    input_k, input_c = np.zeros((4, 2)), np.zeros((4, 2))
    for i, s in enumerate(("f", "r")):
        tyre = np.array([1.0, -(p["a"] if i == 0 else -p["b"]), 0.0, 0.0]) + np.eye(4)[2 + i]
        input_k[:, i] = p[f"kt_{s}"] * tyre
        input_c[:, i] = p[f"ct_{s}"] * tyre
    return second_order_state_space(m, c, k, input_k, input_c)


def axles_of(h, p: Mapping[str, float]) -> tuple[Axle, Axle]:
    """Each axle's corner of design ``p`` on the corner of ``h``: its masses from the
    linkage quarter car of the axle's load (``linkage.ride``: the same corner, its
    least-energy motion), its wheel rate, damping and forward move from the
    geometric reference (``reference.linkage``)."""
    from suspga.linkage import ride
    from suspga.reference import linkage

    ratio, _ = linkage.motion_ratio(h)
    forward = linkage.gradients(h)[3]
    out = []
    for axle, load in zip(AXLES, axle_loads(p), strict=True):
        s = axle[0]
        car = ride.LinkageCar(
            sprung_mass=load / GRAVITY_MPS2, unsprung_mass=p[f"mus_{s}"],
            spring_rate=p[f"ks_{s}"], damping=p[f"cs_{s}"], tire_stiffness=p[f"kt_{s}"],
            tire_damping=p[f"ct_{s}"],
        )  # fmt: skip
        built = ride.build(h, car)
        total, wheel, coupling = ride.masses(built)
        out.append(
            Axle(
                masses=(total - car.sprung_mass, wheel, coupling),
                rate=linkage.wheel_rate(h, p[f"ks_{s}"], built.preload_n),
                damping=p[f"cs_{s}"] * ratio**2,
                forward=forward,
            )
        )
    return tuple(out)


def exact_with(
    h, params: Sequence[Mapping[str, float]], road_behind: Callable[[float], object]
) -> HalfCarLinkageResponses:
    """The exact responses of each design's small-motion linear half car on the
    corner of ``h`` (:func:`mck`, :func:`axles_of`) over a road, the rear wheel a + b
    behind the front; each axle's camber and spring length linear in its travel at the
    reference's gradients. For small motions the MuJoCo car equals it (tests)."""
    from suspga.reference import linkage

    front = road_behind(0.0)
    t = front.time_s
    camber_gain, _, length_rate, _ = linkage.gradients(h)
    design = linkage.spring_length(h, linkage.solve(h, 0.0)[0])
    rows, static = [], []
    for p in params:
        axles = axles_of(h, p)
        rear = road_behind(p["a"] + p["b"])
        u = np.column_stack(
            [front.elevation_m, front.velocity_mps, rear.elevation_m, rear.velocity_mps]
        )
        x, xdot = linear_run(*matrices_of(p, axles), u, t)
        z, theta, s_f, s_r = x[:, :4].T
        zdd, thdd = xdot[:, 4], xdot[:, 5]
        row = {
            "heave_m": z, "pitch_rad": theta, "heave_accel_mps2": zdd,
            "pitch_accel_radps2": thdd, "seat_accel_mps2": zdd - p["xs"] * thdd,
        }  # fmt: skip
        for i, (axle, x_m, s) in enumerate(zip(AXLES, (p["a"], -p["b"]), (s_f, s_r), strict=True)):
            wheel = z - x_m * theta + s
            rate = xdot[:, 0] - x_m * xdot[:, 1] + xdot[:, 2 + i]
            kt, ct = p[f"kt_{axle[0]}"], p[f"ct_{axle[0]}"]
            row |= {
                f"{axle}_wheel_disp_m": wheel,
                f"{axle}_travel_m": -s,
                f"{axle}_tire_force_n": kt * (u[:, 2 * i] - wheel) + ct * (u[:, 2 * i + 1] - rate),
                f"{axle}_camber_deg": camber_gain * s,
                f"{axle}_spring_length_m": design + length_rate * s,
            }
        rows.append(row)
        static.append(static_loads(p, axles))
    return HalfCarLinkageResponses(
        time_s=t,
        timestep_s=front.timestep_s,
        **{name: np.array([row[name] for row in rows]) for name in rows[0]},
        static_tire_force_n=np.array(static),
        failure=(None,) * len(params),
    )


def _no_geometry(*_: object) -> object:
    raise ValueError("a linkage half car needs its hardpoints (with_hardpoints)")


def with_hardpoints(kind: Kind, h) -> Kind:
    """The kind completed with a corner's geometry (``linkage.hardpoints.Hardpoints``):
    its body modes and stability model on the wheel rates at design, its exact
    small-motion reference."""
    ratio = qcl.ratio_of(h)
    points = tuple(f"{axle}_{qcl.POINT_SENSOR}{n}" for axle in AXLES for n in h.points)
    base = kind.ride_metrics

    def metrics(responses, params, *, body_freq: str = "spring"):
        return base(responses, params, body_freq=body_freq, ratio=ratio)

    return dataclasses.replace(
        kind,
        sensors=(*kind.sensors, *points),
        ride_metrics=metrics,
        matrices=lambda p: half_car.matrices(at_wheel(p, ratio)),
        exact=lambda params, road_behind: exact_with(h, params, road_behind),
        rig=lambda r, i, p, x: rig(r, i, p, x, template=h.template),
    )


def rig(
    responses: HalfCarLinkageResponses,
    index: int,
    params: Mapping[str, float],
    x_m: np.ndarray,
    *,
    template: str = "",
) -> Rig:
    """The replay: the half car's body heaving and pitching over its two wheels (front
    at x, ``half_car.rig``), each wheel's arms, upright, tie rod (or strut) and spring
    drawn as lines between the hardpoints where the car carries them, the body over the
    chassis's pivots."""
    r = responses
    drawn = half_car.rig(r, index, params, x_m)
    if r.front_points_m is None or not template:
        return drawn
    links: tuple = ()
    tops = []
    for axle, offset in (("front", 0.0), ("rear", -(params["a"] + params["b"]))):
        frames = getattr(r, f"{axle}_points_m")[index]
        more, inboard, top = qcl.corner_links(
            frames, r.point_names, template, x_m + offset, r.timestep_s, f"{axle}_"
        )
        links += more
        tops.append(top)
    # a slab over the chassis pivots (its underside just over the highest one, clear of
    # the wheels), short of the wheels' fronts: the corners seen under it
    bottom = max(max(tops), WHEEL_RADIUS_M) + BODY_CLEARANCE_M
    _, width, _ = drawn.boxes[0].size
    size = (params["a"] + params["b"] + 2 * BODY_OVERHANG_M, width, BODY_SLAB_M)
    body = dataclasses.replace(drawn.boxes[0], y=inboard, bottom=bottom, size=size)
    return dataclasses.replace(drawn, boxes=(body,), springs=(), links=links)


def _rest(model, prefix: str) -> None:
    from suspga.linkage import ride  # (suspga.linkage loads this package)

    ride.rest_at_design(model, prefix, ("heave", "pitch"), ("front_", "rear_"))


SIGNALS = (
    *half_car.SIGNALS,
    Signal("front_camber", "front_camber_deg", "deg", "front camber change"),
    Signal("rear_camber", "rear_camber_deg", "deg", "rear camber change"),
    Signal("front_spring_length", "front_spring_length_m", "m", "front spring length"),
    Signal("rear_spring_length", "rear_spring_length_m", "m", "rear spring length"),
)
PLOTS = (
    *half_car.PLOTS,
    Plot("camber", "Camber change, front and rear (deg)", ("front_camber", "rear_camber"),
         group="Linkage"),
    Plot("spring_length", "Spring length, front and rear (m)",
         ("front_spring_length", "rear_spring_length"), group="Linkage"),
)  # fmt: skip

AXLE_SENSORS = ("axle_pos", "wheel_pos", "spin_pos", "spring_length", "tire_force")
SENSORS = (
    "cg_pos", "cg_vel", "pitch_angle", "pitch_rate", "seat_vel",
    *(f"{axle}_{name}" for axle in AXLES for name in AXLE_SENSORS),
)  # fmt: skip

KIND = Kind(
    name="half_car_linkage",
    description="pitch-plane half car on double wishbone or MacPherson corners from hardpoints",
    parameters=PARAMETERS,
    defaults={**half_car.KIND.defaults, "mus_f": 40.0, "mus_r": 40.0},
    required=half_car.KIND.required,
    tyres=(
        Tyre("front_tire", "kt_f", "ct_f"),
        Tyre("rear_tire", "kt_r", "ct_r", lambda p: p["a"] + p["b"]),
    ),
    elements={
        "joint": ("heave", "pitch"),
        "actuator": ("front_tire", "rear_tire"),
        "body": ("chassis", "front_mount", "rear_mount", "front_upright", "rear_upright"),
        "tendon": ("front_spring", "rear_spring"),
        "site": ("cg", "seat"),
    },
    sensors=SENSORS,
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=half_car.BODY_FREQ_METHODS,
    matrices=_no_geometry,
    exact=_no_geometry,
    default_metric="wk_rms_seat_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=half_car.rig,
    rest=_rest,
    corners=CORNERS,
    max_pack=1,
    max_timestep_s=MAX_TIMESTEP_S,
    linkage=True,
    corner_mounts=("front_", "rear_"),
    geometry=with_hardpoints,
)
