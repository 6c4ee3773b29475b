"""The full car on four linkage corners: the body's heave, pitch and roll over four
wheels, each carried by a double wishbone or a MacPherson strut built from the
scenario's hardpoints (``vehicle.hardpoints``: the file's corner at the left wheels,
its mirror in y at the right ones), its spring and damper a spatial tendon along their
line, so that each wheel's rate and damping follow the geometry
(``suspga.linkage.ride``). No anti-roll bars.

MJCF: ``mjcf/full_car_linkage/`` (``chassis`` with joints ``heave``, ``pitch``,
``roll``; the corners attached under ``front_left_mount`` ... ``rear_right_mount``,
their names prefixed ``front_left_`` ...: tendons ``front_left_spring`` ..., tyres
``front_left_tire`` ...). Pitch positive nose down, roll positive left side up: a body
point (x, y) from the CG moves z - x*theta + y*phi. Travel is the extension (the
body's point over the wheel centre minus the wheel centre). The track is the file's
(twice its wheel centre's y). Left tyres run the road's left path, right tyres its
right one; the rears a + b behind the fronts.

The kind alone has no geometry: :func:`with_hardpoints` completes it with a corner's
(its body frequencies and stability model on the wheel rates at design, its exact
small-motion reference, its replay), as a scenario's ``kind`` does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from suspga.ride import statistics as st
from suspga.vehicles import full_car
from suspga.vehicles import half_car_linkage as hcl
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
    body_mass,
    body_pos,
    linear_run,
    registry,
    second_order_state_space,
    tendon_damping,
    tendon_stiffness,
)
from suspga.vehicles.components import Corner, sensor_fields

CORNER_NAMES = full_car.CORNER_NAMES  # front_left, front_right, rear_left, rear_right
MAX_TIMESTEP_S = 0.0002  # the loops close to 1e-7 m at this step (docs/linkage.md)


def _axle(axle: str) -> tuple[Parameter, ...]:
    """One axle's per-wheel parameters, written to its left and right corners alike."""
    s = axle[0]
    left, right = f"{axle}_left", f"{axle}_right"

    def both(make: Callable[[str], object], sign: float = 1.0) -> dict[str, object]:
        return {"field": make(left), "sign": sign, "also": ((make(right), sign),)}

    return (
        Parameter(f"ks_{s}", f"{axle}_suspension_stiffness", "N/m",
                  f"{axle} spring rate along the spring's line, per wheel",
                  **both(lambda c: tendon_stiffness(f"{c}_spring"))),
        Parameter(f"cs_{s}", f"{axle}_suspension_damping", "N.s/m",
                  f"{axle} damping along the spring's line, per wheel",
                  **both(lambda c: tendon_damping(f"{c}_spring"))),
        Parameter(f"kt_{s}", f"{axle}_tire_stiffness", "N/m", f"{axle} tyre stiffness",
                  **both(lambda c: actuator_bias(f"{c}_tire", 1), -1.0)),
        Parameter(f"ct_{s}", f"{axle}_tire_damping", "N.s/m", f"{axle} tyre damping",
                  **both(lambda c: actuator_bias(f"{c}_tire", 2), -1.0)),
        Parameter(f"mus_{s}", f"{axle}_unsprung_mass", "kg",
                  f"{axle} upright's mass with its wheel and brake, per wheel",
                  structural=True, **both(lambda c: body_mass(f"{c}_upright"))),
    )  # fmt: skip


PARAMETERS = registry(
    full_car.PARAMETERS["ms"],
    hcl.PITCH_INERTIA,  # (the yaw inertia follows it)
    full_car.PARAMETERS["ix"],
    Parameter("a", "cg_to_front", "m", "CG to front axle", body_pos("front_left_mount", 0),
              also=((body_pos("front_right_mount", 0), 1.0),), structural=True),
    Parameter("b", "cg_to_rear", "m", "CG to rear axle", body_pos("rear_left_mount", 0), -1.0,
              also=((body_pos("rear_right_mount", 0), -1.0),), structural=True),
    *(full_car.PARAMETERS[n] for n in ("xs", "ys", "hr")),
    *_axle("front"),
    *_axle("rear"),
)  # fmt: skip

