"""The full car: body heave, pitch and roll over four wheels, anti-roll bars across
each axle, each side's wheels on their own path of a two-track road.

MJCF: ``mjcf/full_car/`` (``chassis`` with joints ``heave``, ``pitch``, ``roll``;
wheels on ``front_left_suspension`` ... ``rear_right_suspension``; tyres
``tire_front_left`` ...; tendons ``front_anti_roll_bar``, ``rear_anti_roll_bar``).
Pitch is positive nose down, roll positive left side up: a body point (x, y) from the
CG (x forward, y to the left) moves z - x*theta + y*phi. Travel is the suspension's
extension. Left tyres run the road's left path, right tyres its right one (a one-track
road: both alike); the rear wheels run a + b behind the front ones.

Per-axle parameters (``ks_f``, ``cs_f``, ``kt_f``, ``mus_f``...) are per wheel and set
the axle's left and right wheels alike; an anti-roll bar's rate ``karb_f`` (N/m)
resists the difference of the two sides' travel: force karb (x_left - x_right) on the
left wheel, its opposite on the right. Axle roll stiffness (N.m/rad) is therefore
ks t^2 / 2 + karb t^2 for track t.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import numpy as np
from scipy import linalg

from suspga.ride import comfort
from suspga.ride import statistics as st
from suspga.vehicles import half_car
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
    tendon_stiffness,
)
from suspga.vehicles.components import Corner, preload_springs, sensor_fields

AXLES = ("front", "rear")
SIDES = ("left", "right")
CORNER_NAMES = tuple(f"{axle}_{side}" for axle in AXLES for side in SIDES)  # actuator order


def _axle(axle: str) -> tuple[Parameter, ...]:
    """One axle's per-wheel parameters, written to its left and right wheels alike
    (names end _f / _r)."""
    s = axle[0]
    left, right = f"{axle}_left", f"{axle}_right"

    def both(make: Callable[[str], object], sign: float = 1.0) -> dict[str, object]:
        return {"field": make(left), "sign": sign, "also": ((make(right), sign),)}

    return (
        Parameter(f"ks_{s}", f"{axle}_suspension_stiffness", "N/m",
                  f"{axle} suspension stiffness, per wheel",
                  **both(lambda c: joint_stiffness(f"{c}_suspension"))),
        Parameter(f"cs_{s}", f"{axle}_suspension_damping", "N.s/m",
                  f"{axle} suspension damping, per wheel",
                  **both(lambda c: joint_damping(f"{c}_suspension"))),
        Parameter(f"kt_{s}", f"{axle}_tire_stiffness", "N/m", f"{axle} tyre stiffness",
                  **both(lambda c: actuator_bias(f"tire_{c}", 1), -1.0)),
        Parameter(f"ct_{s}", f"{axle}_tire_damping", "N.s/m", f"{axle} tyre damping",
                  **both(lambda c: actuator_bias(f"tire_{c}", 2), -1.0)),
        Parameter(f"mus_{s}", f"{axle}_unsprung_mass", "kg", f"{axle} unsprung mass, per wheel",
                  structural=True, **both(lambda c: body_mass(f"{c}_unsprung"))),
        Parameter(f"t{s}", f"{axle}_track", "m", f"{axle} track width (wheel centre to centre)",
                  body_pos(f"{axle}_left_unsprung", 1), 0.5,
                  also=((body_pos(f"{axle}_right_unsprung", 1), -0.5),), structural=True),
        Parameter(f"karb_{s}", f"{axle}_anti_roll_bar", "N/m",
                  f"{axle} anti-roll bar rate (per m of left-right travel difference)",
                  tendon_stiffness(f"{axle}_anti_roll_bar"), may_be_zero=True),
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
        "ix", "roll_inertia", "kg.m^2", "body roll inertia about the CG",
        body_inertia("chassis", 0), structural=True,
    ),
    Parameter(
        "a", "cg_to_front", "m", "CG to front axle", body_pos("front_left_unsprung", 0),
        also=((body_pos("front_right_unsprung", 0), 1.0),), structural=True,
    ),
    Parameter(
        "b", "cg_to_rear", "m", "CG to rear axle", body_pos("rear_left_unsprung", 0), -1.0,
        also=((body_pos("rear_right_unsprung", 0), -1.0),), structural=True,
    ),
    Parameter(
        "xs", "seat_position", "m", "seat point ahead of the CG (behind: negative)",
        site_pos("seat", 0), signed=True,
    ),
    Parameter(
        "ys", "seat_lateral_position", "m", "seat point left of the CG (right: negative)",
        site_pos("seat", 1), signed=True,
    ),
    Parameter(
        "hr", "cg_above_roll_axis", "m",
        "CG height above the roll axis (the roll moment arm in cornering)",
        site_pos("roll_axis", 2), -1.0,
    ),
    *_axle("front"),
    *_axle("rear"),
)  # fmt: skip


def _corner_xy(p: Mapping[str, float], corner: str) -> tuple[float, float]:
    """A corner's position from the CG (x forward, y left), m."""
    axle, side = corner.split("_")
    x = p["a"] if axle == "front" else -p["b"]
    half = p[f"t{axle[0]}"] / 2.0
    return x, half if side == "left" else -half


