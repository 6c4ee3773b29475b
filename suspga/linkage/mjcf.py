"""Linkage corners as MJCF, built from their hardpoints, and their quasi-static pose at a
lower-arm angle.

The tree: the lower arm on a hinge to the chassis (the world) about its two pivots'
line; the upright on a ball joint at the lower ball joint, a child of the lower arm; the
tie rod on a ball joint at its chassis point, a ``connect`` closing it at the upright.
A double wishbone adds the upper arm on its hinge, a ``connect`` closing it at the upper
ball joint; a MacPherson strut adds the strut: its rod on a ball joint at the top mount,
its tube sliding on the rod along the strut's line, a ``weld`` fixing the tube to the
upright. A ``joint`` equality holds the lower arm at an angle, or, in its place, a jack (a point
on slides in x, y and z joined to the wheel centre) holds the wheel centre's height.

MuJoCo's equality constraints are soft: with the defaults the loops stay open by 0.4 mm
and the pose is still moving after 3 s. Here every equality has solref (0.0004, 1) and
solimp (0.9999, 0.9999, 0.001) with a 0.2 ms step, a solver tolerance of 1e-14 and 200
iterations, no gravity and joint damping, and the pose is read after 4 s of settling:
the double wishbone's loops close to 2e-8 m, the strut's to 2e-7 m
(tests/linkage/test_mjcf.py, docs/linkage.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from suspga.linkage.hardpoints import Hardpoints
from suspga.linkage.kinematics import angles_of

SOLREF = (0.0004, 1.0)
SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)
TIMESTEP_S = 0.0002
SETTLE_S = 4.0
WELD_TORQUESCALE = 10.0  # the strut weld's rotation, 10x its default weight: 1e-3 deg -> 3e-7
DAMPING = 50.0  # N.m.s/rad on every joint: settles without overshoot


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def build(h: Hardpoints) -> mujoco.MjModel:
    """The corner's model, for either template."""
    return double_wishbone(h) if h.template == "double_wishbone" else macpherson(h)


def _spec() -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.timestep = TIMESTEP_S
    spec.option.tolerance = 1e-14
    spec.option.iterations = 200
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    return spec


def _link(parent, name, origin, tip, joint, axis=None, mass=1.0):
    """A body at ``origin`` on its joint, a capsule to ``tip`` (its frame = the world's)."""
    body = parent.add_body(name=name, pos=origin)
    kw = {"axis": axis} if axis is not None else {}
    body.add_joint(name=name + "_joint", type=joint, damping=DAMPING, **kw)
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=np.r_[np.zeros(3), tip], size=[0.01, 0, 0],
        mass=mass,
    )  # fmt: skip
    return body


def _lower_arm_and_upright(spec: mujoco.MjSpec, h: Hardpoints, tip: np.ndarray):
    """The lower arm on its hinge, the upright on a ball joint at its ball joint (a
    capsule to ``tip``), the tie rod, the held arm angle and the sites read."""
    p = h.points
    world = spec.worldbody
    front, back = p["lower_arm_front"], p["lower_arm_back"]
    hinge, ball = mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_BALL
    lower = _link(world, "lower_arm", front, p["lower_arm_upright"] - front, hinge,
                  _unit(back - front))  # fmt: skip
    origin = p["lower_arm_upright"]
    upright = _link(lower, "upright", origin - front, tip - origin, ball)
    upright.add_site(name="wheel_centre", pos=p["wheel_centre"] - origin)
    upright.add_site(name="spin", pos=p["wheel_centre"] - origin + np.array([0.0, h.side, 0.0]))
    _link(world, "tierod", p["tierod_chassis"], p["tierod_upright"] - p["tierod_chassis"], ball,
          mass=0.5)  # fmt: skip
    _close(spec, "tierod", p["tierod_upright"] - origin)
    # the jack: a point free in x and y, its height held, joined to the wheel centre
    jack = world.add_body(name="jack", pos=p["wheel_centre"])
    for name, axis in (("x", [1, 0, 0]), ("y", [0, 1, 0]), ("z", [0, 0, 1])):
        jack.add_joint(
            name=f"jack_{name}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis, damping=DAMPING
        )
    jack.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01, 0, 0], mass=0.1)
    _close(spec, "jack", p["wheel_centre"] - origin)
    for name, joint in (("lower_arm_angle", "lower_arm_joint"), ("wheel_travel", "jack_z")):
        held = spec.add_equality(
            name=name, type=mujoco.mjtEq.mjEQ_JOINT, name1=joint,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
        )  # fmt: skip
        held.solref, held.solimp = SOLREF, SOLIMP
    return lower, upright


def _close(spec: mujoco.MjSpec, other: str, anchor: np.ndarray) -> None:
    """A ``connect`` of the upright to ``other`` at ``anchor`` (the upright's frame)."""
    eq = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_CONNECT, name1="upright", name2=other,
        objtype=mujoco.mjtObj.mjOBJ_BODY,
    )  # fmt: skip
    eq.data[:3] = anchor
    eq.solref, eq.solimp = SOLREF, SOLIMP


