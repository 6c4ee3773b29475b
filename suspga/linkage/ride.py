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

from collections.abc import Sequence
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
REST_STEP_M = 1e-4  # the rest's finite differences (it is affine to ~1e-9 m over this)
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


def attach(spec: mujoco.MjSpec, h: Hardpoints, prefix: str = "") -> None:
    """Adds the corner of ``h``: arms, upright (with a sphere of the wheel's mass at the
    wheel centre), tie rod or strut, their loop closures at the settings that close
    them (``mjcf``), the sites the MJCF names, a site and a ``framepos`` sensor
    ``hp_<point>`` on the body that carries each hardpoint (the replay's arms), and
    ``tyre_ref`` under the wheel centre. Without ``prefix``: under the spec's
    ``body``, its frame the hardpoints'. With one (``front_``): under the spec's
    ``<prefix>mount``, the wheel centre at the mount's x and height, every name the
    corner adds prefixed (MjSpec ``attach_body``)."""
    p = h.points
    if not prefix:
        _corner(spec, h, spec.body("body"), "body")
        spec.site("tyre_ref").pos = p["wheel_centre"]
        return
    child = mujoco.MjSpec()
    carrier = child.worldbody.add_body(name="corner")
    _corner(child, h, carrier, "corner")
    mount = spec.body(prefix + "mount")
    centre = p["wheel_centre"]
    frame = mount.add_frame(pos=[-centre[0], 0.0, -centre[2]])
    frame.attach_body(carrier, prefix, "")
    spec.site(prefix + "tyre_ref").pos = [mount.pos[0], centre[1], 0.0]
    axle = spec.site(prefix + "axle")  # the body's point over the wheel centre
    if axle is not None:
        axle.pos = [0.0, centre[1], 0.0]


def _corner(spec: mujoco.MjSpec, h: Hardpoints, chassis, chassis_name: str) -> None:
    """The corner's bodies, sites and point sensors under ``chassis`` (named
    ``chassis_name``)."""
    mjcf.add_corner(spec, h, chassis, rig=False, damping=DRAG, mass_kg=LINK_MASS_KG)
    p = h.points
    upright = spec.body("upright")
    upright.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0],
                     pos=p["wheel_centre"] - p["lower_arm_upright"],
                     mass=LinkageCar.unsprung_mass - LINK_MASS_KG)  # fmt: skip
    for name, point in p.items():
        carrier, origin = mjcf.CARRIED.get(name, (chassis_name, None))
        at = point if origin is None else point - p[origin]
        spec.body(carrier).add_site(name=POINT_SITE + name, pos=at)
        spec.add_sensor(name=POINT_SITE + name, type=mujoco.mjtSensor.mjSENS_FRAMEPOS,
                        objtype=mujoco.mjtObj.mjOBJ_SITE, objname=POINT_SITE + name)  # fmt: skip


def rest(model: mujoco.MjModel, prefix: str = "") -> None:
    """A quarter car's rest at its design position (:func:`rest_at_design`), its
    names prefixed ``prefix`` (a packed copy's)."""
    rest_at_design(model, prefix, ("heave",), ("",))


