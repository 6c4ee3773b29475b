"""Reading a vehicle's nonlinear components from its scenario (``vehicle.damper``,
``vehicle.spring``, ``vehicle.bump_stop``, ``vehicle.rebound_stop``, ``vehicle.tire``;
on a kind with several corners each section name takes the corner's prefix:
``vehicle.front_damper``) and any damper table file they name.

Each section's numbers become parameter values (``bump_low``, ``front_rebound_low``,
``bump_stop_clearance``...), so every one of them can also be a gene. Problems raise
:class:`~suspga.errors.InputError` naming the file and key.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from suspga.config.designs import PHYSICAL_LIMITS
from suspga.config.paths import scenario_path
from suspga.config.yaml_reader import Reader
from suspga.errors import InputError
from suspga.vehicles.components import (
    BILINEAR,
    COMPONENT_PARAMETERS,
    DAMPER_KINDS,
    SPRING_KINDS,
    CornerSpec,
    DamperCurve,
)

SECTIONS = ("damper", "spring", "bump_stop", "rebound_stop", "tire")
# component parameter -> (its section, its key there)
SECTION_OF = {
    **{name: ("damper", name) for name in (*BILINEAR, "motion_ratio")},
    "spring_k2": ("spring", "k2"),
    "spring_k3": ("spring", "k3"),
    **{
        f"{stop}_{key}": (stop, key)
        for stop in ("bump_stop", "rebound_stop")
        for key in ("clearance", "stiffness")
    },
}
MAX_TABLE_BYTES = 1024 * 1024
FORCE = ("force (N)", PHYSICAL_LIMITS["N"])
MAX_TABLE_POINTS = 10_000


# the kinds whose corners take nonlinear components (each has its nonlinear reference,
# ``reference.nonlinear``); the seat car's corner takes only a controller
COMPONENT_KINDS = (
    "quarter_car", "half_car", "full_car", "quarter_car_linkage", "half_car_linkage",
    "full_car_linkage",
)  # fmt: skip
# a linkage corner's: along its spring's line
LINE_SECTIONS = ("damper", "bump_stop", "rebound_stop", "tire")


def component_corners(kind: Any) -> tuple[Any, ...]:
    """The kind's corners that nonlinear components may attach to."""
    return kind.corners if kind.name in COMPONENT_KINDS else ()


def section_keys(corners: tuple[Any, ...]) -> set[str]:
    """Every ``vehicle:`` key the components of a kind's corners may use."""
    return {c.prefix + s for c in corners for s in (LINE_SECTIONS if c.line else SECTIONS)}


def read_corners(
    veh: Reader, corners: tuple[Any, ...], base_dir: Path
) -> tuple[tuple[tuple[str, CornerSpec], ...], dict[str, float]]:
    """The components chosen for each corner and the parameter values their sections
    give (name with the corner's prefix -> SI value)."""
    chosen: list[tuple[str, CornerSpec]] = []
    values: dict[str, float] = {}
    for corner in corners:
        spec, corner_values = _corner(veh, corner.prefix, base_dir, bool(corner.line))
        for name, value in corner_values.items():
            unit = COMPONENT_PARAMETERS[name][0]
            if abs(value) > PHYSICAL_LIMITS[unit]:
                section, field = SECTION_OF[name]
                raise veh.error(
                    f"{corner.prefix}{section}.{field}",
                    f"{value:g} {unit} is beyond any vehicle (at most {PHYSICAL_LIMITS[unit]:g})",
                )
        if spec.nonlinear:
            chosen.append((corner.prefix, spec))
        values.update({corner.prefix + k: v for k, v in corner_values.items()})
    return tuple(chosen), values


def _section(veh: Reader, key: str, allowed: set[str]) -> Reader | None:
    return Reader(veh.raw(key), veh.file, veh.sub(key), allowed) if veh.has(key) else None


