"""A linkage corner's hardpoints, from the files engineers share: Project Chrono::Vehicle's
suspension JSON (``Template: DoubleWishbone`` or ``MacPhersonStrut``) or the same points
in YAML. Coordinates in the suspension's frame (m; x forward, y left, z up), the left
corner given, the right its mirror in y (:meth:`Hardpoints.mirrored`). Problems raise
:class:`~suspga.errors.InputError` naming the file and the key.

The points (YAML keys; the Chrono JSON's in brackets):

- double wishbone: ``upper_arm_front``, ``upper_arm_back``, ``upper_arm_upright``
  [Upper Control Arm: Location Chassis Front / Back, Location Upright], the same for
  ``lower_arm_*`` [Lower Control Arm], ``tierod_chassis``, ``tierod_upright``
  [Tierod], ``spring_chassis``, ``spring_arm`` [Spring: the lower end on the lower
  arm], ``wheel_centre`` [Spindle: COM];
- MacPherson strut: ``lower_arm_front``, ``lower_arm_back``, ``lower_arm_upright``
  [Control Arm], ``tierod_chassis``, ``tierod_upright``, ``strut_chassis`` (the top
  mount), ``strut_upright`` [Spring: Location Chassis / Upright: the strut's line],
  ``wheel_centre``.

The wheel spins about +y (the left corner's outward axis) at the design position: the
files' camber and toe angles must be 0 here.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from suspga.config.yaml_reader import safe_load
from suspga.errors import InputError

TEMPLATES = ("double_wishbone", "macpherson")
POINTS = {
    "double_wishbone": (
        "upper_arm_front", "upper_arm_back", "upper_arm_upright",
        "lower_arm_front", "lower_arm_back", "lower_arm_upright",
        "tierod_chassis", "tierod_upright", "spring_chassis", "spring_arm", "wheel_centre",
    ),
    "macpherson": (
        "lower_arm_front", "lower_arm_back", "lower_arm_upright",
        "tierod_chassis", "tierod_upright", "strut_chassis", "strut_upright", "wheel_centre",
    ),
}  # fmt: skip
# Chrono's JSON: template -> point -> (section, key)
_CHRONO = {
    "DoubleWishbone": ("double_wishbone", {
        "upper_arm_front": ("Upper Control Arm", "Location Chassis Front"),
        "upper_arm_back": ("Upper Control Arm", "Location Chassis Back"),
        "upper_arm_upright": ("Upper Control Arm", "Location Upright"),
        "lower_arm_front": ("Lower Control Arm", "Location Chassis Front"),
        "lower_arm_back": ("Lower Control Arm", "Location Chassis Back"),
        "lower_arm_upright": ("Lower Control Arm", "Location Upright"),
        "tierod_chassis": ("Tierod", "Location Chassis"),
        "tierod_upright": ("Tierod", "Location Upright"),
        "spring_chassis": ("Spring", "Location Chassis"),
        "spring_arm": ("Spring", "Location Arm"),
        "wheel_centre": ("Spindle", "COM"),
    }),
    "MacPhersonStrut": ("macpherson", {
        "lower_arm_front": ("Control Arm", "Location Chassis Front"),
        "lower_arm_back": ("Control Arm", "Location Chassis Back"),
        "lower_arm_upright": ("Control Arm", "Location Upright"),
        "tierod_chassis": ("Tierod", "Location Chassis"),
        "tierod_upright": ("Tierod", "Location Upright"),
        "strut_chassis": ("Spring", "Location Chassis"),
        "strut_upright": ("Spring", "Location Upright"),
        "wheel_centre": ("Spindle", "COM"),
    }),
}  # fmt: skip
# how a corner is drawn: link -> its hardpoints in drawing order, per template; the
# spring's two ends; each link's colour
LINKS = {
    "double_wishbone": {
        "lower_arm": ("lower_arm_front", "lower_arm_upright", "lower_arm_back"),
        "upper_arm": ("upper_arm_front", "upper_arm_upright", "upper_arm_back"),
        "upright": ("lower_arm_upright", "wheel_centre", "upper_arm_upright"),
        "steering_arm": ("wheel_centre", "tierod_upright"),
        "tierod": ("tierod_chassis", "tierod_upright"),
    },
    "macpherson": {
        "lower_arm": ("lower_arm_front", "lower_arm_upright", "lower_arm_back"),
        "upright": ("lower_arm_upright", "wheel_centre", "strut_upright"),
        "strut": ("strut_chassis", "strut_upright"),
        "steering_arm": ("wheel_centre", "tierod_upright"),
        "tierod": ("tierod_chassis", "tierod_upright"),
    },
}
SPRING = {"double_wishbone": ("spring_chassis", "spring_arm"),
          "macpherson": ("strut_chassis", "strut_upright")}  # fmt: skip
COLOURS = {
    "lower_arm": (0.20, 0.45, 0.80), "upper_arm": (0.20, 0.65, 0.45),
    "upright": (0.85, 0.45, 0.10), "steering_arm": (0.85, 0.45, 0.10),
    "tierod": (0.60, 0.20, 0.70), "strut": (0.45, 0.45, 0.45),
}  # fmt: skip
MIN_LENGTH_M = 1e-3  # a link (arm, tie rod, strut) shorter than this is refused
MAX_COORDINATE_M = 5.0  # a hardpoint further than this from the frame's origin is refused


@dataclass(frozen=True)
class Hardpoints:
    """A corner's hardpoints.

    Attributes:
        template: one of :data:`TEMPLATES`.
        points: point name (:data:`POINTS`) -> (3,) position, m.
        source: the file they came from.
        side: +1 for the left corner (as given), -1 for its mirror.
        tyre_radius_m: the tyre's loaded radius (m; YAML ``tyre_radius``), for the
            ground quantities of a sweep (roll centre, scrub radius, trail); None if
            the file gives none (Chrono's suspension JSON does not: its tyre is a file
            of its own).
        spring: (free length m, compressions m, forces N) of the spring's force curve
            (a linear spring: compressions (0, 1), forces (0, k)), for the wheel rate;
            None if the file gives none.
    """

    template: str
    points: Mapping[str, np.ndarray]
    source: str = "<memory>"
    side: float = 1.0
    tyre_radius_m: float | None = None
    spring: tuple[float, tuple[float, ...], tuple[float, ...]] | None = None

    def spring_rate(self, length_m: np.ndarray) -> np.ndarray | None:
        """The spring's rate (N/m) at its lengths (m), (n,): its coefficient, or the
        slope of its force curve at the compression free length - length; None without
        a spring."""
        if self.spring is None:
            return None
        free, compression, force = self.spring
        slope = np.gradient(np.array(force), np.array(compression))
        return np.interp(free - np.asarray(length_m, dtype=float), compression, slope)

    def mirrored(self) -> Hardpoints:
        """The right corner: every point mirrored in y."""
        flip = np.array([1.0, -1.0, 1.0])
        points = {k: v * flip for k, v in self.points.items()}
        return replace(self, points=points, side=-self.side)

    def moved(self, changes: Mapping[str, float]) -> Hardpoints:
        """The hardpoints with coordinates changed: ``{"tierod_chassis.z": 0.06}``."""
        points = {k: v.copy() for k, v in self.points.items()}
        for dotted, value in changes.items():
            name, _, axis = dotted.partition(".")
            if name not in points or axis not in ("x", "y", "z"):
                raise InputError(
                    "not a hardpoint coordinate (name.x, .y or .z)", file=self.source, key=dotted
                )
            points[name]["xyz".index(axis)] = float(value)
        return replace(self, points=points)


def load(path: str | Path) -> Hardpoints:
    """The hardpoints of a Chrono JSON file (``.json``) or a YAML one (anything else:
    ``template:`` and ``points: {name: [x, y, z]}``), checked."""
    path = Path(path)
    source = str(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", file=source) from None
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except ValueError as exc:
            raise InputError(f"not JSON ({exc})", file=source) from None
        template, raw = _from_chrono(data, source)
        keys = {name: ".".join(k) for name, k in _CHRONO[data["Template"]][1].items()}
        section = data.get("Spring") if isinstance(data.get("Spring"), dict) else {}
        spring = _spring(
            section.get("Spring Coefficient"), section.get("Spring Curve Data"),
            section.get("Free Length"), source,
            ("Spring.Spring Coefficient", "Spring.Spring Curve Data", "Spring.Free Length"),
        )  # fmt: skip
        return replace(_checked(template, raw, source, keys), spring=spring)
    data = safe_load(text)
    if not isinstance(data, dict):
        raise InputError("must be a mapping with template and points", file=source)
    template = data.get("template")
    if template not in TEMPLATES:
        raise InputError(f"must be one of {', '.join(TEMPLATES)}", file=source, key="template")
    raw = data.get("points")
    if not isinstance(raw, dict):
        raise InputError("must be a mapping of point -> [x, y, z]", file=source, key="points")
    unknown = sorted(set(data) - {"template", "points", "tyre_radius", "spring"})
    if unknown:
        raise InputError("unknown key (template, points, tyre_radius, spring)", file=source,
                         key=str(unknown[0]))  # fmt: skip
    radius = data.get("tyre_radius")
    if radius is not None:
        radius = check_tyre_radius(radius, source, "tyre_radius")
    spring = None
    if "spring" in data:
        section = data["spring"]
        if not isinstance(section, dict) or set(section) - {"rate", "curve", "free_length"}:
            raise InputError("must be {rate: N/m} or {free_length: m, curve: [[m, N], ...]}",
                             file=source, key="spring")  # fmt: skip
        spring = _spring(
            section.get("rate"), section.get("curve"), section.get("free_length"), source,
            ("spring.rate", "spring.curve", "spring.free_length"),
        )  # fmt: skip
    return replace(_checked(template, raw, source), tyre_radius_m=radius, spring=spring)


def _spring(
    rate: Any, curve: Any, free: Any, source: str, keys: tuple[str, str, str]
) -> tuple[float, tuple[float, ...], tuple[float, ...]] | None:
    """A spring's (free length, compressions, forces) from a rate (N/m) or a curve of
    [compression m, force N] rows with a free length (m); None if neither is given."""

    def number(value: Any, key: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError("must be a number", file=source, key=key)
        if not (np.isfinite(value) and value > 0):
            raise InputError("must be positive", file=source, key=key)
        return float(value)

    if rate is not None and curve is not None:
        raise InputError("a rate or a curve, not both", file=source, key=keys[0])
    if rate is not None:
        return (number(free, keys[2]) if free is not None else 0.0, (0.0, 1.0),
                (0.0, number(rate, keys[0])))  # fmt: skip
    if curve is None:
        return None
    try:
        table = np.array(curve, dtype=float)
    except (TypeError, ValueError):
        table = np.zeros((0, 0))
    if table.ndim != 2 or table.shape[1] != 2 or len(table) < 2 or not np.all(np.isfinite(table)):
        raise InputError("must be [compression m, force N] rows, two or more", file=source,
                         key=keys[1])  # fmt: skip
    if np.any(np.diff(table[:, 0]) <= 0):
        raise InputError("compressions must increase", file=source, key=keys[1])
    if free is None:
        raise InputError("missing (a curve needs the spring's free length)", file=source,
                         key=keys[2])  # fmt: skip
    return number(free, keys[2]), tuple(table[:, 0].tolist()), tuple(table[:, 1].tolist())


MAX_TYRE_RADIUS_M = 2.0


def check_tyre_radius(value: Any, source: str, key: str) -> float:
    """A tyre's loaded radius (m): a positive finite number up to MAX_TYRE_RADIUS_M."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError("must be a number (m)", file=source, key=key)
    if not (np.isfinite(value) and 0 < value <= MAX_TYRE_RADIUS_M):
        raise InputError(f"must lie within 0 and {MAX_TYRE_RADIUS_M:g} m", file=source, key=key)
    return float(value)


