"""A linkage corner's kinematics sweep as an MCAP log (``suspga kinematics --log``), an
edge module like :mod:`suspga.log.writer`.

Each travel of the sweep is one frame, :data:`FRAME_S` apart from the lowest travel to
the highest, so that the viewer's Play runs the wheel up through its travel:

- metadata ``suspga``: ``log: kinematics``, the file, its template and side, the tyre's
  radius, the gradients at design, suspga's and MuJoCo's versions;
- attachment ``hardpoints`` (the file as given);
- ``/suspga/kinematics``: per travel, the K&C quantities (``Kinematics.as_json``'s
  per-travel keys, one value each; camber gain and bump steer at design in every
  message), the plots' source;
- ``/scene/static``: the chassis's pivots (spheres); ``/scene``: per travel, the lower
  and upper arms (or the strut), the upright, the tie rod, the spring as a coil and the
  wheel (a translucent cylinder on its spin axis), with a label of travel, camber and
  toe. Everything is in the suspension's frame (``world``: x forward, y left, z up);
- ``/tf``: one ``chassis`` frame, fixed at the world's origin (the 3D panel's frame).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from pathlib import Path

import foxglove
import mujoco
import numpy as np
from foxglove import channels
from foxglove import messages as fm
from foxglove.mcap import MCAPWriteOptions

from suspga import __version__
from suspga.linkage.hardpoints import COLOURS, LINKS, SPRING, Hardpoints
from suspga.linkage.kinematics import Kinematics
from suspga.log import scene
from suspga.log.schema import METADATA, SCHEMA_VERSION

TOPIC = "/suspga/kinematics"
FRAME_S = 0.1  # s between the sweep's travels in the log
LOG_KIND = "kinematics"  # the metadata's ``log`` value
# the per-travel keys every sweep has, then those with a tyre radius or a spring
SWEPT = (
    "travel_m", "camber_deg", "toe_deg", "caster_deg", "kingpin_deg", "spring_length_m",
    "motion_ratio", "closure_error_m",
)  # fmt: skip
PER_TRAVEL = (*SWEPT, "roll_centre_height_m", "scrub_radius_m", "trail_m", "wheel_rate_n_per_m")
AT_DESIGN = ("camber_gain_deg_per_m", "bump_steer_deg_per_m", "motion_ratio_design")
WHEEL_WIDTH_M = 0.25
CHASSIS_FRAME = "chassis"  # fixed at the world's origin (the suspension's frame)
SPRING_RGB = (0.80, 0.15, 0.15)
PIVOT_RGB = (0.15, 0.15, 0.15)


def chassis_points(h: Hardpoints) -> list[str]:
    """The hardpoints fixed to the chassis (the pivots the arms and tie rod turn about,
    the spring's or strut's top)."""
    from suspga.linkage.mjcf import CARRIED

    return [name for name in h.points if name not in CARRIED]


def write(path: Path, h: Hardpoints, k: Kinematics, source: Path, argv: Sequence[str]) -> None:
    """Writes the sweep ``k`` of corner ``h`` (read from ``source``) to ``path``, whole
    or not at all (a temporary file beside it, renamed when complete)."""
    start = time.time_ns()
    context = foxglove.Context()
    partial = path.with_name(f".{path.name}.tmp")
    partial.unlink(missing_ok=True)
    writer = foxglove.open_mcap(
        partial,
        context=context,
        writer_options=MCAPWriteOptions(
            calculate_chunk_crcs=True,
            calculate_data_section_crc=True,
            calculate_summary_section_crc=True,
            calculate_attachment_crcs=True,
        ),
    )
    gradients = {key: getattr(k, key) for key in AT_DESIGN}
    writer.write_metadata(METADATA, {
        "schema_version": str(SCHEMA_VERSION), "log": LOG_KIND, "file": str(source),
        "template": h.template, "side": str(h.side),
        "tyre_radius_m": "" if k.tyre_radius_m is None else repr(k.tyre_radius_m),
        "at_design": json.dumps(gradients), "command": json.dumps(list(argv)),
        "suspga": __version__, "mujoco": mujoco.__version__,
    })  # fmt: skip
    data = Path(source).read_bytes()
    writer.attach(log_time=start, create_time=start, name="hardpoints",
                  media_type="application/octet-stream", data=data)  # fmt: skip
    rows = foxglove.Channel(
        TOPIC,
        schema=foxglove.Schema(
            name="suspga.Kinematics", encoding="jsonschema",
            data=json.dumps(_schema(k)).encode(),
        ),
        message_encoding="json",
        context=context,
    )  # fmt: skip
    moving = channels.SceneUpdateChannel(scene.MOVING, context=context)
    static = channels.SceneUpdateChannel(scene.STATIC, context=context)
    static.log(_pivots(h, scene._stamp(start)), log_time=start)
    # the chassis frame, fixed in the world: the 3D panel's frame to look from
    frames = channels.FrameTransformsChannel(scene.TF, context=context)
    chassis = scene._transform(CHASSIS_FRAME, 0.0, 0.0, 0.0, scene._stamp(start))
    frames.log(fm.FrameTransforms(transforms=[chassis]), log_time=start)
    per_travel = k.as_json()
    for i in range(len(k.travel_m)):
        t = start + round(i * FRAME_S * scene.NS)
        row = {key: per_travel[key][i] for key in PER_TRAVEL if key in per_travel}
        rows.log({**row, **gradients}, log_time=t)
        moving.log(_frame(h, k, i, scene._stamp(t)), log_time=t)
    writer.close()
    os.replace(partial, path)


def _schema(k: Kinematics) -> dict:
    keys = [key for key in PER_TRAVEL if key in k.as_json()] + list(AT_DESIGN)
    return {
        "type": "object",
        "title": "one travel of a kinematics sweep (m, deg; SAE J670, the left corner)",
        "properties": {key: {"type": "number"} for key in keys},
    }


def _pivots(h: Hardpoints, stamp: fm.Timestamp) -> fm.SceneUpdate:
    spheres = [
        fm.SpherePrimitive(
            pose=fm.Pose(position=_vector(h.points[name]), orientation=scene._IDENTITY),
            size=fm.Vector3(x=0.03, y=0.03, z=0.03),
            color=_colour(PIVOT_RGB),
        )
        for name in chassis_points(h)
    ]
    entity = fm.SceneEntity(timestamp=stamp, frame_id="world", id="chassis_pivots",
                            spheres=spheres)  # fmt: skip
    return fm.SceneUpdate(entities=[entity])


def _frame(h: Hardpoints, k: Kinematics, i: int, stamp: fm.Timestamp) -> fm.SceneUpdate:
    """The linkage at travel i: its links, the spring, the wheel and a label."""
    at = {name: points[i] for name, points in k.points_m.items()}
    entities = [
        scene._line_entity(link, [_point(at[n]) for n in names], COLOURS[link], 0.025, stamp)
        for link, names in LINKS[h.template].items()
    ]
    top, bottom = (at[n] for n in SPRING[h.template])
    entities.append(scene._line_entity("spring", _coil(top, bottom), SPRING_RGB, 0.012, stamp))
    centre, spin = at["wheel_centre"], k.spin_axis[i]
    radius = k.tyre_radius_m or 0.35
    entities.append(fm.SceneEntity(
        timestamp=stamp, frame_id="world", id="wheel",
        cylinders=[fm.CylinderPrimitive(
            pose=fm.Pose(position=_vector(centre), orientation=_z_to(spin)),
            size=fm.Vector3(x=2 * radius, y=2 * radius, z=WHEEL_WIDTH_M),
            bottom_scale=1.0, top_scale=1.0, color=_colour((0.1, 0.1, 0.1), 0.3),
        )],
        texts=[fm.TextPrimitive(
            pose=fm.Pose(position=_vector(centre + np.array([0.0, -0.35 * h.side, radius + 0.15])),
                         orientation=scene._IDENTITY),
            billboard=True, font_size=16.0, scale_invariant=True, color=_colour((0, 0, 0)),
            text=(f"travel {k.travel_m[i] * 1e3:+.0f} mm   camber {k.camber_deg[i]:+.2f} deg"
                  f"   toe {k.toe_deg[i]:+.2f} deg"),
        )],
    ))  # fmt: skip
    return fm.SceneUpdate(entities=entities)


def _coil(top: np.ndarray, bottom: np.ndarray, turns: int = 8, radius: float = 0.04):
    """A helix of ``turns`` between two points (3,), m."""
    axis = bottom - top
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]  # the axis least along the spring
    u = np.cross(axis, helper)
    u = u / np.linalg.norm(u)
    v = np.cross(axis / np.linalg.norm(axis), u)
    s = np.linspace(0.0, 1.0, 24 * turns + 1)
    angle = 2 * np.pi * turns * s
    points = (
        top + s[:, None] * axis + radius * (np.cos(angle)[:, None] * u + np.sin(angle)[:, None] * v)
    )
    return [_point(p) for p in points]


def _z_to(direction: np.ndarray) -> fm.Quaternion:
    """The rotation taking +z (a cylinder's axis) onto ``direction`` (3,)."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    z = np.array([0.0, 0.0, 1.0])
    w = 1.0 + float(z @ d)
    xyz = np.cross(z, d)
    if w < 1e-9:  # opposite: a half turn about x
        return fm.Quaternion(x=1.0, y=0.0, z=0.0, w=0.0)
    q = np.r_[xyz, w] / np.linalg.norm(np.r_[xyz, w])
    return fm.Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def _vector(p: np.ndarray) -> fm.Vector3:
    return fm.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def _point(p: np.ndarray) -> fm.Point3:
    return fm.Point3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def _colour(rgb: Sequence[float], alpha: float = 1.0) -> fm.Color:
    return fm.Color(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=alpha)


def sweep_of(rows: Sequence[dict], metadata: dict[str, str]) -> Kinematics:
    """The sweep a kinematics log holds (its ``/suspga/kinematics`` messages in order, its
    metadata), for ``suspga report``: the K&C curves (no hardpoints)."""

    def column(key: str) -> np.ndarray | None:
        if key not in rows[0]:
            return None
        return np.array([np.nan if r[key] is None else r[key] for r in rows], dtype=float)

    design = json.loads(metadata["at_design"])
    radius = metadata.get("tyre_radius_m") or None
    return Kinematics(
        **{key: column(key) for key in SWEPT},
        **design,
        tyre_radius_m=None if radius is None else float(radius),
        roll_centre_height_m=column("roll_centre_height_m"),
        scrub_radius_m=column("scrub_radius_m"),
        trail_m=column("trail_m"),
        wheel_rate_n_per_m=column("wheel_rate_n_per_m"),
    )