def _corner(
    veh: Reader, prefix: str, base_dir: Path, line: bool = False
) -> tuple[CornerSpec, dict[str, float]]:
    """A corner's sections; ``line``: a linkage corner's, whose damper acts along the
    spring's line (its motion ratio the geometry's, not a key)."""
    values: dict[str, float] = {}
    damper, table, source = "linear", None, ""
    ratio = set() if line else {"motion_ratio"}
    r = _section(veh, prefix + "damper", {"kind", *BILINEAR, "path", *ratio})
    if r is not None:
        damper = r.choice("kind", DAMPER_KINDS)
        allowed = {"linear": {"kind"}, "bilinear": {"kind", *BILINEAR, *ratio}}.get(
            damper, {"kind", "path", *ratio}
        )
        r = Reader(r.data, r.file, r.key, allowed)
        for key in BILINEAR if damper == "bilinear" else ():
            if r.has(key):
                values[key] = r.number(key, positive=True)
        if damper != "linear" and r.has("motion_ratio"):
            values["motion_ratio"] = r.number("motion_ratio", positive=True)
        if damper == "table":
            path = scenario_path(r, "path", base_dir)
            source = str(path)
            curve = read_damper_table(path, file=r.file, key=r.sub("path"))
            table = (tuple(curve.velocity_mps.tolist()), tuple(curve.force_n.tolist()))
    spring, spring_table = "linear", None
    r = _section(veh, prefix + "spring", {"kind", "k2", "k3", "path"})
    if r is not None:
        spring = r.choice("kind", SPRING_KINDS)
        for key in ("k2", "k3"):
            if r.has(key):
                if spring != "progressive":
                    raise r.error(key, "only for kind: progressive")
                values["spring_" + key] = r.number(key, minimum=0.0)
        if spring == "table":
            path = scenario_path(r, "path", base_dir)
            x, f = read_stop_table(path, file=r.file, key=r.sub("path"), what="spring table")
            if np.any(np.diff(f) <= 0):
                raise InputError(
                    f"spring table {path.name}: its force must rise with the compression",
                    file=r.file,
                    key=r.sub("path"),
                )
            spring_table = (tuple(x.tolist()), tuple(f.tolist()))
        elif r.has("path"):
            raise r.error("path", "only for kind: table")
    stops, tables = {}, {}
    for stop in ("bump_stop", "rebound_stop"):
        r = _section(veh, prefix + stop, {"clearance", "stiffness", "table"})
        stops[stop] = r is not None
        tables[stop] = None
        if r is not None:
            if r.has("clearance"):
                clearance = r.number("clearance")
                if clearance < 0:
                    raise r.error(
                        "clearance", f"must be at least 0 m from ride height, got {clearance:g}"
                    )
                values[stop + "_clearance"] = clearance
            if r.has("table"):
                if r.has("stiffness"):
                    raise r.error("table", "give a stiffness or a table, not both")
                path = scenario_path(r, "table", base_dir)
                x, f = read_stop_table(path, file=r.file, key=r.sub("table"))
                tables[stop] = (tuple(x.tolist()), tuple(f.tolist()))
            elif r.has("stiffness"):
                values[stop + "_stiffness"] = r.number("stiffness", positive=True)
    r = _section(veh, prefix + "tire", {"lift_off"})
    lift_off = r.flag("lift_off", False) if r is not None else False
    spec = CornerSpec(
        damper=damper,
        table=table,
        table_source=source,
        spring=spring,
        spring_table=spring_table,
        bump_stop=stops["bump_stop"],
        rebound_stop=stops["rebound_stop"],
        bump_table=tables["bump_stop"],
        rebound_table=tables["rebound_stop"],
        lift_off=lift_off,
    )
    return spec, values