def _from_chrono(data: Any, source: str) -> tuple[str, dict[str, Any]]:
    if not isinstance(data, dict) or data.get("Template") not in _CHRONO:
        raise InputError(
            f"must be one of {', '.join(_CHRONO)} (a Chrono::Vehicle suspension)",
            file=source,
            key="Template",
        )
    template, keys = _CHRONO[data["Template"]]
    for angle in ("Camber Angle (deg)", "Toe Angle (deg)"):
        if float(data.get(angle, 0.0) or 0.0) != 0.0:
            raise InputError("a static angle is not read yet: must be 0", file=source, key=angle)
    raw = {}
    for name, (section, key) in keys.items():
        value = (data.get(section) or {}).get(key) if isinstance(data.get(section), dict) else None
        if value is not None:
            raw[name] = value
    return template, raw


def _checked(
    template: str, raw: Mapping[str, Any], source: str, keys: Mapping[str, str] | None = None
) -> Hardpoints:
    """The points checked; ``keys``: each point's key in the file (default
    ``points.<name>``)."""

    def key_of(name: str) -> str:
        return (keys or {}).get(name, f"points.{name}")

    points = {}
    for name in POINTS[template]:
        value = raw.get(name)
        key = key_of(name)
        if value is None:
            raise InputError("missing (a required hardpoint)", file=source, key=key)
        try:
            point = np.array(value, dtype=float)
        except (TypeError, ValueError):
            point = np.array([np.nan])
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise InputError("must be three finite numbers [x, y, z] (m)", file=source, key=key)
        if np.max(np.abs(point)) > MAX_COORDINATE_M:
            raise InputError(
                f"{np.max(np.abs(point)):g} m from the origin is beyond any corner",
                file=source,
                key=key,
            )
        points[name] = point
    unknown = sorted(set(raw) - set(POINTS[template]))
    if unknown:
        raise InputError("unknown hardpoint", file=source, key=key_of(unknown[0]))
    for a, b in _LINKS[template]:
        if np.linalg.norm(points[a] - points[b]) < MIN_LENGTH_M:
            raise InputError(
                f"{a} and {b} coincide: a link of zero length", file=source, key=key_of(b)
            )
    return Hardpoints(template, points, source)


_LINKS = {
    "double_wishbone": (
        ("upper_arm_front", "upper_arm_back"), ("upper_arm_front", "upper_arm_upright"),
        ("lower_arm_front", "lower_arm_back"), ("lower_arm_front", "lower_arm_upright"),
        ("tierod_chassis", "tierod_upright"), ("upper_arm_upright", "lower_arm_upright"),
    ),
    "macpherson": (
        ("lower_arm_front", "lower_arm_back"), ("lower_arm_front", "lower_arm_upright"),
        ("tierod_chassis", "tierod_upright"), ("strut_chassis", "strut_upright"),
    ),
}  # fmt: skip