METRICS: dict[str, str] = {
    "max_abs_heave_accel": "m/s^2",
    "rms_heave_accel": "m/s^2",
    "mean_abs_heave_disp": "m",
    "max_abs_pitch_accel": "rad/s^2",
    "rms_pitch_accel": "rad/s^2",
    "max_abs_pitch": "rad",
    "max_abs_roll_accel": "rad/s^2",
    "rms_roll_accel": "rad/s^2",
    "max_abs_roll": "rad",
    "rms_roll": "rad",
    "max_abs_seat_accel": "m/s^2",
    "rms_seat_accel": "m/s^2",
    "wk_rms_seat_accel": "m/s^2",
    "vdv_seat": "m/s^1.75",
    "we_rms_seat_roll_accel": "rad/s^2",
    **{f"max_abs_{c}_travel": "m" for c in CORNER_NAMES},
    **{f"rms_{c}_travel": "m" for c in CORNER_NAMES},
    **{f"rms_{c}_dynamic_tire_load_ratio": "-" for c in CORNER_NAMES},
    "max_abs_travel": "m",
    "max_rms_dynamic_tire_load_ratio": "-",
    "max_abs_front_load_transfer": "-",
    "rms_front_load_transfer": "-",
    "max_abs_rear_load_transfer": "-",
    "rms_rear_load_transfer": "-",
    "roll_gradient_rad_per_g": "rad/g",
    "body_freq_hz": "Hz",
    "pitch_freq_hz": "Hz",
    "roll_freq_hz": "Hz",
}
BODY_FREQ_METHODS = ("spring", "ride_rate", "modal")


def _optional(name: str) -> tuple[str, type, dataclasses.Field]:
    return (name, np.ndarray | None, dataclasses.field(default=None))


COMPONENT_FIELDS = (
    "susp_velocity_mps", "tire_load_n", "damper_force_n", "spring_force_n", "stop_force_n"
)  # fmt: skip

