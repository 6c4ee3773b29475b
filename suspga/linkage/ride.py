"""A quarter car whose wheel a linkage carries: the body on its vertical slide joint (as
the slide-joint cars), the corner's arms, upright and tie rod under it
(``mjcf.add_corner``), the spring and damper a spatial tendon between their hardpoints
(so the wheel rate and damping follow the geometry), the tyre a vertical force at the
wheel centre, kt (zg - z_w) + ct (zg' - z_w').

Gravity acts, and the spring's free length is solved so that the design position is
the static equilibrium (its preload carries the body). For small motions the car is the
slide-joint quarter car with the wheel rate k MR^2 + F_s dMR/dz and the damping c MR^2
(MR = -dL/dz, the spring's length L against the wheel's travel z, F_s the preload):
the preload's term is the part a slide joint cannot have (:func:`equivalent`). Over a
pothole the geometry's nonlinearity shows: the motion ratio, and so the wheel rate,
change along the travel, and the wheel swings across and cambers as it moves.

Units SI; positions from the design (static) position; travel = body - wheel centre
height change (m, + extension), as the slide-joint quarter car's.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from suspga.config.paths import shipped
from suspga.linkage import mjcf
from suspga.linkage.hardpoints import Hardpoints
from suspga.linkage.kinematics import angles_of
from suspga.sim.equilibrium import static_equilibrium

LINK_MASS_KG = 0.5  # each arm (the tie rod, strut rod and tube half of it)
DRAG = 0.0  # joint damping of the linkage's joints: none (the damper is the strut's)
BASE_MJCF = "quarter_car_linkage/quarter_car_linkage.xml"  # under mjcf/
REST_ITERATIONS = 6  # Newton's, for each trial rest (it converges in three)
POINT_SITE = "hp_"  # a hardpoint's site and sensor: hp_<point>
FULLPHYSICS = mujoco.mjtState.mjSTATE_FULLPHYSICS


@dataclass(frozen=True)
class LinkageCar:
    """A linkage quarter car's numbers.

    Attributes:
        sprung_mass: ms, kg.
        unsprung_mass: mus, kg (the upright with its wheel and brake).
        spring_rate: k, N/m along the spring's line.
        damping: c, N.s/m along the same line.
        tire_stiffness: kt, N/m.
        tire_damping: ct, N.s/m.
        lift_off: the tyre cannot pull (its force, static load included, stays >= 0),
            as the slide-joint cars' ``tire: {lift_off: true}``.
        timestep: s.
    """

    sprung_mass: float = 400.0
    unsprung_mass: float = 40.0
    spring_rate: float = 60000.0
    damping: float = 3000.0
    tire_stiffness: float = 200000.0
    tire_damping: float = 100.0
    lift_off: bool = False
    timestep: float = mjcf.TIMESTEP_S


@dataclass(frozen=True)
class LinkageRide:
    """A linkage quarter car's responses, (n,) each, from static equilibrium.

    Attributes:
        time_s: sample times, s.
        body_accel_mps2: the body's vertical acceleration.
        susp_travel_m: body minus wheel-centre height change, m.
        tire_force_n: the tyre's dynamic force (static load removed), N; with lift-off,
            -static_tire_force_n while the wheel is in the air.
        camber_deg: the wheel's camber (SAE J670, positive top outward).
        wheel_lateral_m: the wheel centre's sideways move, m (+ outward).
        spring_length_m: the spring's length, m.
        closure_m: the largest loop-closure gap over the run, m.
        static_tire_force_n: the tyre's static load, N.
    """

    time_s: np.ndarray
    body_accel_mps2: np.ndarray
    susp_travel_m: np.ndarray
    tire_force_n: np.ndarray
    camber_deg: np.ndarray
    wheel_lateral_m: np.ndarray
    spring_length_m: np.ndarray
    closure_m: float
    static_tire_force_n: float


@dataclass(frozen=True)
class Built:
    """A linkage quarter car's compiled model at rest.

    Attributes:
        model: the model (the spring's free length solved).
        rest_qpos: (nq,) the static equilibrium the runs start from.
        static_n: the tyre's static load, N.
        preload_n: the spring's static force at rest, N (+ compression).
    """

    model: mujoco.MjModel
    rest_qpos: np.ndarray
    static_n: float
    preload_n: float


def spec_of(h: Hardpoints) -> mujoco.MjSpec:
    """The shipped MJCF (``mjcf/quarter_car_linkage/``) with the corner of ``h``
    attached (:func:`attach`)."""
    spec = mujoco.MjSpec.from_string(shipped("mjcf", BASE_MJCF).read_text(encoding="utf-8"))
    attach(spec, h)
    return spec


def attach(spec: mujoco.MjSpec, h: Hardpoints) -> None:
    """Adds the corner of ``h`` under the spec's ``body`` (its frame the hardpoints'):
    arms, upright (with a sphere of the wheel's mass at the wheel centre), tie rod or
    strut, their loop closures at the settings that close them (``mjcf``), the sites
    the MJCF names, a site and a ``framepos`` sensor ``hp_<point>`` on the body that
    carries each hardpoint, and ``tyre_ref`` under the wheel centre."""
    body = spec.body("body")
    mjcf.add_corner(spec, h, body, rig=False, damping=DRAG, mass_kg=LINK_MASS_KG)
    p = h.points
    upright = spec.body("upright")
    upright.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0],
                     pos=p["wheel_centre"] - p["lower_arm_upright"],
                     mass=LinkageCar.unsprung_mass - LINK_MASS_KG)  # fmt: skip
    for name, point in p.items():
        carrier, origin = mjcf.CARRIED.get(name, ("body", None))
        at = point if origin is None else point - p[origin]
        spec.body(carrier).add_site(name=POINT_SITE + name, pos=at)
        spec.add_sensor(name=POINT_SITE + name, type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=POINT_SITE + name)  # fmt: skip
    spec.site("tyre_ref").pos = p["wheel_centre"]


def rest(model: mujoco.MjModel, prefix: str = "") -> None:
    """Places a design's rest at its design position, in place: ``tyre_ref`` raised
    above the wheel centre by the static load over kt (the tyre carries the car there
    with the road at the datum and no control), and the spring's free length that
    holds the arms there (:func:`_free_length`, then a secant step on the rest's
    spring length: two trial rests by Newton's method)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    weight = float(model.body_subtreemass[model.body(prefix + "body").id] * -model.opt.gravity[2])
    tyre = model.actuator(prefix + "tire").id
    kt = -float(model.actuator_biasprm[tyre, 1])
    centre = float(data.site(prefix + "wheel_centre").xpos[2])
    model.site_pos[model.site(prefix + "tyre_ref").id, 2] = centre + weight / kt
    spring = model.tendon(prefix + "spring").id
    free = _free_length(model, data, prefix)
    mujoco.mj_forward(model, data)  # at the design position (qpos0)
    design = float(data.ten_length[spring])

    def short(length: float) -> float:
        """How much longer the spring is at rest than at design, for a free length."""
        model.tendon_lengthspring[spring] = length
        eq = static_equilibrium(model, data, max_iter=REST_ITERATIONS)
        mujoco.mj_setState(model, data, eq.state, FULLPHYSICS)
        mujoco.mj_fwdPosition(model, data)
        return float(data.ten_length[spring]) - design

    # the loops' soft closures leave the rest a little off the design (the strut's by
    # 0.7 mm of spring): a secant step on the free length puts it back (to ~1e-8 m)
    g0 = short(free)
    g1 = short(free - g0)
    if g1 != g0:
        free = free - g0 - g1 * (-g0) / (g1 - g0)
    model.tendon_lengthspring[spring] = free


def _free_length(model: mujoco.MjModel, data: mujoco.MjData, prefix: str) -> float:
    """The spring's free length (m) that holds the design position at rest: the lower
    arm's angular acceleration there (the mechanism's one freedom relative to the
    body) is affine in it."""
    arm = model.joint(prefix + "lower_arm_joint").dofadr[0]
    spring = model.tendon(prefix + "spring").id
    data.qpos[:] = model.qpos0
    data.qvel[:] = 0.0
    data.ctrl[:] = 0.0

    def acceleration(free: float) -> float:
        model.tendon_lengthspring[spring] = free
        mujoco.mj_forward(model, data)
        return float(data.qacc[arm])

    mujoco.mj_forward(model, data)
    design = float(data.ten_length[spring])
    a0, a1 = acceleration(design), acceleration(design + 0.01)
    return design - a0 * 0.01 / (a1 - a0)


def build(h: Hardpoints, car: LinkageCar) -> Built:
    """The car's model and its static equilibrium (:func:`rest`, then
    ``sim.equilibrium``: the loops' equality constraints give a little under the load)."""
    from suspga.sim.model import write_parameters  # (the simulator builds with this module)
    from suspga.vehicles import KINDS

    spec = spec_of(h)
    spec.option.timestep = car.timestep
    model = spec.compile()
    spring, tyre = model.tendon("spring").id, model.actuator("tire").id
    if car.lift_off:
        model.actuator_forcelimited[tyre] = 1
        model.actuator_forcerange[tyre] = [0.0, np.inf]
    values = {"ks": car.spring_rate, "cs": car.damping, "kt": car.tire_stiffness,
              "ct": car.tire_damping, "ms": car.sprung_mass, "mus": car.unsprung_mass}  # fmt: skip
    write_parameters(model, KINDS["quarter_car_linkage"], values)  # and the kind's rest
    eq = static_equilibrium(model)
    static = float(eq.actuator_forces_n[tyre])
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, eq.state, FULLPHYSICS)
    mujoco.mj_forward(model, data)
    free = float(model.tendon_lengthspring[spring, 0])
    return Built(model, eq.qpos, static, car.spring_rate * (free - float(data.ten_length[spring])))


def masses(built: Built) -> tuple[float, float, float]:
    """The car's inertia against (body height, travel s = wheel - body height) at
    rest: (every part's mass, the wheel's effective mass m_w, their coupling m_c), kg:
    kinetic energy = 1/2 (M z_b'^2 + 2 m_c z_b' s' + m_w s'^2). A slide-joint quarter
    car has m_c = m_w = its unsprung mass; a linkage's arms make them differ a little.
    The wheel's motion is the least-energy one that keeps the loops closed and moves
    the wheel centre at unit vertical speed relative to the body."""
    model = built.model
    data = mujoco.MjData(model)
    data.qpos[:] = built.rest_qpos
    mujoco.mj_forward(model, data)
    nv = model.nv
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)
    closed = data.efc_J[: data.nefc * nv].reshape(data.nefc, nv)
    jacp = np.zeros((3, nv))
    mujoco.mj_jacSite(model, data, jacp, None, model.site("wheel_centre").id)
    heave = np.zeros(nv)
    heave[model.joint("heave").dofadr[0]] = 1.0
    a = np.vstack([closed, heave, jacp[2] - heave])
    b = np.zeros(len(a))
    b[-1] = 1.0
    kkt = np.block([[mass, a.T], [a, np.zeros((len(a), len(a)))]])
    v = np.linalg.lstsq(kkt, np.r_[np.zeros(nv), b], rcond=None)[0][:nv]
    return float(np.sum(model.body_mass)), float(v @ mass @ v), float(heave @ mass @ v)


