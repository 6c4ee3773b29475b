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
    """The corner's model on the kinematic rig, for either template."""
    return double_wishbone(h) if h.template == "double_wishbone" else macpherson(h)


def add_corner(
    spec: mujoco.MjSpec, h: Hardpoints, chassis, *, rig: bool, damping: float, mass_kg: float
) -> None:
    """Adds the corner's bodies, joints and loop closures under ``chassis`` (the world
    on the rig, a body for a car; its frame the hardpoints' at design), every link
    ``mass_kg`` and each joint ``damping``. The rig (``rig``) adds the jack and the held
    arm angle and travel; the spring's two ends are sites ``spring_top`` (on the
    chassis) and ``spring_bottom`` (on the lower arm, or the strut's tube)."""
    if h.template == "double_wishbone":
        _double_wishbone(spec, h, chassis, rig, damping, mass_kg)
    else:
        _macpherson(spec, h, chassis, rig, damping, mass_kg)


def _spec() -> mujoco.MjSpec:
    return corner_spec(TIMESTEP_S)


def corner_spec(timestep_s: float) -> mujoco.MjSpec:
    """An empty model with the solver settings that close a corner's loops (the
    module's docstring), no gravity, at ``timestep_s``."""
    spec = mujoco.MjSpec()
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.timestep = timestep_s
    spec.option.tolerance = 1e-14
    spec.option.iterations = 200
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    return spec


def _link(parent, name, origin, tip, joint, axis=None, mass=1.0, damping=DAMPING):
    """A body at ``origin`` on its joint, a capsule to ``tip`` (its frame = the world's)."""
    body = parent.add_body(name=name, pos=origin)
    kw = {"axis": axis} if axis is not None else {}
    body.add_joint(name=name + "_joint", type=joint, damping=damping, **kw)
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=np.r_[np.zeros(3), tip], size=[0.01, 0, 0],
        mass=mass,
    )  # fmt: skip
    return body


def _lower_arm_and_upright(
    spec: mujoco.MjSpec, h: Hardpoints, tip: np.ndarray, chassis, rig: bool, damping: float,
    mass: float,
):  # fmt: skip
    """The lower arm on its hinge, the upright on a ball joint at its ball joint (a
    capsule to ``tip``), the tie rod, and on the rig the jack and the held arm angle."""
    p = h.points
    world = spec.worldbody
    front, back = p["lower_arm_front"], p["lower_arm_back"]
    hinge, ball = mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_BALL
    lower = _link(chassis, "lower_arm", front, p["lower_arm_upright"] - front, hinge,
                  _unit(back - front), mass, damping)  # fmt: skip
    origin = p["lower_arm_upright"]
    upright = _link(lower, "upright", origin - front, tip - origin, ball, None, mass, damping)
    upright.add_site(name="wheel_centre", pos=p["wheel_centre"] - origin)
    upright.add_site(name="spin", pos=p["wheel_centre"] - origin + np.array([0.0, h.side, 0.0]))
    _link(chassis, "tierod", p["tierod_chassis"], p["tierod_upright"] - p["tierod_chassis"], ball,
          None, mass / 2, damping)  # fmt: skip
    _close(spec, "tierod", p["tierod_upright"] - origin)
    if not rig:
        return lower, upright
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
    """A MacPherson strut on the rig: the lower arm and upright as the double
    wishbone's, the strut's rod on a ball joint at the top mount sliding along the
    strut's line into its tube, which a ``weld`` fixes to the upright."""
    if h.template != "macpherson":
        raise ValueError(f"a MacPherson strut's hardpoints, not a {h.template}'s")
    spec = _spec()
    _macpherson(spec, h, spec.worldbody, True, DAMPING, 1.0)
    return spec.compile()


def _macpherson(spec: mujoco.MjSpec, h: Hardpoints, chassis, rig: bool, damping: float,
                mass: float) -> None:  # fmt: skip
    p = h.points
    _lower_arm_and_upright(spec, h, p["strut_upright"], chassis, rig, damping, mass)
    top, low = p["strut_chassis"], p["strut_upright"]
    axis = _unit(low - top)
    rod = _link(chassis, "strut_rod", top, low - top, mujoco.mjtJoint.mjJNT_BALL, None,
                mass / 2, damping)  # fmt: skip
    tube = _link(rod, "strut_tube", low - top, 0.1 * axis, mujoco.mjtJoint.mjJNT_SLIDE, axis,
                 mass / 2, damping)  # fmt: skip
    tube.add_site(name="strut_upright")
    tube.add_site(name="spring_bottom")
    chassis.add_site(name="spring_top", pos=top)
    weld = spec.add_equality(
        type=mujoco.mjtEq.mjEQ_WELD, name1="upright", name2="strut_tube",
        objtype=mujoco.mjtObj.mjOBJ_BODY,
    )  # fmt: skip
    weld.data[:3] = 0.0  # at the tube's origin, the strut's lower point
    weld.data[10] = WELD_TORQUESCALE
    weld.solref, weld.solimp = SOLREF, SOLIMP