def macpherson(h: Hardpoints) -> mujoco.MjModel:
    """A MacPherson strut: the lower arm and upright as the double wishbone's, the strut's
    rod on a ball joint at the top mount sliding along the strut's line into its tube,
    which a ``weld`` fixes to the upright."""
    if h.template != "macpherson":
        raise ValueError(f"a MacPherson strut's hardpoints, not a {h.template}'s")
    p = h.points
    spec = _spec()
    _lower_arm_and_upright(spec, h, p["strut_upright"])
    top, low = p["strut_chassis"], p["strut_upright"]
    axis = _unit(low - top)
    rod = _link(spec.worldbody, "strut_rod", top, low - top, mujoco.mjtJoint.mjJNT_BALL, mass=0.5)
    tube = _link(rod, "strut_tube", low - top, 0.1 * axis, mujoco.mjtJoint.mjJNT_SLIDE, axis,
                 mass=0.5)  # fmt: skip
    tube.add_site(name="strut_upright")
    spec.worldbody.add_site(name="strut_chassis", pos=top)
    weld = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD, name1="upright", name2="strut_tube",
        objtype=mujoco.mjtObj.mjOBJ_BODY,
    )  # fmt: skip
    weld.data[:3] = 0.0  # at the tube's origin, the strut's lower point
    weld.data[10] = WELD_TORQUESCALE
    weld.solref, weld.solimp = SOLREF, SOLIMP
    return spec.compile()


def double_wishbone(h: Hardpoints) -> mujoco.MjModel:
    """A double wishbone: the lower arm and upright, the upper arm on its hinge and a
    ``connect`` closing it at the upper ball joint."""
    if h.template != "double_wishbone":
        raise ValueError(f"a double wishbone's hardpoints, not a {h.template}'s")
    p = h.points
    spec = _spec()
    lower, _ = _lower_arm_and_upright(spec, h, p["upper_arm_upright"])
    front, back = p["upper_arm_front"], p["upper_arm_back"]
    _link(spec.worldbody, "upper_arm", front, p["upper_arm_upright"] - front,
          mujoco.mjtJoint.mjJNT_HINGE, _unit(back - front))  # fmt: skip
    _close(spec, "upper_arm", p["upper_arm_upright"] - p["lower_arm_upright"])
    lower.add_site(name="spring_arm", pos=p["spring_arm"] - p["lower_arm_front"])
    spec.worldbody.add_site(name="spring_chassis", pos=p["spring_chassis"])
    return spec.compile()


@dataclass(frozen=True)
class MujocoPose:
    """The settled corner: travel (m, + up), camber, toe, caster and kingpin
    inclination (deg, ``linkage.kinematics.angles_of``), spring length (m), the largest
    loop-closure gap (m), the speed left (m/s or rad/s), and the wheel centre, outward
    spin axis and two kingpin-axis points (3,) each (``kinematics.at_ground``)."""

    travel_m: float
    camber_deg: float
    toe_deg: float
    caster_deg: float
    kingpin_deg: float
    spring_length_m: float
    closure_m: float
    speed: float
    axes: tuple[np.ndarray, ...] = ()


def settle(
    model: mujoco.MjModel,
    h: Hardpoints,
    angle_rad: float | None = None,
    *,
    travel_m: float | None = None,
    data: mujoco.MjData | None = None,
) -> MujocoPose:
    """The corner's pose with the lower arm held at ``angle_rad`` from design, or the
    wheel centre at ``travel_m`` (m, + up: the jack holds its height, free across);
    ``data``: a state to settle from (the previous pose of a sweep), else the design."""
    if (angle_rad is None) == (travel_m is None):
        raise ValueError("hold the lower arm's angle or the wheel's travel")
    data = mujoco.MjData(model) if data is None else data
    by_angle = angle_rad is not None
    for name, active, value in (
        ("lower_arm_angle", by_angle, angle_rad),
        ("wheel_travel", not by_angle, travel_m),
    ):
        eq = model.equality(name).id
        data.eq_active[eq] = active
        if active:
            model.eq_data[eq, 0] = value
    mujoco.mj_step(model, data, nstep=round(SETTLE_S / model.opt.timestep))
    mujoco.mj_forward(model, data)
    p = h.points
    centre = data.site("wheel_centre").xpos
    spin = _unit(data.site("spin").xpos - centre)  # outward

    def point(body: str, name: str, origin: str) -> np.ndarray:
        b = data.body(body)
        return b.xpos + b.xmat.reshape(3, 3) @ (p[name] - p[origin])

    gaps = [
        point("tierod", "tierod_upright", "tierod_chassis")
        - point("upright", "tierod_upright", "lower_arm_upright")
    ]
    if h.template == "double_wishbone":
        springs = ("spring_chassis", "spring_arm")
        gaps.append(
            point("upper_arm", "upper_arm_upright", "upper_arm_front")
            - point("upright", "upper_arm_upright", "lower_arm_upright")
        )
    else:
        springs = ("strut_chassis", "strut_upright")
        gaps.append(
            data.site("strut_upright").xpos - point("upright", "strut_upright", "lower_arm_upright")
        )
    low = data.body("upright").xpos
    if h.template == "double_wishbone":
        high = point("upright", "upper_arm_upright", "lower_arm_upright")
    else:
        high = p["strut_chassis"]
    camber, toe, caster, kingpin = angles_of(spin, high - low, h.side)
    return MujocoPose(
        travel_m=float(centre[2] - p["wheel_centre"][2]),
        camber_deg=camber,
        toe_deg=toe,
        caster_deg=caster,
        kingpin_deg=kingpin,
        spring_length_m=float(
            np.linalg.norm(data.site(springs[0]).xpos - data.site(springs[1]).xpos)
        ),
        closure_m=float(max(np.linalg.norm(g) for g in gaps)),
        speed=float(np.max(np.abs(data.qvel))),
        axes=(centre.copy(), spin, low.copy(), np.array(high, dtype=float)),
    )