METRICS: dict[str, str] = {
    **full_car.METRICS,
    **{f"max_abs_{c}_camber_change_deg": "deg" for c in CORNER_NAMES},
}


def _optional(name: str, default=None) -> tuple[str, type, dataclasses.Field]:
    return (name, object, dataclasses.field(default=default))


FullCarLinkageResponses = dataclasses.make_dataclass(
    "FullCarLinkageResponses",
    [
        *(
            _optional(f"{c}_{f}")
            for c in CORNER_NAMES
            for f in ("camber_deg", "spring_length_m", "points_m")
        ),
        _optional("point_names", ()),
    ],
    bases=(full_car.FullCarResponses,),
    frozen=True,
)
FullCarLinkageResponses.__module__ = __name__  # pickles (a Dask worker's results) by this module
FullCarLinkageResponses.__doc__ = """The full car's responses (``full_car.FullCarResponses``),
with each corner's camber change from rest (deg, SAE J670: + top outward) and spring
length (m), (n, nstep) each, and its hardpoints where the car carries them (n, nframe,
npoint, 3; world frame, m; ``quarter_car_linkage.points_of``) in ``point_names`` order,
for the replay (None: not recorded)."""

CORNER_SENSORS = ("axle_pos", "wheel_pos", "spin_pos", "spring_length", "tire_force")


def extract(r: Readout) -> FullCarLinkageResponses:
    """Responses from the MJCF's sensors (the chassis's as the full car's; per corner
    ``<corner>_axle_pos``, ``_wheel_pos``, ``_spin_pos``, ``_spring_length``,
    ``_tire_force`` and ``_hp_<point>``)."""
    fields = {}
    for i, c in enumerate(CORNER_NAMES):
        fields |= hcl.corner_fields(r, c, i)
    return FullCarLinkageResponses(
        **full_car.body_fields(r),
        static_tire_force_n=r.static_force_n,
        failure=r.failure,
        **fields,
        **sensor_fields(r, CORNERS),
    )


def spring_loads(p: Mapping[str, float]) -> tuple[float, ...]:
    """The body's weight on each corner's spring, N, in corner order: half its axle's
    share (the corners' own weight aside)."""
    front, rear = hcl.axle_loads(p)
    return front / 2.0, front / 2.0, rear / 2.0, rear / 2.0


def _corner(name: str, index: int) -> Corner:
    """A wheel's corner: a damper, linear or tabulated stops and a tyre that cannot
    pull attach along its spring's line (``config.components``)."""
    s = name[0]

    def responses(r) -> tuple[np.ndarray, ...]:
        """The spring line's extension from rest (= design) and its rate, the total
        tyre force and the static load."""
        length = getattr(r, f"{name}_spring_length_m")
        return (
            length - length[:, :1],
            getattr(r, f"{name}_susp_velocity_mps"),
            getattr(r, f"{name}_tire_load_n"),
            r.static_tire_force_n[:, index],
        )

    return Corner(
        f"{name}_", f"{name}_spring", f"{name}_tire", f"ks_{s}", f"cs_{s}",
        lambda p: spring_loads(p)[index], responses,
        tuple(f"{name}_{f}" for f in full_car.COMPONENT_FIELDS),
        index=index, kt=f"kt_{s}", ct=f"ct_{s}", mus=f"mus_{s}",
        line=(f"{name}_spring_top", f"{name}_spring_bottom"),
    )  # fmt: skip


CORNERS = tuple(_corner(c, i) for i, c in enumerate(CORNER_NAMES))


