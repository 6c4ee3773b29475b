"""The geometric reference for linkage corners: the loop-closure equations of a double
wishbone or a MacPherson strut, solved with scipy for the upright's pose at each wheel
travel (the chassis fixed, quasi-static), and the kinematic quantities read from it.

The upright is a rigid body carrying its hardpoints (the ball joints, the tie rod's outer
end, the strut's lower point, the wheel centre and the spin axis, +y at design). Its pose
is a rotation vector w and a translation t about the design wheel centre c0:
p' = c0 + t + R(w) (p - c0). Six equations fix it:

- double wishbone: each ball joint at its arm's two chassis-pivot distances (4), the
  tie rod's length (1), the wheel centre's height c0_z + travel (1);
- MacPherson strut: the lower ball joint at its arm's two pivot distances (2), the tie
  rod's length (1), the top mount on the strut's line through the upright (2, its
  offsets across the line), the wheel centre's height (1).

Solved by ``scipy.optimize.least_squares`` (Levenberg-Marquardt, tolerances at machine
precision) from the previous travel's pose; the residual is the closure error, below
1e-12 m. The quantities' definitions are ``suspga.linkage.kinematics.angles_of``'s (SAE J670),
shared with the MuJoCo sweep: the reference checks the model, not the definitions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from suspga.linkage.hardpoints import Hardpoints
from suspga.linkage.kinematics import GRADIENT_STEP_M, Kinematics, Locked, angles_of

__all__ = [
    "CLOSURE_TOLERANCE_M",
    "Kinematics",
    "Locked",
    "Pose",
    "angles",
    "axes",
    "gradients",
    "motion_ratio",
    "small_motion",
    "solve",
    "sweep",
    "wheel_rate",
]
CLOSURE_TOLERANCE_M = 1e-12
LOCKED_M = 1e-9  # a closure error above this: the linkage cannot reach the travel


@dataclass(frozen=True)
class Pose:
    """The upright at one travel: rotation (3, 3), translation (3,) about the design
    wheel centre, and the closure error (m)."""

    rotation: np.ndarray
    translation: np.ndarray
    error_m: float


def _place(h: Hardpoints, pose: Pose, name: str) -> np.ndarray:
    c0 = h.points["wheel_centre"]
    return c0 + pose.translation + pose.rotation @ (h.points[name] - c0)


def _residuals(x: np.ndarray, h: Hardpoints, travel_m: float) -> np.ndarray:
    p = h.points
    c0 = p["wheel_centre"]
    rot = Rotation.from_rotvec(x[:3]).as_matrix()

    def moved(name: str) -> np.ndarray:
        return c0 + x[3:] + rot @ (p[name] - c0)

    def length(a: str, fixed: str) -> float:
        return np.linalg.norm(moved(a) - p[fixed]) - np.linalg.norm(p[a] - p[fixed])

    out = []
    if h.template == "double_wishbone":
        for arm in ("upper_arm", "lower_arm"):
            for pivot in ("front", "back"):
                out.append(length(f"{arm}_upright", f"{arm}_{pivot}"))
    else:
        for pivot in ("front", "back"):
            out.append(length("lower_arm_upright", f"lower_arm_{pivot}"))
        axis = p["strut_chassis"] - p["strut_upright"]
        axis /= np.linalg.norm(axis)
        across = np.linalg.svd(axis[None])[2][1:]  # two unit vectors across the strut
        offset = p["strut_chassis"] - moved("strut_upright")
        out += list((rot @ across.T).T @ offset)
    out.append(length("tierod_upright", "tierod_chassis"))
    out.append(x[5] - travel_m)  # the wheel centre's height change
    return np.array(out)


def solve(
    h: Hardpoints, travel_m: float, start: np.ndarray | None = None
) -> tuple[Pose, np.ndarray]:
    """The upright's pose at ``travel_m`` (m, + up) and its 6 pose numbers (a start for
    the next travel).

    Raises:
        Locked: the equations have no solution there (closure error above LOCKED_M).
    """
    x0 = np.zeros(6) if start is None else start
    fit = least_squares(
        _residuals, x0, args=(h, travel_m), method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
        max_nfev=2000,
    )  # fmt: skip
    error = float(np.max(np.abs(fit.fun)))
    if error > LOCKED_M:
        raise Locked(travel_m, error)
    pose = Pose(Rotation.from_rotvec(fit.x[:3]).as_matrix(), fit.x[3:].copy(), error)
    return pose, fit.x


def axes(h: Hardpoints, pose: Pose) -> tuple[np.ndarray, ...]:
    """The wheel centre, the outward spin axis and two points of the kingpin axis (the
    lower ball joint, the upper one or the strut's top mount), (3,) each, at a pose."""
    spin = pose.rotation @ np.array([0.0, h.side, 0.0])  # outward
    top = "upper_arm_upright" if h.template == "double_wishbone" else None
    low = _place(h, pose, "lower_arm_upright")
    high = _place(h, pose, top) if top else h.points["strut_chassis"]
    return _place(h, pose, "wheel_centre"), spin, low, high


def angles(h: Hardpoints, pose: Pose) -> tuple[float, float, float, float]:
    """(camber, toe, caster, kingpin inclination) in degrees at a pose."""
    _, spin, low, high = axes(h, pose)
    return angles_of(spin, high - low, h.side)


def spring_length(h: Hardpoints, pose: Pose) -> float:
    """The spring's length at a pose: between its chassis point and its point on the
    lower arm (turned with the arm about its pivot axis) or on the upright (strut)."""
    p = h.points
    if h.template == "macpherson":
        return float(np.linalg.norm(p["strut_chassis"] - _place(h, pose, "strut_upright")))
    front, back = p["lower_arm_front"], p["lower_arm_back"]
    axis = (back - front) / np.linalg.norm(back - front)

    def radial(q: np.ndarray) -> np.ndarray:
        r = q - front
        return r - (r @ axis) * axis

    before, after = radial(p["lower_arm_upright"]), radial(_place(h, pose, "lower_arm_upright"))
    angle = np.arctan2(np.cross(before, after) @ axis, before @ after)
    arm = Rotation.from_rotvec(angle * axis).apply(p["spring_arm"] - front) + front
    return float(np.linalg.norm(p["spring_chassis"] - arm))


def sweep(
    h: Hardpoints, low_m: float, high_m: float, steps: int, tyre_radius_m: float | None = None
) -> Kinematics:
    """The kinematics over travels from ``low_m`` to ``high_m`` (``steps`` points),
    each pose solved from its neighbour's, outward from the design position; the ground
    quantities with a tyre's loaded radius (m)."""
    travel = np.linspace(low_m, high_m, steps)
    order = np.argsort(np.abs(travel))  # from the design outward
    results: dict[int, tuple[Pose, np.ndarray]] = {}
    for i in order:
        near = min(results, key=lambda j: abs(travel[j] - travel[i]), default=None)
        start = results[near][1] if near is not None else None
        results[i] = solve(h, float(travel[i]), start)
    poses = [results[i][0] for i in range(steps)]
    values = np.array([angles(h, pose) for pose in poses])
    length = np.array([spring_length(h, pose) for pose in poses])
    ratio = -np.gradient(length, travel) if steps > 1 else np.full(1, np.nan)
    _, x0 = solve(h, 0.0)
    step = GRADIENT_STEP_M
    up, down = solve(h, step, x0)[0], solve(h, -step, x0)[0]
    gain = [(a - b) / (2 * step) for a, b in zip(angles(h, up), angles(h, down), strict=True)]
    kinematics = Kinematics(
        travel_m=travel,
        camber_deg=values[:, 0],
        toe_deg=values[:, 1],
        caster_deg=values[:, 2],
        kingpin_deg=values[:, 3],
        spring_length_m=length,
        motion_ratio=ratio,
        closure_error_m=np.array([pose.error_m for pose in poses]),
        camber_gain_deg_per_m=gain[0],
        bump_steer_deg_per_m=gain[1],
        motion_ratio_design=(spring_length(h, down) - spring_length(h, up)) / (2 * step),
    )
    rows = [axes(h, pose) for pose in poses]
    grounded = kinematics.with_ground(tyre_radius_m, h.side, rows, (axes(h, down), axes(h, up)))
    return grounded.with_spring(h, (spring_length(h, down), spring_length(h, up)))


def motion_ratio(h: Hardpoints, step_m: float = 1e-3) -> tuple[float, float]:
    """The spring's motion ratio MR = -dL/dz at the design position and its rate
    dMR/dz (1/m), central differences of the solved spring length L over the wheel's
    travel z (m) by ``step_m``."""
    x0 = solve(h, 0.0)[1]
    down, mid, up = (spring_length(h, solve(h, z, x0)[0]) for z in (-step_m, 0.0, step_m))
    return -(up - down) / (2 * step_m), -(up - 2 * mid + down) / step_m**2


def gradients(h: Hardpoints, step_m: float = 1e-3) -> tuple[float, float, float, float]:
    """The wheel's small-motion kinematics at design per unit of its travel z (m, +
    up): camber (deg/m, + top outward), the wheel centre's outward move (m/m), the
    spring's length (m/m, = -MR) and the wheel centre's forward move (m/m), central
    differences of the solved poses by ``step_m``."""
    x0 = solve(h, 0.0)[1]
    down, up = (solve(h, z, x0)[0] for z in (-step_m, step_m))
    camber = [angles(h, pose)[0] for pose in (down, up)]
    outward = [h.side * axes(h, pose)[0][1] for pose in (down, up)]
    length = [spring_length(h, pose) for pose in (down, up)]
    forward = [axes(h, pose)[0][0] for pose in (down, up)]
    return tuple(float((b - a) / (2 * step_m)) for a, b in (camber, outward, length, forward))


def wheel_rate(h: Hardpoints, spring_rate: float, preload_n: float) -> float:
    """The wheel rate (N/m) at the design position of a spring of ``spring_rate``
    (N/m) carrying ``preload_n`` (N, + compression): the wheel's force is the spring's
    times MR, so its rate is k MR^2 + F dMR/dz (the preload's term: the geometry turns
    the static force as the wheel moves)."""
    ratio, rate = motion_ratio(h)
    return spring_rate * ratio**2 + preload_n * rate


def small_motion(
    masses: tuple[float, float, float], rate: float, damping: float, kt: float, ct: float
) -> tuple[np.ndarray, np.ndarray]:
    """The linear quarter car a linkage corner is for small motions: state (z_b, z_w,
    z_b', z_w') (m, m/s: body and wheel-centre heights from rest), input (zg, zg'), A
    (4, 4) and B (4, 2).

    Args:
        masses: (every part's mass M, the wheel's effective mass m_w, their coupling
            m_c), kg, the kinetic energy 1/2 (M z_b'^2 + 2 m_c z_b' s' + m_w s'^2) with
            s = z_w - z_b (``linkage.ride.masses``; a slide joint: m_c = m_w).
        rate: the wheel rate, N/m (:func:`wheel_rate`).
        damping: the wheel's damping c MR^2, N.s/m.
        kt, ct: the tyre's stiffness (N/m) and damping (N.s/m).
    """
    total, wheel, coupling = masses
    mass = np.array([[total - 2 * coupling + wheel, coupling - wheel], [coupling - wheel, wheel]])
    stiffness = np.array([[rate, -rate], [-rate, rate + kt]])
    damping_m = np.array([[damping, -damping], [-damping, damping + ct]])
    inverse = np.linalg.inv(mass)
    a = np.block([[np.zeros((2, 2)), np.eye(2)], [-inverse @ stiffness, -inverse @ damping_m]])
    b = np.vstack([np.zeros((2, 2)), inverse @ np.array([[0.0, 0.0], [kt, ct]])])
    return a, b