FullCarResponses = dataclasses.make_dataclass(
    "FullCarResponses",
    [
        ("time_s", np.ndarray),
        ("timestep_s", float),
        ("heave_m", np.ndarray),
        ("pitch_rad", np.ndarray),
        ("roll_rad", np.ndarray),
        ("heave_accel_mps2", np.ndarray),
        ("pitch_accel_radps2", np.ndarray),
        ("roll_accel_radps2", np.ndarray),
        ("seat_accel_mps2", np.ndarray),
        *((f"{c}_wheel_disp_m", np.ndarray) for c in CORNER_NAMES),
        *((f"{c}_travel_m", np.ndarray) for c in CORNER_NAMES),
        *((f"{c}_tire_force_n", np.ndarray) for c in CORNER_NAMES),
        ("static_tire_force_n", np.ndarray),
        ("failure", tuple),
        *(_optional(f"{c}_{f}") for c in CORNER_NAMES for f in COMPONENT_FIELDS),
    ],
    bases=(BatchRows,),
    frozen=True,
)
FullCarResponses.__module__ = __name__  # pickles (a Dask worker's results) by this module
FullCarResponses.__doc__ = """Full-car responses, (n, nstep) each, from static equilibrium.

Attributes:
    time_s: (nstep,) sample times, s.
    timestep_s: dt, s.
    heave_m: CG displacement z, m.
    pitch_rad, roll_rad: pitch (nose down) and roll (left side up) angles, rad.
    heave_accel_mps2: CG vertical acceleration, m/s^2.
    pitch_accel_radps2, roll_accel_radps2: angular accelerations, rad/s^2.
    seat_accel_mps2: vertical acceleration at the seat point (xs, ys), m/s^2.
    <corner>_wheel_disp_m: wheel (contact point) displacement, m, for corner in
        front_left, front_right, rear_left, rear_right.
    <corner>_travel_m: suspension travel, m: the extension (the body point above
        the wheel minus the wheel), as the exact reference has it.
    <corner>_tire_force_n: tyre force change from the static load, N.
    static_tire_force_n: (n, 4) static tyre loads in corner order, N.
    failure: per design, ``None`` or why its rollout is not usable.
    <corner>_susp_velocity_mps, _tire_load_n, _damper_force_n, _spring_force_n,
        _stop_force_n: a corner with nonlinear components' extension rate (m/s),
        total tyre force, damper, spring and stop forces (N), else None.
"""


def one_design(
    params: Mapping[str, float],
    time_s: np.ndarray,
    q: np.ndarray,
    acc: np.ndarray,
    tyre_load: np.ndarray,
    static: np.ndarray,
    extension: np.ndarray,
    rate: np.ndarray,
    **extra: np.ndarray,
) -> FullCarResponses:
    """One design's responses from a reference's coordinates and their accelerations
    (nstep, 7: z, theta, phi, the four wheels), total tyre loads (nstep, 4, N), static
    loads (1, 4, N), and each corner's extension and its rate (nstep, 4); ``extra``:
    further fields, (1, nstep) each."""
    out: dict[str, np.ndarray] = {}
    for i, name in enumerate(CORNER_NAMES):
        out[f"{name}_wheel_disp_m"] = q[None, :, 3 + i]
        out[f"{name}_travel_m"] = extension[None, :, i]
        out[f"{name}_tire_force_n"] = (tyre_load[:, i] - static[0, i])[None]
        out[f"{name}_susp_velocity_mps"] = rate[None, :, i]
        out[f"{name}_tire_load_n"] = tyre_load[None, :, i]
    return FullCarResponses(
        time_s=np.asarray(time_s),
        timestep_s=float(time_s[1] - time_s[0]),
        heave_m=q[None, :, 0],
        pitch_rad=q[None, :, 1],
        roll_rad=q[None, :, 2],
        heave_accel_mps2=acc[None, :, 0],
        pitch_accel_radps2=acc[None, :, 1],
        roll_accel_radps2=acc[None, :, 2],
        seat_accel_mps2=(acc[:, 0] - params["xs"] * acc[:, 1] + params["ys"] * acc[:, 2])[None],
        **out,
        **extra,
        static_tire_force_n=static,
        failure=(None,),
    )


def body_fields(r: Readout) -> dict[str, np.ndarray]:
    """The body's responses from the chassis's sensors (``cg_pos``, ``cg_vel``,
    ``pitch_angle``, ``pitch_rate``, ``roll_angle``, ``roll_rate``, ``seat_vel``):
    heave, pitch, roll, their accelerations and the seat's, (n, nstep) each, with the
    sample times."""
    return {
        "time_s": r.time_s,
        "timestep_s": r.timestep_s,
        "heave_m": r.change("cg_pos", 2),
        "pitch_rad": r.change("pitch_angle"),
        "roll_rad": r.change("roll_angle"),
        "heave_accel_mps2": r.rate("cg_vel", 2),
        "pitch_accel_radps2": r.rate("pitch_rate"),
        "roll_accel_radps2": r.rate("roll_rate"),
        "seat_accel_mps2": r.rate("seat_vel", 2),
    }