def double_wishbone(h: Hardpoints) -> mujoco.MjModel:
    """A double wishbone on the rig: the lower arm and upright, the upper arm on its
    hinge and a ``connect`` closing it at the upper ball joint."""
    if h.template != "double_wishbone":
        raise ValueError(f"a double wishbone's hardpoints, not a {h.template}'s")
    spec = _spec()
    _double_wishbone(spec, h, spec.worldbody, True, DAMPING, 1.0)
    return spec.compile()


def _double_wishbone(spec: mujoco.MjSpec, h: Hardpoints, chassis, rig: bool, damping: float,
                     mass: float) -> None:  # fmt: skip
    p = h.points
    lower, _ = _lower_arm_and_upright(spec, h, p["upper_arm_upright"], chassis, rig, damping,
                                      mass)  # fmt: skip
    front, back = p["upper_arm_front"], p["upper_arm_back"]
    _link(chassis, "upper_arm", front, p["upper_arm_upright"] - front,
          mujoco.mjtJoint.mjJNT_HINGE, _unit(back - front), mass, damping)  # fmt: skip
    _close(spec, "upper_arm", p["upper_arm_upright"] - p["lower_arm_upright"])
    lower.add_site(name="spring_bottom", pos=p["spring_arm"] - p["lower_arm_front"])
    chassis.add_site(name="spring_top", pos=p["spring_chassis"])


@dataclass(frozen=True)
class MujocoPose:
    """The settled corner: travel (m, + up), camber, toe, caster and kingpin
    inclination (deg, ``linkage.kinematics.angles_of``), spring length (m), the largest
    loop-closure gap (m), the speed left (m/s or rad/s), the wheel centre, outward
    spin axis and two kingpin-axis points (3,) each (``kinematics.at_ground``), and
    every hardpoint where the pose carries it (name -> (3,), m: :func:`pose_points`)."""

    travel_m: float
    camber_deg: float
    toe_deg: float
    caster_deg: float
    kingpin_deg: float
    spring_length_m: float
    closure_m: float
    speed: float
    axes: tuple[np.ndarray, ...] = ()
    points: dict[str, np.ndarray] | None = None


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
    low = data.body("upright").xpos
    if h.template == "double_wishbone":
        high = _point(data, h, "upright", "upper_arm_upright", "lower_arm_upright")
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
            np.linalg.norm(data.site("spring_top").xpos - data.site("spring_bottom").xpos)
        ),
        closure_m=closure(data, h),
        speed=float(np.max(np.abs(data.qvel))),
        axes=(centre.copy(), spin, low.copy(), np.array(high, dtype=float)),
        points=pose_points(data, h),
    )


# the hardpoints a moving body carries -> (the body, the hardpoint at its origin); the
# others are the chassis's
CARRIED = {
    "lower_arm_upright": ("upright", "lower_arm_upright"),
    "upper_arm_upright": ("upright", "lower_arm_upright"),
    "tierod_upright": ("upright", "lower_arm_upright"),
    "strut_upright": ("upright", "lower_arm_upright"),
    "wheel_centre": ("upright", "lower_arm_upright"),
    "spring_arm": ("lower_arm", "lower_arm_front"),
}


def pose_points(data: mujoco.MjData, h: Hardpoints) -> dict[str, np.ndarray]:
    """Every hardpoint of a pose, where its body carries it now (name -> (3,), m, the
    suspension's frame): the chassis's where the file puts them, the arms' and the
    upright's moved with their bodies (the upright's own, not the closing links')."""
    out = {}
    for name, point in h.points.items():
        if name in CARRIED:
            body, origin = CARRIED[name]
            out[name] = _point(data, h, body, name, origin)
        else:
            out[name] = np.array(point, dtype=float)
    return out


def closure(data: mujoco.MjData, h: Hardpoints) -> float:
    """The largest loop-closure gap of a corner's pose (m): the tie rod's and the upper
    arm's (or the strut's) ends against their points on the upright."""

    def point(body: str, name: str, origin: str) -> np.ndarray:
        return _point(data, h, body, name, origin)

    gaps = [
        point("tierod", "tierod_upright", "tierod_chassis")
        - point("upright", "tierod_upright", "lower_arm_upright")
    ]
    if h.template == "double_wishbone":
        gaps.append(
            point("upper_arm", "upper_arm_upright", "upper_arm_front")
            - point("upright", "upper_arm_upright", "lower_arm_upright")
        )
    else:
        gaps.append(
            data.site("strut_upright").xpos - point("upright", "strut_upright", "lower_arm_upright")
        )
    return float(max(np.linalg.norm(g) for g in gaps))


def _point(data: mujoco.MjData, h: Hardpoints, body: str, name: str, origin: str) -> np.ndarray:
    """Where hardpoint ``name`` is now, carried by ``body`` whose origin is hardpoint
    ``origin`` (3,), m."""
    b = data.body(body)
    return b.xpos + b.xmat.reshape(3, 3) @ (h.points[name] - h.points[origin])