def at_wheel(p: Mapping[str, float], ratio: tuple[float, float], track_m: float) -> dict:
    """The design as the full car's metrics read it: each axle's ks and cs as the wheel
    feels them at design (the wheel rate ks MR^2 + F dMR/dz, F the spring's preload,
    and cs MR^2; ``ratio`` = (MR, dMR/dz)), the corner's track ``track_m`` at both
    axles, no anti-roll bars."""
    mr, rate = ratio
    out = dict(p) | {"tf": track_m, "tr": track_m, "karb_f": 0.0, "karb_r": 0.0}
    for s, load in zip("fr", spring_loads(p)[::2], strict=True):
        out[f"ks_{s}"] = p[f"ks_{s}"] * mr**2 + load / mr * rate
        out[f"cs_{s}"] = p[f"cs_{s}"] * mr**2
    return out


def ride_metrics(
    responses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
    ratio: tuple[float, float] = (1.0, 0.0),
    track_m: float = 1.0,
) -> dict[str, np.ndarray]:
    """The full car's metrics (its body modes on the wheel rates at design, the
    corner's track) and each corner's camber peak, (n,) each; NaN for failed designs."""
    r = responses
    out = full_car.ride_metrics(r, [at_wheel(p, ratio, track_m) for p in params],
                                body_freq=body_freq)  # fmt: skip
    nan = np.full(len(r), np.nan)
    for c in CORNER_NAMES:
        camber = getattr(r, f"{c}_camber_deg")
        out[f"max_abs_{c}_camber_change_deg"] = nan if camber is None else st.max_abs(camber)
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


def corner_xy(p: Mapping[str, float], corner: str, track_m: float) -> tuple[float, float]:
    """A corner's wheel centre from the CG (x forward, y left), m."""
    axle, side = corner.split("_")
    return (p["a"] if axle == "front" else -p["b"]), (track_m if side == "left" else -track_m) / 2