def _read_rows(
    path: Path, fail, limits: tuple[tuple[str, float], tuple[str, float]]
) -> tuple[np.ndarray, np.ndarray]:
    """Two columns of numbers: ``#`` comments and one header line allowed, commas or
    whitespace, a UTF-8 byte-order mark read as such; at least two rows, finite, each
    column within its physical limit (``limits``: (what, largest |value|) per column),
    the first column strictly rising."""
    try:
        if not path.is_file():
            raise fail("no such file" if not path.exists() else "not a regular file")
        if path.stat().st_size > MAX_TABLE_BYTES:
            raise fail(f"larger than {MAX_TABLE_BYTES} bytes")
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise fail(f"cannot read it ({exc})") from None
    rows: list[tuple[float, float]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        fields = line.split("#")[0].replace(",", " ").split()
        if not fields:
            continue
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if rows or number > 3:
                raise fail(f"line {number} is not two numbers: {line.strip()[:60]!r}") from None
            continue  # a header
        if len(values) != 2:
            raise fail(f"line {number} has {len(values)} columns, not 2")
        if not all(math.isfinite(v) for v in values):
            raise fail(f"line {number} has a non-finite value")
        rows.append((values[0], values[1]))
    if len(rows) < 2:
        raise fail(f"{len(rows)} point(s): a curve needs at least 2")
    if len(rows) > MAX_TABLE_POINTS:
        raise fail(f"{len(rows)} points exceed the limit {MAX_TABLE_POINTS}")
    x = np.array([r[0] for r in rows])
    y = np.array([r[1] for r in rows])
    for column, (what, limit) in zip((x, y), limits, strict=True):
        worst = float(np.max(np.abs(column)))
        if worst > limit:
            raise fail(f"{what} {worst:g} is beyond any vehicle (at most {limit:g})")
    steps = np.diff(x)
    if np.any(steps == 0):
        raise fail(f"{x[1:][steps == 0][0]:g} is repeated in the first column")
    if np.any(steps < 0):
        raise fail("the first column is not sorted (it must rise row by row)")
    return x, y


def read_stop_table(
    path: Path, *, file: str, key: str, what: str = "stop table"
) -> tuple[np.ndarray, np.ndarray]:
    """An elastomer stop's curve (deflection beyond contact, m; force, N) or a
    spring's (compression from its free length): from (0, 0), the force never falling.

    Raises:
        InputError: naming the scenario ``file``, ``key`` and the table's problem.
    """

    def fail(problem: str) -> InputError:
        return InputError(f"{what} {path.name}: {problem}", file=file, key=key)

    x, f = _read_rows(path, fail, (("deflection (m)", PHYSICAL_LIMITS["m"]), FORCE))
    if x[0] != 0.0 or f[0] != 0.0:
        raise fail(f"must start at (0 m, 0 N), the first contact; starts at ({x[0]:g}, {f[0]:g})")
    if np.any(np.diff(f) < 0):
        raise fail("force falls as the deflection grows")
    return x, f


def read_damper_table(path: Path, *, file: str, key: str) -> DamperCurve:
    """A damper-dyno export: two columns, velocity (m/s) and force (N), both positive in
    extension; ``#`` comments and one header line allowed, commas or whitespace.

    The curve must pass through 0 (inserted by interpolation if no row has v = 0),
    span both compression and extension, and resist its motion everywhere with a
    force that never falls as the velocity rises.

    Raises:
        InputError: naming the scenario ``file``, ``key`` and the table's problem.
    """

    def fail(problem: str) -> InputError:
        return InputError(f"damper table {path.name}: {problem}", file=file, key=key)

    v, f = _read_rows(path, fail, (("velocity (m/s)", PHYSICAL_LIMITS["m/s"]), FORCE))
    if not (v[0] < 0 < v[-1]):
        raise fail("must span compression (v < 0) and extension (v > 0)")
    wrong = f * v < 0
    if wrong.any():
        i = int(np.flatnonzero(wrong)[0])
        raise fail(
            f"force {f[i]:g} N at {v[i]:g} m/s pushes along the motion "
            "(a damper's force has its velocity's sign)"
        )
    if np.any(np.diff(f) < 0):
        raise fail("force falls as the velocity rises (the curve must not decrease)")
    if 0.0 not in v:
        i = int(np.searchsorted(v, 0.0))
        f0 = f[i - 1] + (0.0 - v[i - 1]) * (f[i] - f[i - 1]) / (v[i] - v[i - 1])
        if abs(f0) > 1e-9 * max(abs(f[0]), abs(f[-1])):
            raise fail(f"force at rest interpolates to {f0:g} N, not 0")
        v, f = np.insert(v, i, 0.0), np.insert(f, i, 0.0)
    elif f[v == 0.0][0] != 0.0:
        raise fail(f"force at v = 0 is {f[v == 0.0][0]:g} N, not 0")
    return DamperCurve(v, f)
