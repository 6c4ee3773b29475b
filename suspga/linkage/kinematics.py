"""A linkage corner's kinematics (K&C) sweep in MuJoCo: the wheel centre held at each
travel by the corner's jack (``suspga.linkage.mjcf``), each pose settled from the
previous one, and the quantities read from it; their definitions (SAE J670, the left
corner; the right mirrors it with the same signs): camber + top outward, toe + toe-in,
caster + kingpin axis top rearward, kingpin inclination + top inward, travel + up; the
kingpin axis from the lower ball joint to the upper one (double wishbone) or to the top
mount (strut); the motion ratio -d(spring length)/d(travel)."""

from __future__ import annotations

from dataclasses import dataclass, replace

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
    camber = camber_of(spin, side)
    toe = np.degrees(np.arctan2(spin[0], y_out))
    caster = np.degrees(np.arctan2(-kingpin[0], kingpin[2]))
    inclination = np.degrees(np.arctan2(-side * kingpin[1], kingpin[2]))
    return float(camber), float(toe), float(caster), float(inclination)


def camber_of(spin: np.ndarray, side: float) -> np.ndarray:
    """Camber (deg, + top outward) from the wheel's outward spin axis, (3,) or (3, ...)
    (any length: only its direction counts), of a corner on ``side``."""
    return np.degrees(np.arctan2(-spin[2], side * spin[1]))


def at_ground(
    centre: np.ndarray,
    spin: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    radius_m: float,
    side: float,
) -> tuple[np.ndarray, float, float]:
    """Where the wheel meets the ground, and the kingpin axis's offsets there: (the
    contact point (3,): ``radius_m`` below the wheel centre in the wheel's plane, the
    scrub radius (m, + where the kingpin axis meets the ground inboard of the contact
    point), the mechanical trail (m, + where it meets the ground ahead of it)). The
    ground is the horizontal plane through the contact point; ``spin`` the outward
    spin axis (3,), ``low`` and ``high`` (3,) two points of the kingpin axis."""
    down = np.array([0.0, 0.0, -1.0])
    down = down - (down @ spin) * spin / (spin @ spin)
    contact = centre + radius_m * down / np.linalg.norm(down)
    axis = high - low
    meets = low + (contact[2] - low[2]) / axis[2] * axis
    return contact, float(side * (contact[1] - meets[1])), float(meets[0] - contact[0])


def roll_centre_height(contact_y: np.ndarray, dy_dz: np.ndarray) -> np.ndarray:
    """The kinematic roll centre's height above the ground (m), from the contact point's
    lateral position y (m, the vehicle's centre plane at y = 0) and its lateral motion
    per unit of its vertical motion: in the front view the instant centre lies on the
    line through the contact point normal to its path, which meets the centre plane at
    y dy/dz above the contact point (either side, the same sign)."""
    return contact_y * dy_dz