def mck(
    p: Mapping[str, float],
    axles: Sequence[hcl.Axle],
    mass: np.ndarray,
    lateral: float,
    track_m: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices (7, 7) of the small-motion full car on
    linkage corners: q = [z, theta, phi, s_fl, s_fr, s_rl, s_rr], the CG's heave (m),
    the pitch (rad, nose down), the roll (rad, left up) and each wheel centre's travel
    relative to the body's point over it (m, + up); the wheel centre's height is
    z - x theta + y phi + s.

    ``mass``: the car's inertia against q (:func:`inertia`). Each wheel's tyre (kt, ct)
    acts on its height, its wheel rate and c MR^2 (``axles``: front, rear, as
    ``half_car_linkage.axles_of`` gives them) on its travel. The load through each
    linkage F' = F_t - m_u g turns with the pitch as the wheel moves forward (a
    stiffness F' * forward between the travel and the pitch, as on the half car) and
    with the roll as it moves outward by ``lateral`` per unit of travel (m/m): a
    stiffness -F' * (its y move) between the travel and the roll."""
    m = np.array(mass, dtype=float)
    c = np.zeros((7, 7))
    k = np.zeros((7, 7))
    loads = static_loads(p, axles)
    for i, name in enumerate(CORNER_NAMES):
        s = name[0]
        axle = axles[0 if s == "f" else 1]
        x, y = corner_xy(p, name, track_m)
        body = np.zeros(7)
        body[:3] = 1.0, -x, y  # the body's point over the wheel centre
        travel = np.eye(7)[3 + i]
        k += axle.rate * np.outer(travel, travel)
        c += axle.damping * np.outer(travel, travel)
        tyre = body + travel  # the wheel centre's height
        k += p[f"kt_{s}"] * np.outer(tyre, tyre)
        c += p[f"ct_{s}"] * np.outer(tyre, tyre)
        through = loads[i] - p[f"mus_{s}"] * GRAVITY_MPS2
        sideways = lateral if y > 0 else -lateral  # its y move per unit of travel
        for j, turn in ((1, through * axle.forward), (2, -through * sideways)):
            k[j, 3 + i] += turn
            k[3 + i, j] += turn
    return m, c, k


def inertia(h, p: Mapping[str, float]) -> np.ndarray:
    """The car's inertia (7, 7) against :func:`mck`'s q at rest, kg (kg.m, kg.m^2): the
    model of design ``p`` built and rested as the simulator does, each coordinate's
    least-energy motion through MuJoCo's mass matrix (``linkage.ride.reduced_mass``: the
    parts at their own places, the arms inboard of the wheels)."""
    import mujoco

    from suspga.config.paths import shipped
    from suspga.linkage import ride
    from suspga.sim.equilibrium import static_equilibrium
    from suspga.sim.model import write_parameters

    spec = mujoco.MjSpec.from_string(
        shipped("mjcf", "full_car_linkage/full_car_linkage.xml").read_text(encoding="utf-8")
    )
    for c in CORNER_NAMES:
        ride.attach(spec, h.mirrored() if c.endswith("right") else h, f"{c}_")
    model = spec.compile()
    write_parameters(model, KIND, p)  # and the kind's rest
    rest = static_equilibrium(model).qpos
    wheels = tuple((f"{c}_wheel_centre", f"{c}_axle") for c in CORNER_NAMES)
    return ride.reduced_mass(model, rest, ("heave", "pitch", "roll"), wheels)


def static_loads(p: Mapping[str, float], axles: Sequence[hcl.Axle]) -> tuple[float, ...]:
    """The tyres' static loads in corner order, N: the body's share and the corner's own
    parts."""
    return tuple(
        share + axles[0 if i < 2 else 1].masses[0] * GRAVITY_MPS2
        for i, share in enumerate(spring_loads(p))
    )


def matrices_of(
    p: Mapping[str, float],
    axles: Sequence[hcl.Axle],
    mass: np.ndarray,
    lateral: float,
    track_m: float,
) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (14, 14), B (14, 8)) of :func:`mck`: x = [q, q'], u = [zg_fl,
    zg_fl', zg_fr, zg_fr', zg_rl, zg_rl', zg_rr, zg_rr'], the road under each tyre."""
    m, c, k = mck(p, axles, mass, lateral, track_m)
    input_k, input_c = np.zeros((7, 4)), np.zeros((7, 4))
    for i, name in enumerate(CORNER_NAMES):
        x, y = corner_xy(p, name, track_m)
        tyre = np.r_[1.0, -x, y, np.zeros(4)] + np.eye(7)[3 + i]
        input_k[:, i] = p[f"kt_{name[0]}"] * tyre
        input_c[:, i] = p[f"ct_{name[0]}"] * tyre
    return second_order_state_space(m, c, k, input_k, input_c)


def track_of(h) -> float:
    """The corner's track: twice its wheel centre's distance from the centreline, m."""
    return 2.0 * abs(float(h.points["wheel_centre"][1]))


def exact_with(
    h, params: Sequence[Mapping[str, float]], road_behind: Callable[..., object]
) -> FullCarLinkageResponses:
    """The exact responses of each design's small-motion linear full car on the corner
    of ``h`` (:func:`mck`: its inertia :func:`inertia`, each wheel's rate the half car's
    of half the body, ``half_car_linkage.axles_of``) over a two-track road, the rears
    a + b behind; each corner's camber (its own and the body's roll) and spring length
    linear in its travel at the reference's gradients. For small motions the MuJoCo car
    equals it (tests)."""
    from suspga.reference import linkage

    first = road_behind(0.0, "left")
    t = first.time_s
    camber_gain, lateral, length_rate, _ = linkage.gradients(h)
    design = linkage.spring_length(h, linkage.solve(h, 0.0)[0])
    track = track_of(h)
    rows, static = [], []
    for p in params:
        # each axle's corner carries half its axle's load: the half car's of half the body
        axles = hcl.axles_of(h, {**p, "ms": p["ms"] / 2.0})
        inputs = [
            road_behind(0.0 if c.startswith("front") else p["a"] + p["b"], c.split("_")[1])
            for c in CORNER_NAMES
        ]
        u = np.column_stack([col for w in inputs for col in (w.elevation_m, w.velocity_mps)])
        x, xdot = linear_run(*matrices_of(p, axles, inertia(h, p), lateral, track), u, t)
        z, theta, phi = x[:, 0], x[:, 1], x[:, 2]
        zdd, thdd, phdd = xdot[:, 7], xdot[:, 8], xdot[:, 9]
        row = {
            "heave_m": z, "pitch_rad": theta, "roll_rad": phi, "heave_accel_mps2": zdd,
            "pitch_accel_radps2": thdd, "roll_accel_radps2": phdd,
            "seat_accel_mps2": zdd - p["xs"] * thdd + p["ys"] * phdd,
        }  # fmt: skip
        for i, c in enumerate(CORNER_NAMES):
            cx, cy = corner_xy(p, c, track)
            s = x[:, 3 + i]
            wheel = z - cx * theta + cy * phi + s
            rate = xdot[:, 0] - cx * xdot[:, 1] + cy * xdot[:, 2] + xdot[:, 3 + i]
            kt, ct = p[f"kt_{c[0]}"], p[f"ct_{c[0]}"]
            side = 1.0 if cy > 0 else -1.0
            row |= {
                f"{c}_wheel_disp_m": wheel,
                f"{c}_travel_m": -s,
                f"{c}_tire_force_n": kt * (u[:, 2 * i] - wheel) + ct * (u[:, 2 * i + 1] - rate),
                # the body's roll tilts the wheel too: left up leans the left top inward
                f"{c}_camber_deg": camber_gain * s - side * np.degrees(phi),
                f"{c}_spring_length_m": design + length_rate * s,
            }
        rows.append(row)
        static.append(static_loads(p, axles))
    return FullCarLinkageResponses(
        time_s=t,
        timestep_s=first.timestep_s,
        **{name: np.array([row[name] for row in rows]) for name in rows[0]},
        static_tire_force_n=np.array(static),
        failure=(None,) * len(params),
    )


def _no_geometry(*_: object) -> object:
    raise ValueError("a linkage full car needs its hardpoints (with_hardpoints)")


def with_hardpoints(kind: Kind, h) -> Kind:
    """The kind completed with a corner's geometry (``linkage.hardpoints.Hardpoints``):
    its point sensors, its body modes and stability model on the wheel rates at design
    and the corner's track, its exact small-motion reference and its replay."""
    ratio = qcl.ratio_of(h)
    track = track_of(h)
    points = tuple(f"{c}_{qcl.POINT_SENSOR}{n}" for c in CORNER_NAMES for n in h.points)
    base = kind.ride_metrics

    def metrics(responses, params, *, body_freq: str = "spring"):
        return base(responses, params, body_freq=body_freq, ratio=ratio, track_m=track)

    return dataclasses.replace(
        kind,
        sensors=(*kind.sensors, *points),
        ride_metrics=metrics,
        matrices=lambda p: full_car.matrices(at_wheel(p, ratio, track)),
        exact=lambda params, road_behind: exact_with(h, params, road_behind),
        rig=lambda r, i, p, x: rig(r, i, p, x, template=h.template, track_m=track),
    )