def extract(r: Readout) -> FullCarResponses:
    """Responses from the MJCF's sensors."""
    static = r.static_force_n
    per_corner: dict[str, np.ndarray] = {}
    for i, c in enumerate(CORNER_NAMES):
        per_corner[f"{c}_wheel_disp_m"] = r.change(f"{c}_wheel_pos", 2)
        # the joint coordinate is the wheel relative to the body: travel is minus it
        per_corner[f"{c}_travel_m"] = -r.change(f"{c}_travel")
        per_corner[f"{c}_tire_force_n"] = r.value(f"tire_{c}_force") - static[:, i : i + 1]
    return FullCarResponses(
        **body_fields(r),
        **per_corner,
        static_tire_force_n=static,
        failure=r.failure,
        **sensor_fields(r, CORNERS),
    )


def _spring_share(p: Mapping[str, float], corner: str) -> float:
    """The static force in a corner's spring: its share of the body's weight, N."""
    share = p["b"] if corner.startswith("front") else p["a"]
    return p["ms"] * GRAVITY_MPS2 * share / (p["a"] + p["b"]) / 2.0


def _corner(name: str, index: int) -> Corner:
    """A wheel's corner: nested in the body (joint coordinate = compression), its spring
    preloaded to rest at 0 (:func:`level_ride_height`)."""

    def responses(r: FullCarResponses) -> tuple[np.ndarray, ...]:
        return (
            getattr(r, f"{name}_travel_m"),
            getattr(r, f"{name}_susp_velocity_mps"),
            getattr(r, f"{name}_tire_load_n"),
            r.static_tire_force_n[:, index],
        )

    return Corner(
        f"{name}_",
        f"{name}_suspension",
        f"tire_{name}",
        f"ks_{name[0]}",
        f"cs_{name[0]}",
        lambda p: _spring_share(p, name),
        responses,
        tuple(f"{name}_{f}" for f in COMPONENT_FIELDS),
        index=index,
        sign=-1.0,
        preloaded=True,
        kt=f"kt_{name[0]}",
        ct=f"ct_{name[0]}",
        mus=f"mus_{name[0]}",
    )


CORNERS = tuple(_corner(c, i) for i, c in enumerate(CORNER_NAMES))


