"""A linkage corner's kinematics (K&C) sweep in MuJoCo: the wheel centre held at each
travel by the corner's jack (``suspga.linkage.mjcf``), each pose settled from the
previous one, and the quantities read from it; their definitions (SAE J670, the left
corner; the right mirrors it with the same signs): camber + top outward, toe + toe-in,
caster + kingpin axis top rearward, kingpin inclination + top inward, travel + up; the
kingpin axis from the lower ball joint to the upper one (double wishbone) or to the top
mount (strut); the motion ratio -d(spring length)/d(travel)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from suspga.linkage.hardpoints import Hardpoints

GRADIENT_STEP_M = 5e-3  # the central difference for the gradients at design
CLOSURE_LIMIT_M = 1e-6  # a settled pose whose loops stay open further: the linkage locks


def angles_of(spin: np.ndarray, kingpin: np.ndarray, side: float) -> tuple[float, ...]:
    """(camber, toe, caster, kingpin inclination) in degrees from the wheel's outward
    spin axis (3,) and the kingpin axis (3,, pointing up) of a corner on ``side`` (+1
    left, -1 right)."""
    y_out = side * spin[1]
    camber = np.degrees(np.arctan2(-spin[2], y_out))
    toe = np.degrees(np.arctan2(spin[0], y_out))
    caster = np.degrees(np.arctan2(-kingpin[0], kingpin[2]))
    inclination = np.degrees(np.arctan2(-side * kingpin[1], kingpin[2]))
    return float(camber), float(toe), float(caster), float(inclination)


@dataclass(frozen=True)
class Kinematics:
    """A kinematic sweep: per travel (n,) each; angles in degrees, lengths in m.

    Attributes:
        travel_m: wheel-centre travel from design, + up.
        camber_deg, toe_deg, caster_deg, kingpin_deg: see the module.
        spring_length_m: between the spring's (strut's) two points.
        motion_ratio: -d(spring length)/d(travel).
        closure_error_m: the largest loop-closure gap of each pose.
        camber_gain_deg_per_m, bump_steer_deg_per_m: d camber / d travel and d toe /
            d travel at the design position (central difference, 5 mm each way).
    """

    travel_m: np.ndarray
    camber_deg: np.ndarray
    toe_deg: np.ndarray
    caster_deg: np.ndarray
    kingpin_deg: np.ndarray
    spring_length_m: np.ndarray
    motion_ratio: np.ndarray
    closure_error_m: np.ndarray
    camber_gain_deg_per_m: float
    bump_steer_deg_per_m: float

    def as_json(self) -> dict:
        """The sweep as the ``suspga kinematics --json`` object."""
        out = {
            k: getattr(self, k).tolist()
            for k in ("travel_m", "camber_deg", "toe_deg", "caster_deg", "kingpin_deg",
                      "spring_length_m", "motion_ratio", "closure_error_m")
        }  # fmt: skip
        out["camber_gain_deg_per_m"] = self.camber_gain_deg_per_m
        out["bump_steer_deg_per_m"] = self.bump_steer_deg_per_m
        return out


class Locked(ValueError):
    """The linkage cannot reach a travel (it locks there)."""

    def __init__(self, travel_m: float, error_m: float):
        super().__init__(
            f"the linkage cannot reach a travel of {travel_m * 1e3:+.1f} mm "
            f"(loops {error_m:.2g} m open)"
        )
        self.travel_m = travel_m


def sweep(h: Hardpoints, low_m: float, high_m: float, steps: int) -> Kinematics:
    """The corner's kinematics in MuJoCo over travels from ``low_m`` to ``high_m`` (m,
    ``steps`` points), from the design outward, each pose settled from its neighbour's.

    Raises:
        Locked: at the first travel whose pose leaves the loops open.
    """
    from suspga.linkage import mjcf

    model = mjcf.build(h)
    travel = np.linspace(low_m, high_m, steps)
    poses: dict[int, mjcf.MujocoPose] = {}
    for group in (np.flatnonzero(travel >= 0), np.flatnonzero(travel < 0)[::-1]):
        data = mujoco.MjData(model)  # from the design, outward
        for i in group:
            poses[i] = mjcf.settle(model, h, travel_m=float(travel[i]), data=data)
            if poses[i].closure_m > CLOSURE_LIMIT_M:
                raise Locked(float(travel[i]), poses[i].closure_m)
    rows = [poses[i] for i in range(steps)]
    length = np.array([p.spring_length_m for p in rows])
    ratio = -np.gradient(length, travel) if steps > 1 else np.full(1, np.nan)
    up = mjcf.settle(model, h, travel_m=GRADIENT_STEP_M)
    down = mjcf.settle(model, h, travel_m=-GRADIENT_STEP_M)
    span = 2 * GRADIENT_STEP_M
    return Kinematics(
        travel_m=travel,
        camber_deg=np.array([p.camber_deg for p in rows]),
        toe_deg=np.array([p.toe_deg for p in rows]),
        caster_deg=np.array([p.caster_deg for p in rows]),
        kingpin_deg=np.array([p.kingpin_deg for p in rows]),
        spring_length_m=length,
        motion_ratio=ratio,
        closure_error_m=np.array([p.closure_m for p in rows]),
        camber_gain_deg_per_m=(up.camber_deg - down.camber_deg) / span,
        bump_steer_deg_per_m=(up.toe_deg - down.toe_deg) / span,
    )