def rig(
    responses,
    index: int,
    params: Mapping[str, float],
    x_m: np.ndarray,
    *,
    template: str = "",
    track_m: float = 1.0,
) -> Rig:
    """The replay: the full car's body heaving, pitching and rolling over its four
    wheels (``full_car.rig``, the corner's track), each wheel's arms, upright, tie rod
    (or strut) and spring drawn as lines between the hardpoints where the car carries
    them, the body a slab over the chassis pivots."""
    r = responses
    p = dict(params) | {"tf": track_m, "tr": track_m}
    drawn = full_car.rig(r, index, p, x_m)
    if r.front_left_points_m is None or not template:
        return drawn
    links: tuple = ()
    tops = []
    for c in CORNER_NAMES:
        offset = 0.0 if c.startswith("front") else -(params["a"] + params["b"])
        frames = getattr(r, f"{c}_points_m")[index]
        more, inboard, top = qcl.corner_links(
            frames, r.point_names, template, x_m + offset, r.timestep_s, f"{c}_",
            y_m=corner_xy(p, c, track_m)[1],
        )  # fmt: skip
        links += more
        tops.append(top)
    # a slab over the chassis pivots, reaching just past them: the arms seen outboard
    bottom = max(max(tops), WHEEL_RADIUS_M) + hcl.BODY_CLEARANCE_M
    width = track_m + 2 * inboard + 2 * hcl.BODY_CLEARANCE_M
    size = (params["a"] + params["b"] + 2 * hcl.BODY_OVERHANG_M, width, hcl.BODY_SLAB_M)
    body = dataclasses.replace(drawn.boxes[0], bottom=bottom, size=size)
    return dataclasses.replace(drawn, boxes=(body,), springs=(), links=links)