def ground_rows(
    contacts: np.ndarray, at_design: tuple[np.ndarray, np.ndarray]
) -> tuple[np.ndarray, float]:
    """The roll centre's height over a sweep (n,) from its contact points (n, 3) (the
    derivative along the sweep; a sweep of one travel gives NaN), and at the design
    from the contact points (3,) a step below and above it."""
    if len(contacts) > 1:
        slope = np.gradient(contacts[:, 1], contacts[:, 2])
    else:
        slope = np.full(1, np.nan)
    below, above = at_design
    middle = (below + above) / 2
    design = roll_centre_height(middle[1], (above[1] - below[1]) / (above[2] - below[2]))
    return roll_centre_height(contacts[:, 1], slope), float(design)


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
        motion_ratio_design: the motion ratio at the design position (the same
            central difference of the spring's length).
        tyre_radius_m: the loaded radius the ground quantities take (None: not given,
            and they are None).
        roll_centre_height_m, scrub_radius_m, trail_m: per travel (:func:`at_ground`,
            :func:`roll_centre_height`), m.
        roll_centre_height_design_m: the roll centre's height at the design position.
        wheel_rate_n_per_m: per travel, the spring's rate through the motion ratio,
            k MR^2 (N/m of wheel travel), when the file gives the spring (None else).
        wheel_rate_design_n_per_m: the same at the design position.
        points_m: every hardpoint over the sweep, name -> (n, 3) m (the 3D replay).
        spin_axis: the wheel's outward spin axis over the sweep, (n, 3).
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
    motion_ratio_design: float = float("nan")
    tyre_radius_m: float | None = None
    roll_centre_height_m: np.ndarray | None = None
    scrub_radius_m: np.ndarray | None = None
    trail_m: np.ndarray | None = None
    roll_centre_height_design_m: float | None = None
    wheel_rate_n_per_m: np.ndarray | None = None
    wheel_rate_design_n_per_m: float | None = None
    points_m: dict[str, np.ndarray] | None = None
    spin_axis: np.ndarray | None = None

    def as_json(self) -> dict:
        """The sweep as the ``suspga kinematics --json`` object."""
        out = {
            k: getattr(self, k).tolist()
            for k in ("travel_m", "camber_deg", "toe_deg", "caster_deg", "kingpin_deg",
                      "spring_length_m", "motion_ratio", "closure_error_m")
        }  # fmt: skip
        out["camber_gain_deg_per_m"] = self.camber_gain_deg_per_m
        out["bump_steer_deg_per_m"] = self.bump_steer_deg_per_m
        out["motion_ratio_design"] = self.motion_ratio_design
        if self.tyre_radius_m is not None:
            out["tyre_radius_m"] = self.tyre_radius_m
            for k in ("roll_centre_height_m", "scrub_radius_m", "trail_m"):
                out[k] = getattr(self, k).tolist()
            out["roll_centre_height_design_m"] = self.roll_centre_height_design_m
        if self.wheel_rate_n_per_m is not None:
            out["wheel_rate_n_per_m"] = self.wheel_rate_n_per_m.tolist()
            out["wheel_rate_design_n_per_m"] = self.wheel_rate_design_n_per_m
        return out

    def with_spring(self, h: Hardpoints, design_lengths_m: tuple[float, float]) -> Kinematics:
        """The sweep with its wheel rate, k MR^2 (``Hardpoints.spring_rate``), and at the
        design from the spring's lengths a step below and above it; unchanged without
        a spring."""
        rate = h.spring_rate(self.spring_length_m)
        if rate is None:
            return self
        below, above = design_lengths_m
        ratio = (below - above) / (2 * GRADIENT_STEP_M)
        at_design = h.spring_rate(np.array([(below + above) / 2]))[0] * ratio**2
        return replace(
            self,
            wheel_rate_n_per_m=rate * self.motion_ratio**2,
            wheel_rate_design_n_per_m=float(at_design),
        )

    def with_ground(
        self,
        radius_m: float | None,
        side: float,
        rows: list[tuple[np.ndarray, ...]],
        design: tuple,
    ) -> Kinematics:
        """The sweep with its ground quantities, from each pose's (centre, spin, low,
        high) (:func:`at_ground`) and the two poses around the design, for a corner on
        ``side`` (+1 left, -1 right); unchanged without a radius."""
        if radius_m is None:
            return self
        ground = [at_ground(*row, radius_m, side) for row in rows]
        contacts = np.array([g[0] for g in ground])
        below, above = (at_ground(*row, radius_m, side)[0] for row in design)
        heights, at_design = ground_rows(contacts, (below, above))
        return replace(
            self,
            tyre_radius_m=radius_m,
            roll_centre_height_m=heights,
            scrub_radius_m=np.array([g[1] for g in ground]),
            trail_m=np.array([g[2] for g in ground]),
            roll_centre_height_design_m=at_design,
        )


class Locked(ValueError):
    """The linkage cannot reach a travel (it locks there)."""

    def __init__(self, travel_m: float, error_m: float):
        super().__init__(
            f"the linkage cannot reach a travel of {travel_m * 1e3:+.1f} mm "
            f"(loops {error_m:.2g} m open)"
        )
        self.travel_m = travel_m


def sweep(
    h: Hardpoints, low_m: float, high_m: float, steps: int, tyre_radius_m: float | None = None
) -> Kinematics:
    """The corner's kinematics in MuJoCo over travels from ``low_m`` to ``high_m`` (m,
    ``steps`` points), from the design outward, each pose settled from its neighbour's;
    the ground quantities with a tyre's loaded radius (m).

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
    kinematics = Kinematics(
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
        motion_ratio_design=(down.spring_length_m - up.spring_length_m) / span,
        points_m={name: np.array([p.points[name] for p in rows]) for name in h.points},
        spin_axis=np.array([p.axes[1] for p in rows]),
    )
    grounded = kinematics.with_ground(
        tyre_radius_m, h.side, [p.axes for p in rows], (down.axes, up.axes)
    )
    return grounded.with_spring(h, (down.spring_length_m, up.spring_length_m))