def run(
    h: Hardpoints, car: LinkageCar, elevation_m: np.ndarray, velocity_mps: np.ndarray
) -> LinkageRide:
    """The car over a road's elevation zg and its rate zg' (n,) sampled at every
    timestep, from its static equilibrium (:func:`build`); each step's tyre command
    from the road at its start (as the slide-joint cars' rollouts)."""
    built = build(h, car)
    model, static = built.model, built.static_n
    data = mujoco.MjData(model)
    data.qpos[:] = built.rest_qpos
    mujoco.mj_forward(model, data)
    kt, ct = car.tire_stiffness, car.tire_damping
    n = len(elevation_m)
    out = np.zeros((6, n))
    closure = 0.0
    heave = model.joint("heave")
    body0 = float(data.qpos[heave.qposadr[0]])
    centre0 = data.site("wheel_centre").xpos.copy()
    for k in range(n):
        data.ctrl[0] = kt * elevation_m[k] + ct * velocity_mps[k]
        mujoco.mj_step1(model, data)
        centre = data.site("wheel_centre").xpos
        spin = data.site("spin").xpos - centre
        camber = angles_of(spin / np.linalg.norm(spin), np.array([0.0, 0.0, 1.0]), h.side)[0]
        out[1, k] = (data.qpos[heave.qposadr[0]] - body0) - (centre[2] - centre0[2])
        out[3, k] = camber
        out[4, k] = h.side * (centre[1] - centre0[1])
        out[5, k] = data.ten_length[0]
        closure = max(closure, mjcf.closure(data, h))
        mujoco.mj_step2(model, data)
        out[0, k] = data.qacc[heave.dofadr[0]]
        out[2, k] = data.actuator_force[0] - static
    return LinkageRide(
        time_s=np.arange(n) * car.timestep,
        body_accel_mps2=out[0],
        susp_travel_m=out[1],
        tire_force_n=out[2],
        camber_deg=out[3],
        wheel_lateral_m=out[4],
        spring_length_m=out[5],
        closure_m=closure,
        static_tire_force_n=static,
    )