def rest_at_design(
    model: mujoco.MjModel, prefix: str, body_joints: Sequence[str], corners: Sequence[str]
) -> None:
    """Places a design's rest at its design position, in place: each corner's
    ``tyre_ref`` raised above its wheel centre by its static load over kt (so that the
    tyres carry the car there with the road at the datum and no control) and its
    spring's free length that holds the arms there.

    At the design position every acceleration of the body's joints (``body_joints``)
    and of each corner's lower arm is affine in the tyre references' heights and the
    springs' free lengths: one linear solve, exact for rigid loops (on four tyres one
    freedom is left, the warp: the least-squares solve takes the least change, which
    keeps a left-right symmetric car's rest symmetric). The loops' soft
    closures then leave the rest a little off the design (the strut's spring by
    0.7 mm): one Newton step on the references and free lengths, over trial rests
    (``sim.equilibrium``) for a finite-difference Jacobian, puts the body's joints
    and the springs back on the design, to ~1e-8 m.

    Args:
        model: the compiled model, its parameters written; changed in place.
        prefix: the names' prefix (a packed copy's).
        body_joints: the body's joints (``heave``, ``pitch``).
        corners: each corner's prefix after ``prefix`` (``""`` or ``front_``, ``rear_``).
    """
    names = [prefix + c for c in corners]
    n = len(names)
    data = mujoco.MjData(model)
    refs = [model.site(c + "tyre_ref").id for c in names]
    springs = [model.tendon(c + "spring").id for c in names]
    dofs = [model.joint(prefix + j).dofadr[0] for j in body_joints]
    dofs += [model.joint(c + "lower_arm_joint").dofadr[0] for c in names]
    data.qpos[:] = model.qpos0
    data.qvel[:] = 0.0
    data.ctrl[:] = 0.0
    mujoco.mj_forward(model, data)
    design = data.ten_length[springs].copy()
    guess = np.r_[[data.site(c + "wheel_centre").xpos[2] for c in names], design]

    def place(u: np.ndarray) -> None:
        model.site_pos[refs, 2] = u[:n]
        model.tendon_lengthspring[springs] = u[n:, None]

    def residual(u: np.ndarray) -> np.ndarray:
        place(u)
        mujoco.mj_forward(model, data)
        return data.qacc[dofs].copy()

    r0 = residual(guess)
    step = 0.01
    jac = np.column_stack([(residual(guess + step * e) - r0) / step for e in np.eye(2 * n)])
    # four tyres leave one freedom (the warp): the least change, level for a symmetric car
    u = guess - np.linalg.lstsq(jac, r0, rcond=None)[0]

    joints = [model.joint(prefix + j).qposadr[0] for j in body_joints]

    def off(v: np.ndarray) -> np.ndarray:
        """How far the rest is from the design (the body's joints, then how much
        longer each spring is), for tyre references and free lengths ``v``."""
        place(v)
        eq = static_equilibrium(model, data, max_iter=REST_ITERATIONS)
        mujoco.mj_setState(model, data, eq.state, FULLPHYSICS)
        mujoco.mj_fwdPosition(model, data)
        return np.r_[data.qpos[joints] - model.qpos0[joints], data.ten_length[springs] - design]

    g0 = off(u)
    jac = np.column_stack([(off(u + REST_STEP_M * e) - g0) / REST_STEP_M for e in np.eye(2 * n)])
    place(u - np.linalg.lstsq(jac, g0, rcond=None)[0])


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
    kinetic energy = 1/2 (M z_b'^2 + 2 m_c z_b' s' + m_w s'^2) (:func:`reduced_mass`).
    A slide-joint quarter car has m_c = m_w = its unsprung mass; a linkage's arms
    make them differ a little."""
    m = reduced_mass(built.model, built.rest_qpos, ("heave",), (("wheel_centre", "body_imu"),))
    return float(m[0, 0]), float(m[1, 1]), float(m[0, 1])


def reduced_mass(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    body_joints: Sequence[str],
    wheels: Sequence[tuple[str, str]],
) -> np.ndarray:
    """A linkage car's inertia at ``qpos`` against its small-motion coordinates: each of
    the body's joints' velocity (``body_joints``), then each wheel centre's vertical
    velocity relative to the body's point over it (``wheels``: (wheel centre site,
    body site) pairs), (k, k) kg (kg.m, kg.m^2 for the joints' angles): kinetic energy
    = 1/2 g' M g. For each coordinate the car's motion is the least-energy one that
    keeps the loops closed (MuJoCo's mass matrix and constraint Jacobian, a KKT solve)
    and moves that coordinate at unit speed, the others held."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    nv = model.nv
    mass = np.zeros((nv, nv))
    mujoco.mj_fullM(model, data, mass)
    closed = data.efc_J[: data.nefc * nv].reshape(data.nefc, nv)
    rows = [np.eye(nv)[model.joint(j).dofadr[0]] for j in body_joints]
    for wheel, body in wheels:
        jac = [np.zeros((3, nv)), np.zeros((3, nv))]
        for j, site in zip(jac, (wheel, body), strict=True):
            mujoco.mj_jacSite(model, data, j, None, model.site(site).id)
        rows.append(jac[0][2] - jac[1][2])
    a = np.vstack([closed, *rows])
    kkt = np.block([[mass, a.T], [a, np.zeros((len(a), len(a)))]])
    k = len(rows)
    targets = np.zeros((nv + len(a), k))
    targets[nv + len(closed) :, :] = np.eye(k)
    v = np.linalg.lstsq(kkt, targets, rcond=None)[0][:nv]  # (nv, k), a motion per column
    return v.T @ mass @ v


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
