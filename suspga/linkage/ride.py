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

from suspga.linkage import mjcf
from suspga.linkage.hardpoints import Hardpoints
from suspga.linkage.kinematics import angles_of

GRAVITY_MPS2 = 9.81
LINK_MASS_KG = 0.5  # each arm (the tie rod, strut rod and tube half of it)
DRAG = 0.0  # joint damping of the linkage's joints: none (the damper is the strut's)
SETTLE_DAMPING, SETTLE_S = 200.0, 2.0  # N.s/m or N.m.s/rad on every joint while it settles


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


def build(h: Hardpoints, car: LinkageCar) -> Built:
    """The car's model and its static equilibrium: the spring's free length that holds
    the design position at rest, then the settled pose (the loops' equality
    constraints give a little under the static load)."""
    spec = mjcf.corner_spec(car.timestep)
    spec.option.gravity = [0.0, 0.0, -GRAVITY_MPS2]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT  # parts overlap; none touch
    spec.option.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    body = spec.worldbody.add_body(name="body")
    body.add_joint(name="heave", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
    top = h.points["lower_arm_front"]
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.3, 0.05],
                  pos=top + np.array([0, 0, 0.3]), mass=car.sprung_mass)  # fmt: skip
    mjcf.add_corner(spec, h, body, rig=False, damping=DRAG, mass_kg=LINK_MASS_KG)
    upright = spec.body("upright")
    upright.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0],
                     pos=h.points["wheel_centre"] - h.points["lower_arm_upright"],
                     mass=car.unsprung_mass)  # fmt: skip
    spec.worldbody.add_site(name="tyre_ref", pos=h.points["wheel_centre"])
    tendon = spec.add_tendon(name="spring", stiffness=car.spring_rate, damping=car.damping)
    tendon.wrap_site("spring_top")
    tendon.wrap_site("spring_bottom")
    tyre = spec.add_actuator(name="tyre", trntype=mujoco.mjtTrn.mjTRN_SITE, target="wheel_centre",
                             refsite="tyre_ref")  # fmt: skip
    tyre.gear = [0, 0, 1, 0, 0, 0]
    tyre.gainprm[0] = 1.0
    tyre.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    tyre.biasprm[:3] = [0.0, -car.tire_stiffness, -car.tire_damping]
    if car.lift_off:
        tyre.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        tyre.forcerange = [0.0, np.inf]
    model = spec.compile()
    static = float(np.sum(model.body_mass) * GRAVITY_MPS2)
    free = _free_length(model, static)
    model.tendon_lengthspring[0] = free
    data = mujoco.MjData(model)
    data.ctrl[0] = static
    model.dof_damping[:] = SETTLE_DAMPING
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / car.timestep))
    model.dof_damping[:] = DRAG
    mujoco.mj_forward(model, data)
    preload = car.spring_rate * (free - float(data.ten_length[0]))
    return Built(model, data.qpos.copy(), static, preload)


def _free_length(model: mujoco.MjModel, static_n: float) -> float:
    """The spring's free length (m) that holds the design position at rest under
    gravity and the tyre's static load: the lower arm's angular acceleration at rest
    (the mechanism's one freedom relative to the body) is affine in it."""
    data = mujoco.MjData(model)
    data.ctrl[0] = static_n
    arm = model.joint("lower_arm_joint").dofadr[0]

    def acceleration(free: float) -> float:
        model.tendon_lengthspring[0] = free
        mujoco.mj_forward(model, data)
        return float(data.qacc[arm])

    mujoco.mj_forward(model, data)
    design = float(data.ten_length[0])
    a0, a1 = acceleration(design), acceleration(design + 0.01)
    return design - a0 * 0.01 / (a1 - a0)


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
        data.ctrl[0] = static + kt * elevation_m[k] + ct * velocity_mps[k]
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