def _rest(model, prefix: str) -> None:
    from suspga.linkage import ride  # (suspga.linkage loads this package)

    ride.rest_at_design(model, prefix, ("heave", "pitch", "roll"),
                        tuple(f"{c}_" for c in CORNER_NAMES))  # fmt: skip


SIGNALS = (
    *full_car.SIGNALS,
    *(Signal(f"{c}_camber", f"{c}_camber_deg", "deg", f"{c.replace('_', ' ')} camber change")
      for c in CORNER_NAMES),
    *(Signal(f"{c}_spring_length", f"{c}_spring_length_m", "m",
             f"{c.replace('_', ' ')} spring length") for c in CORNER_NAMES),
)  # fmt: skip
PLOTS = (
    *full_car.PLOTS,
    Plot("camber", "Camber change per corner (deg)", tuple(f"{c}_camber" for c in CORNER_NAMES),
         group="Linkage"),
    Plot("spring_length", "Spring length per corner (m)",
         tuple(f"{c}_spring_length" for c in CORNER_NAMES), group="Linkage"),
)  # fmt: skip
SENSORS = (
    *(s for s in full_car.KIND.sensors if not s.startswith(("front", "rear", "tire"))),
    *(f"{c}_{name}" for c in CORNER_NAMES for name in CORNER_SENSORS),
)

KIND = Kind(
    name="full_car_linkage",
    description="full car on four double wishbone or MacPherson corners from hardpoints",
    parameters=PARAMETERS,
    defaults={k: v for k, v in full_car.KIND.defaults.items() if k in PARAMETERS},
    required=full_car.KIND.required,
    tyres=tuple(
        Tyre(
            f"{c}_tire",
            f"kt_{c[0]}",
            f"ct_{c[0]}",
            (lambda p: 0.0) if c.startswith("front") else (lambda p: p["a"] + p["b"]),
            track=c.split("_")[1],
        )
        for c in CORNER_NAMES
    ),
    elements={
        "joint": ("heave", "pitch", "roll"),
        "actuator": tuple(f"{c}_tire" for c in CORNER_NAMES),
        "body": (
            "chassis",
            *(f"{c}_mount" for c in CORNER_NAMES),
            *(f"{c}_upright" for c in CORNER_NAMES),
        ),
        "tendon": tuple(f"{c}_spring" for c in CORNER_NAMES),
        "site": ("cg", "seat", "roll_axis"),
    },
    sensors=SENSORS,
    metrics=METRICS,
    extract=extract,
    ride_metrics=ride_metrics,
    body_freq_methods=full_car.BODY_FREQ_METHODS,
    matrices=_no_geometry,
    exact=_no_geometry,
    default_metric="wk_rms_seat_accel",
    signals=SIGNALS,
    plots=PLOTS,
    rig=rig,
    rest=_rest,
    population_axes=full_car.KIND.population_axes,
    corners=CORNERS,
    max_pack=1,
    max_timestep_s=MAX_TIMESTEP_S,
    linkage=True,
    corner_mounts=tuple(f"{c}_" for c in CORNER_NAMES),
    mirrored=tuple(f"{c}_" for c in CORNER_NAMES if c.endswith("right")),
    geometry=with_hardpoints,
)