def mck(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices (7, 7) of the linear full car.

    Coordinates q = [z, theta, phi, z_fl, z_fr, z_rl, z_rr]: CG heave (m), pitch (rad,
    nose down), roll (rad, left up) and the four wheel heights (m).
    """
    m = np.diag([p["ms"], p["iy"], p["ix"]] + [p[f"mus_{c[0]}"] for c in CORNER_NAMES])
    c = np.zeros((7, 7))
    k = np.zeros((7, 7))
    relative = {}
    for i, corner in enumerate(CORNER_NAMES):
        x, y = _corner_xy(p, corner)
        s = corner[0]
        # suspension: relative displacement d.q = wheel - body point above it
        d = np.zeros(7)
        d[:3] = -1.0, x, -y
        d[3 + i] = 1.0
        relative[corner] = d
        k += p[f"ks_{s}"] * np.outer(d, d)
        c += p[f"cs_{s}"] * np.outer(d, d)
        k[3 + i, 3 + i] += p[f"kt_{s}"]
        c[3 + i, 3 + i] += p[f"ct_{s}"]
    for axle in AXLES:  # the bar: karb (d_left - d_right)^2 / 2
        d = relative[f"{axle}_left"] - relative[f"{axle}_right"]
        k += p[f"karb_{axle[0]}"] * np.outer(d, d)
    return m, c, k


def matrices(p: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State space (A (14, 14), B (14, 8)): x = [q, q'] with q as in :func:`mck`,
    u = [zg_fl, zg_fl', zg_fr, zg_fr', zg_rl, zg_rl', zg_rr, zg_rr'], the road under
    each tyre."""
    m, c, k = mck(p)
    input_k = np.zeros((7, 4))
    input_c = np.zeros((7, 4))
    for i, corner in enumerate(CORNER_NAMES):
        input_k[3 + i, i], input_c[3 + i, i] = p[f"kt_{corner[0]}"], p[f"ct_{corner[0]}"]
    return second_order_state_space(m, c, k, input_k, input_c)


def roll_stiffness(p: Mapping[str, float], axle: str, *, tyres: bool = False) -> float:
    """An axle's roll stiffness, N.m/rad: springs ks t^2 / 2 plus the bar karb t^2, in
    series with the tyres' kt t^2 / 2 when ``tyres``."""
    s = axle[0]
    t = p[f"t{s}"]
    suspension = p[f"ks_{s}"] * t * t / 2.0 + p[f"karb_{s}"] * t * t
    if not tyres:
        return suspension
    tyre = p[f"kt_{s}"] * t * t / 2.0
    return suspension * tyre / (suspension + tyre)


def roll_gradient(p: Mapping[str, float]) -> float:
    """Body roll in steady cornering per g of lateral acceleration, rad/g (Gillespie,
    *Fundamentals of Vehicle Dynamics*, 1992, ch. 8): the roll moment ms a_y hr and the
    body's weight shifted by the roll, ms g hr phi, held by both axles' roll
    stiffness (springs and bars in series with the tyres)::

        phi / (a_y / g) = ms g hr / (K_f + K_r - ms g hr)

    A quasi-static handling figure from the parameters (as the body frequencies are);
    the ride model itself rolls about the CG. Infinite when the springs cannot hold
    the body up in roll."""
    moment = p["ms"] * GRAVITY_MPS2 * p["hr"]
    stiffness = sum(roll_stiffness(p, axle, tyres=True) for axle in AXLES)
    return moment / (stiffness - moment) if stiffness > moment else float("inf")


def axle_equivalent(p: Mapping[str, float]) -> dict[str, float]:
    """The half car whose axles lump each axle's two wheels: the full car's pitch-plane
    twin (per-axle rates and masses doubled)."""
    out = {k: p[k] for k in ("ms", "iy", "a", "b", "xs")}
    for s in "fr":
        for name in ("ks", "cs", "kt", "ct", "mus"):
            out[f"{name}_{s}"] = 2.0 * p[f"{name}_{s}"]
    return out


def body_modes_hz(
    params: Sequence[Mapping[str, float]], method: str = "spring"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Heave, pitch and roll natural frequencies of the body, Hz, per design.

    ``spring``: heave and pitch of the body on its springs (the half-car twin's,
    :func:`~suspga.vehicles.half_car.body_modes_hz`), roll sqrt(K_roll / ix) with the
    springs and bars; ``ride_rate``: each in series with the tyres; ``modal``: the three
    body-dominated modes of the undamped 7-DOF car (the roll mode is the one whose
    shape moves roll most; a left-right symmetric car's roll decouples).

    Returns:
        (heave (n,), pitch (n,), roll (n,)) frequencies, Hz.
    """
    if method in ("spring", "ride_rate"):
        heave, pitch = half_car.body_modes_hz([axle_equivalent(p) for p in params], method)
        tyres = method == "ride_rate"
        roll = np.array(
            [
                np.sqrt(sum(roll_stiffness(p, a, tyres=tyres) for a in AXLES) / p["ix"])
                / (2 * np.pi)
                for p in params
            ]
        )
        return heave, pitch, roll
    if method != "modal":
        raise ValueError(f"unknown body frequency method {method!r}")
    heave, pitch, roll = [], [], []
    for p in params:
        m, _, k = mck(p)
        omega2, shapes = linalg.eigh(k, m)
        omega2, shapes = omega2[:3], shapes[:, :3]  # the body modes are the three lowest
        # roll's share of each mode's kinetic energy picks the roll mode
        energy = shapes[:3] ** 2 * np.diag(m)[:3, None]
        i_roll = int(np.argmax(energy[2] / energy.sum(axis=0)))
        rest = [i for i in range(3) if i != i_roll]
        node = np.abs(shapes[0, rest]) / np.maximum(np.abs(shapes[1, rest]), 1e-300)
        i_pitch = rest[int(np.argmin(node))]
        i_heave = rest[0] if rest[1] == i_pitch else rest[1]
        heave.append(np.sqrt(omega2[i_heave]) / (2 * np.pi))
        pitch.append(np.sqrt(omega2[i_pitch]) / (2 * np.pi))
        roll.append(np.sqrt(omega2[i_roll]) / (2 * np.pi))
    return np.array(heave), np.array(pitch), np.array(roll)


def load_transfer(r: FullCarResponses, axle: str) -> np.ndarray:
    """An axle's lateral load transfer, (n, nstep): the left tyre's force change minus
    the right's over the axle's static load (-)."""
    i = 0 if axle == "front" else 2
    static = r.static_tire_force_n[:, i] + r.static_tire_force_n[:, i + 1]
    left = getattr(r, f"{axle}_left_tire_force_n")
    right = getattr(r, f"{axle}_right_tire_force_n")
    return (left - right) / static[:, None]


def ride_metrics(
    responses: FullCarResponses,
    params: Sequence[Mapping[str, float]],
    *,
    body_freq: str = "spring",
) -> dict[str, np.ndarray]:
    """All full-car metrics of a batch (see :data:`METRICS`), (n,) each; NaN for failed
    designs. ``body_freq`` picks the method of :func:`body_modes_hz`."""
    r = responses
    wk_rms, vdv, _ = st.vertical_comfort(r.seat_accel_mps2, r.timestep_s)
    we_roll = comfort.weight(r.roll_accel_radps2, 1.0 / r.timestep_s, comfort.WE)
    heave, pitch, roll = body_modes_hz(params, body_freq)
    out = {
        "max_abs_heave_accel": st.max_abs(r.heave_accel_mps2),
        "rms_heave_accel": st.rms(r.heave_accel_mps2),
        "mean_abs_heave_disp": st.mean_abs(r.heave_m),
        "max_abs_pitch_accel": st.max_abs(r.pitch_accel_radps2),
        "rms_pitch_accel": st.rms(r.pitch_accel_radps2),
        "max_abs_pitch": st.max_abs(r.pitch_rad),
        "max_abs_roll_accel": st.max_abs(r.roll_accel_radps2),
        "rms_roll_accel": st.rms(r.roll_accel_radps2),
        "max_abs_roll": st.max_abs(r.roll_rad),
        "rms_roll": st.rms(r.roll_rad),
        "max_abs_seat_accel": st.max_abs(r.seat_accel_mps2),
        "rms_seat_accel": st.rms(r.seat_accel_mps2),
        "wk_rms_seat_accel": wk_rms,
        "vdv_seat": vdv,
        "we_rms_seat_roll_accel": st.rms(we_roll),
    }
    for i, c in enumerate(CORNER_NAMES):
        travel = getattr(r, f"{c}_travel_m")
        out[f"max_abs_{c}_travel"] = st.max_abs(travel)
        out[f"rms_{c}_travel"] = st.rms(travel)
        ratio = getattr(r, f"{c}_tire_force_n") / r.static_tire_force_n[:, i : i + 1]
        out[f"rms_{c}_dynamic_tire_load_ratio"] = st.rms(ratio)
    out["max_abs_travel"] = np.max([out[f"max_abs_{c}_travel"] for c in CORNER_NAMES], axis=0)
    out["max_rms_dynamic_tire_load_ratio"] = np.max(
        [out[f"rms_{c}_dynamic_tire_load_ratio"] for c in CORNER_NAMES], axis=0
    )
    for axle in AXLES:
        transfer = load_transfer(r, axle)
        out[f"max_abs_{axle}_load_transfer"] = st.max_abs(transfer)
        out[f"rms_{axle}_load_transfer"] = st.rms(transfer)
    out["roll_gradient_rad_per_g"] = np.array([roll_gradient(p) for p in params])
    out |= {"body_freq_hz": heave, "pitch_freq_hz": pitch, "roll_freq_hz": roll}
    return st.blank_failed({name: out[name] for name in METRICS}, r.failure)


def exact(
    params: Sequence[Mapping[str, float]], road_behind: Callable[..., object]
) -> FullCarResponses:
    """Exact responses of linear full cars, from static equilibrium.

    Args:
        params: per design, the full car's parameters (:data:`PARAMETERS`).
        road_behind: (distance behind the front wheels (m), wheel path ``left`` or
            ``right``) -> that wheel's road input; the rear wheels run a + b behind.
    """
    first = road_behind(0.0, "left")
    t = first.time_s
    rows = []
    for p in params:
        inputs = [
            road_behind(0.0 if c.startswith("front") else p["a"] + p["b"], c.split("_")[1])
            for c in CORNER_NAMES
        ]
        u = np.column_stack([col for w in inputs for col in (w.elevation_m, w.velocity_mps)])
        x, xdot = linear_run(*matrices(p), u, t)
        z, theta, phi = x[:, 0], x[:, 1], x[:, 2]
        zdd, thdd, phdd = xdot[:, 7], xdot[:, 8], xdot[:, 9]
        row = {
            "heave_m": z,
            "pitch_rad": theta,
            "roll_rad": phi,
            "heave_accel_mps2": zdd,
            "pitch_accel_radps2": thdd,
            "roll_accel_radps2": phdd,
            "seat_accel_mps2": zdd - p["xs"] * thdd + p["ys"] * phdd,
        }
        for i, c in enumerate(CORNER_NAMES):
            cx, cy = _corner_xy(p, c)
            wheel, wheel_rate = x[:, 3 + i], x[:, 10 + i]
            s = c[0]
            row[f"{c}_wheel_disp_m"] = wheel
            row[f"{c}_travel_m"] = (z - cx * theta + cy * phi) - wheel
            row[f"{c}_tire_force_n"] = p[f"kt_{s}"] * (u[:, 2 * i] - wheel) + p[f"ct_{s}"] * (
                u[:, 2 * i + 1] - wheel_rate
            )
        rows.append(row)
    static = [
        [_spring_share(p, c) + p[f"mus_{c[0]}"] * GRAVITY_MPS2 for c in CORNER_NAMES]
        for p in params
    ]
    return FullCarResponses(
        time_s=t,
        timestep_s=first.timestep_s,
        **{name: np.array([row[name] for row in rows]) for name in rows[0]},
        static_tire_force_n=np.array(static),
        failure=(None,) * len(params),
    )


def level_ride_height(model: Model, prefix: str = "") -> None:
    """Preloads the suspension springs so that the car rests at its design ride
    height: suspension joints at zero, wheels level with the CG, body level (each
    spring carries half its axle's share of the body's weight; see
    :func:`~suspga.vehicles.half_car.level_ride_height` for why)."""
    values = {name: PARAMETERS[name].read(model, prefix) for name in ("ms", "a", "b")}
    preload_springs(model, prefix, CORNERS, values)


SIGNALS = (
    Signal("heave", "heave_m", "m", "heave z"),
    Signal("pitch", "pitch_rad", "rad", "pitch (nose down)"),
    Signal("roll", "roll_rad", "rad", "roll (left side up)"),
    Signal("heave_acc", "heave_accel_mps2", "m/s^2", "CG acceleration"),
    Signal("pitch_acc", "pitch_accel_radps2", "rad/s^2", "pitch acceleration"),
    Signal("roll_acc", "roll_accel_radps2", "rad/s^2", "roll acceleration"),
    Signal("seat_acc", "seat_accel_mps2", "m/s^2", "seat acceleration"),
    *(Signal(f"{c}_travel", f"{c}_travel_m", "m", f"{c.replace('_', ' ')} travel")
      for c in CORNER_NAMES),
    *(Signal(f"{c}_tire_force", f"{c}_tire_force_n", "N",
             f"{c.replace('_', ' ')} tyre force change") for c in CORNER_NAMES),
)  # fmt: skip
PLOTS = (
    Plot("heave", "Heave of the CG (m)", ("heave",), road=True, group="Body"),
    Plot("attitude", "Pitch (nose down) and roll (left up) (rad)", ("pitch", "roll"),
         group="Body"),
    Plot("acceleration", "Seat and CG vertical acceleration (m/s^2)", ("seat_acc", "heave_acc")),
    Plot("angular_acceleration", "Pitch and roll acceleration (rad/s^2)",
         ("pitch_acc", "roll_acc")),
    Plot("travel", "Suspension travel per corner (m)", tuple(f"{c}_travel" for c in CORNER_NAMES),
         group="Corners"),
    Plot("tire_force", "Tyre force change per corner (N)",
         tuple(f"{c}_tire_force" for c in CORNER_NAMES), group="Corners"),
)  # fmt: skip

BODY_HEIGHT_M = 0.35
BODY_BOTTOM_M = 0.65  # the body's underside above the CG, as drawn: clear of the wheels


def rig(
    responses: FullCarResponses, index: int, params: Mapping[str, float], x_m: np.ndarray
) -> Rig:
    """The replay: the body heaving, pitching and rolling over its four wheels (the
    front axle at x)."""
    a, b = float(params["a"]), float(params["b"])
    pitch, roll = responses.pitch_rad[index], responses.roll_rad[index]
    body_z = WHEEL_RADIUS_M + responses.heave_m[index]  # the CG level with the wheels
    wheels, springs, lateral = [], [], {}
    for c in CORNER_NAMES:
        cx, cy = _corner_xy(params, c)
        x = x_m + (0.0 if c.startswith("front") else -(a + b))
        z_wheel = WHEEL_RADIUS_M + getattr(responses, f"{c}_wheel_disp_m")[index]
        wheels.append((f"{c}_wheel", x, z_wheel))
        lateral[f"{c}_wheel"] = cy
        # the spring's top: the body's underside above the wheel
        top = body_z + BODY_BOTTOM_M * np.cos(pitch) * np.cos(roll) - cx * np.sin(pitch)
        top = top + cy * np.sin(roll)
        springs.append(Spring(x, z_wheel + WHEEL_RADIUS_M, top, y=cy))  # above the wheel
    width = max(float(params["tf"]), float(params["tr"])) + 0.1
    body = Box(
        "body",
        (a + b + 1.4, width, BODY_HEIGHT_M),
        BODY_BOTTOM_M,
        x_m - a,
        body_z,
        pitch,
        roll=roll,
    )
    return Rig(
        boxes=(body,),
        wheels=tuple(wheels),
        springs=tuple(springs),
        wheel_y=lateral,
        tracks={"left": float(params["tf"]) / 2.0, "right": -float(params["tf"]) / 2.0},
    )


KIND = Kind(
    name="full_car",
    description="full car: body heave, pitch and roll over four wheels, anti-roll bars",
    parameters=PARAMETERS,
    # a mid-size passenger car (per wheel)
    defaults={
        "ms": 1400.0,
        "iy": 2100.0,
        "ix": 500.0,
        "a": 1.2,
        "b": 1.5,
        "tf": 1.56,
        "tr": 1.56,
        "xs": 0.1,
        "ys": 0.35,
        "hr": 0.5,
        "mus_f": 40.0,
        "mus_r": 35.0,
        "kt_f": 200000.0,
        "kt_r": 200000.0,
        "ct_f": 100.0,
        "ct_r": 100.0,
        "karb_f": 0.0,
        "karb_r": 0.0,
    },
    required=("ks_f", "cs_f", "ks_r", "cs_r"),
    tyres=tuple(
        Tyre(
            f"tire_{c}",
            f"kt_{c[0]}",
            f"ct_{c[0]}",
            (lambda p: 0.0) if c.startswith("front") else (lambda p: p["a"] + p["b"]),
            track=c.split("_")[1],
        )
        for c in CORNER_NAMES
    ),
    elements={
        "joint": ("heave", "pitch", "roll", *(f"{c}_suspension" for c in CORNER_NAMES)),
        "actuator": tuple(f"tire_{c}" for c in CORNER_NAMES),
        "body": ("chassis", *(f"{c}_unsprung" for c in CORNER_NAMES)),
        "site": ("cg", "seat", "roll_axis", "road", *(f"{c}_contact" for c in CORNER_NAMES)),
        "tendon": ("front_anti_roll_bar", "rear_anti_roll_bar"),
    },
    sensors=(
        "cg_pos",
        "cg_vel",
        "pitch_angle",
        "pitch_rate",
        "roll_angle",
        "roll_rate",
        "seat_vel",
        *(f"{c}_travel" for c in CORNER_NAMES),
        *(f"{c}_wheel_pos" for c in CORNER_NAMES),
        *(f"tire_{c}_force" for c in CORNER_NAMES),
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
    population_axes=("wk_rms_seat_accel", "max_rms_dynamic_tire_load_ratio"),
    corners=CORNERS,
    # larger packs of this 7-DOF car lose most of the gain (benchmarks/bench_full_car.py)
    max_pack=10,
)
