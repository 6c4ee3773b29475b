"""A double-wishbone corner as MJCF, built from its hardpoints, and its quasi-static pose
at a lower-arm angle.

The tree: the upper and lower arms on hinges to the chassis (the world) about their two
pivots' line; the upright on a ball joint at the lower ball joint, a child of the lower
arm; the tie rod on a ball joint at its chassis point. Two ``connect`` equalities close
the loops: the upright to the upper arm at the upper ball joint, the upright to the tie
rod at its outer end. A ``joint`` equality holds the lower arm at the angle asked for.

MuJoCo's equality constraints are soft: with the defaults the loops stay open by 0.4 mm
and the pose is still moving after 3 s. Here every equality has solref (0.0004, 1) and
solimp (0.9999, 0.9999, 0.001) with a 0.2 ms step, a solver tolerance of 1e-14 and 200
iterations, no gravity and joint damping, and the pose is read after 4 s of settling:
the loops close to 2e-8 m and the velocities are below 1e-12
(tests/linkage/test_mjcf.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from suspga.linkage.hardpoints import Hardpoints

SOLREF = (0.0004, 1.0)
SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
TIMESTEP_S = 0.0002
SETTLE_S = 4.0
DAMPING = 50.0  # N.m.s/rad on every joint: settles without overshoot


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def double_wishbone(h: Hardpoints) -> mujoco.MjModel:
    """The corner's model (a double wishbone's hardpoints)."""
    if h.template != "double_wishbone":
        raise ValueError(f"a double wishbone's hardpoints, not a {h.template}'s")
    p = h.points
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.timestep = TIMESTEP_S
    spec.option.tolerance = 1e-14
    spec.option.iterations = 200
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    world = spec.worldbody
    hinge, ball = mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_BALL
    capsule = mujoco.mjtGeom.mjGEOM_CAPSULE

    def link(parent, name, origin, tip, joint, axis=None, mass=1.0):
        body = parent.add_body(name=name, pos=origin)
        kw = {"axis": axis} if axis is not None else {}
        body.add_joint(name=name + "_joint", type=joint, damping=DAMPING, **kw)
        body.add_geom(type=capsule, fromto=np.r_[np.zeros(3), tip], size=[0.01, 0, 0], mass=mass)
        return body

    for arm in ("upper_arm", "lower_arm"):
        front, back = p[f"{arm}_front"], p[f"{arm}_back"]
        link(world, arm, front, p[f"{arm}_upright"] - front, hinge, _unit(back - front))
    lower = spec.body("lower_arm")
    lower.add_site(name="spring_arm", pos=p["spring_arm"] - p["lower_arm_front"])
    world.add_site(name="spring_chassis", pos=p["spring_chassis"])
    origin = p["lower_arm_upright"]
    upright = link(
        lower, "upright", origin - p["lower_arm_front"], p["upper_arm_upright"] - origin, ball
    )
    upright.add_site(name="wheel_centre", pos=p["wheel_centre"] - origin)
    upright.add_site(name="spin", pos=p["wheel_centre"] - origin + np.array([0.0, h.side, 0.0]))
    link(world, "tierod", p["tierod_chassis"], p["tierod_upright"] - p["tierod_chassis"], ball,
         mass=0.5)  # fmt: skip
    connect, by_body = mujoco.mjtEq.mjEQ_CONNECT, mujoco.mjtObj.mjOBJ_BODY
    for other, point in (("upper_arm", "upper_arm_upright"), ("tierod", "tierod_upright")):
        eq = spec.add_equality(type=connect, name1="upright", name2=other, objtype=by_body)
        eq.data[:3] = p[point] - origin
        eq.solref, eq.solimp = SOLREF, SOLIMP
    held = spec.add_equality(
        name="lower_arm_angle", type=mujoco.mjtEq.mjEQ_JOINT, name1="lower_arm_joint",
        objtype=mujoco.mjtObj.mjOBJ_JOINT,
    )  # fmt: skip
    held.solref, held.solimp = SOLREF, SOLIMP
    return spec.compile()


@dataclass(frozen=True)
class MujocoPose:
    """The settled corner: travel (m, + up), camber and toe (deg, as the reference),
    spring length (m), the largest loop-closure gap (m) and speed left (m/s or rad/s)."""

    travel_m: float
    camber_deg: float
    toe_deg: float
    spring_length_m: float
    closure_m: float
    speed: float


def settle(model: mujoco.MjModel, h: Hardpoints, angle_rad: float) -> MujocoPose:
    """The corner's pose with the lower arm held at ``angle_rad`` from design."""
    data = mujoco.MjData(model)
    model.eq_data[model.equality("lower_arm_angle").id, 0] = angle_rad
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / model.opt.timestep))
    mujoco.mj_forward(model, data)
    p = h.points
    centre = data.site("wheel_centre").xpos
    spin = _unit(data.site("spin").xpos - centre)  # outward, as the reference reads it
    y_out = h.side * spin[1]

    def point(body: str, name: str, origin: str) -> np.ndarray:
        b = data.body(body)
        return b.xpos + b.xmat.reshape(3, 3) @ (p[name] - p[origin])

    gaps = [
        point("upper_arm", "upper_arm_upright", "upper_arm_front")
        - point("upright", "upper_arm_upright", "lower_arm_upright"),
        point("tierod", "tierod_upright", "tierod_chassis")
        - point("upright", "tierod_upright", "lower_arm_upright"),
    ]
    return MujocoPose(
        travel_m=float(centre[2] - p["wheel_centre"][2]),
        camber_deg=float(np.degrees(np.arctan2(-spin[2], y_out))),
        toe_deg=float(np.degrees(np.arctan2(spin[0], y_out))),
        spring_length_m=float(
            np.linalg.norm(data.site("spring_chassis").xpos - data.site("spring_arm").xpos)
        ),
        closure_m=float(max(np.linalg.norm(g) for g in gaps)),
        speed=float(np.max(np.abs(data.qvel))),
    )
