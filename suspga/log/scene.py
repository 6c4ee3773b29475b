"""The 3D replay in Foxglove: a kind's :class:`~suspga.vehicles.base.Rig` as
``foxglove.FrameTransforms`` and ``foxglove.SceneUpdate`` messages.

The kind says what moves where (boxes, wheels, springs, in the world frame); this
module only draws: the road as a line, wheels as cylinders, bodies as boxes locked
to their frames, springs as zig-zag lines.

The scene is complete at every instant, also after a seek (when the viewer replays
only the latest message of each topic before the new time): everything that does not
change shape (the road, the wheels, the bodies, locked to their frames) is one message
on its own topic, ``/scene/static``; each frame's springs go to ``/scene`` and each
frame's transforms, with a ``ground`` frame under the car for a grid that follows
it, to ``/tf``. Every transform and entity carries its log time.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from foxglove import messages as fm

from suspga.roads.profile import RoadInput
from suspga.vehicles.base import WHEEL_RADIUS_M, Box, Rig

NS = 1_000_000_000
REPLAY_RATE_HZ = 50.0  # 3D replay frames
_IDENTITY = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
_ORIGIN = fm.Pose(position=fm.Vector3(x=0.0, y=0.0, z=0.0), orientation=_IDENTITY)


STATIC, MOVING, TF = "/scene/static", "/scene", "/tf"  # the replay's topics
GROUND_FRAME = "ground"  # under the car's first body, on the road datum


def frames(rig: Rig, road: RoadInput, start_ns: int, tracks: Mapping[str, RoadInput] | None = None):
    """The replay at ``REPLAY_RATE_HZ``: first the static scene (road, wheels, bodies),
    then per frame its transforms and spring entities.

    Args:
        rig: what moves where.
        road: the front wheels' road input (the centreline).
        start_ns: the log time of t = 0, ns.
        tracks: wheel path -> its road input, for a rig with ``tracks`` (a road line
            for each at its lateral position); None: one road line.

    Yields:
        (topic, log time in ns, message): ``/scene/static`` once, then ``/tf``
        (``FrameTransforms``) and ``/scene`` (``SceneUpdate``) per frame.
    """
    stamp = _stamp(start_ns)
    lines = {0.0: road}
    if rig.tracks and tracks:
        lines = {y: tracks[name] for name, y in rig.tracks.items()}
    static = [
        *(_road_entity(r, stamp, y, len(lines) > 1) for y, r in lines.items()),
        *(_wheel_entity(name, stamp) for name, _, _ in rig.wheels),
        *(_box_entity(b, stamp) for b in rig.boxes),
    ]
    yield STATIC, start_ns, fm.SceneUpdate(entities=static)
    step = max(1, round(1.0 / (REPLAY_RATE_HZ * road.timestep_s)))
    lead = rig.boxes[0]
    for k in range(0, road.nstep, step):
        t_ns = start_ns + round(float(road.time_s[k]) * NS)
        stamp = _stamp(t_ns)
        transforms = [
            _transform(
                b.frame, float(b.x[k]), float(b.z[k]), float(b.pitch[k]), stamp,
                roll=0.0 if b.roll is None else float(b.roll[k]),
            )
            for b in rig.boxes
        ]  # fmt: skip
        transforms += [
            _transform(name, float(x[k]), float(z[k]), 0.0, stamp, y=rig.wheel_y.get(name, 0.0))
            for name, x, z in rig.wheels
        ]
        transforms.append(_transform(GROUND_FRAME, float(lead.x[k]), 0.0, 0.0, stamp))
        yield TF, t_ns, fm.FrameTransforms(transforms=transforms)
        coils = [
            _line_entity(
                f"spring_{i}",
                _coil(float(s.x[k]), float(s.low[k]), float(s.high[k]), y=s.y),
                STOP_RGB if s.engaged is not None and s.engaged[k] else SPRING_RGB,
                0.06,
                stamp,
            )
            for i, s in enumerate(rig.springs)
        ]
        coils += [
            _contact_entity(
                name, float(x[k]), float(z[k]), rig.airborne[name][k],
                *_nearest(lines, rig.wheel_y.get(name, 0.0)), stamp,
            )
            for name, x, z in rig.wheels
            if name in rig.airborne
        ]  # fmt: skip
        yield MOVING, t_ns, fm.SceneUpdate(entities=coils)


SPRING_RGB = (0.85, 0.6, 0.2)
STOP_RGB = (0.85, 0.1, 0.1)  # a spring whose bump or rebound stop is engaged
AIR_RGB = (0.9, 0.1, 0.1)  # the gap under a wheel off the road


def _nearest(lines: Mapping[float, RoadInput], y: float) -> tuple[float, RoadInput]:
    """The road line nearest a lateral position: (its y, its road input)."""
    y_line = min(lines, key=lambda line: abs(line - y))
    return y_line, lines[y_line]


def _contact_entity(
    wheel: str,
    x: float,
    z: float,
    airborne: bool,
    y: float,
    road: RoadInput,
    stamp: fm.Timestamp,
) -> fm.SceneEntity:
    """Under a wheel (on the road line at ``y``): its contact patch on the road (dark),
    or, when the tyre is off the road, a red line across the gap up to the wheel."""
    ground = float(np.interp(x, road.distance_m, road.elevation_m))
    if airborne:
        points = [fm.Point3(x=x, y=y, z=ground), fm.Point3(x=x, y=y, z=z - WHEEL_RADIUS_M)]
        return _line_entity(f"contact_{wheel}", points, AIR_RGB, 0.05, stamp)
    points = [fm.Point3(x=x - 0.1, y=y, z=ground), fm.Point3(x=x + 0.1, y=y, z=ground)]
    return _line_entity(f"contact_{wheel}", points, (0.1, 0.1, 0.1), 0.05, stamp)


def _stamp(t_ns: int) -> fm.Timestamp:
    return fm.Timestamp(sec=t_ns // NS, nsec=t_ns % NS)


def _transform(
    frame: str,
    x: float,
    z: float,
    pitch: float,
    stamp: fm.Timestamp,
    *,
    y: float = 0.0,
    roll: float = 0.0,
) -> fm.FrameTransform:
    """A frame at (x, y, z) in the world, rotated by ``pitch`` about y, then by ``roll``
    about its own x (rad): the quaternion q_y(pitch) q_x(roll)."""
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    return fm.FrameTransform(
        timestamp=stamp,
        parent_frame_id="world",
        child_frame_id=frame,
        translation=fm.Vector3(x=x, y=y, z=z),
        rotation=fm.Quaternion(
            x=float(cp * sr), y=float(sp * cr), z=float(-sp * sr), w=float(cp * cr)
        ),
    )


def _line_entity(
    name: str,
    points: list[fm.Point3],
    rgb: tuple[float, float, float],
    thickness: float,
    stamp: fm.Timestamp,
) -> fm.SceneEntity:
    return fm.SceneEntity(
        timestamp=stamp,
        frame_id="world",
        id=name,
        lines=[
            fm.LinePrimitive(
                type=fm.LinePrimitiveLineType.LineStrip,
                pose=_ORIGIN,
                thickness=thickness,
                scale_invariant=False,
                points=points,
                color=fm.Color(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0),
            )
        ],
    )


def _road_entity(
    road: RoadInput, stamp: fm.Timestamp, y: float = 0.0, named_by_y: bool = False
) -> fm.SceneEntity:
    """The road surface under a wheel path at lateral position ``y`` (at most about
    4,000 points); ``named_by_y``: one of several lines, ``road_left``/``road_right``."""
    x = road.distance_m[:: max(1, len(road.distance_m) // 4000)]
    z = np.interp(x, road.distance_m, road.elevation_m)
    points = [fm.Point3(x=float(a), y=y, z=float(b)) for a, b in zip(x, z, strict=True)]
    name = ("road_left" if y > 0 else "road_right") if named_by_y else "road"
    return _line_entity(name, points, (0.3, 0.3, 0.3), 0.05, stamp)


def _wheel_entity(frame: str, stamp: fm.Timestamp) -> fm.SceneEntity:
    return fm.SceneEntity(
        timestamp=stamp,
        frame_id=frame,
        id=frame,
        frame_locked=True,
        cylinders=[
            fm.CylinderPrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.0, y=0.0, z=0.0),
                    orientation=fm.Quaternion(x=0.7071068, y=0.0, z=0.0, w=0.7071068),
                ),
                size=fm.Vector3(x=2 * WHEEL_RADIUS_M, y=2 * WHEEL_RADIUS_M, z=0.2),
                bottom_scale=1.0,
                top_scale=1.0,
                color=fm.Color(r=0.1, g=0.1, b=0.1, a=1.0),
            )
        ],
    )


def _box_entity(box: Box, stamp: fm.Timestamp) -> fm.SceneEntity:
    """A box whose underside is ``box.bottom`` m above its frame."""
    length, width, height = box.size
    return fm.SceneEntity(
        timestamp=stamp,
        frame_id=box.frame,
        id=box.frame,
        frame_locked=True,
        cubes=[
            fm.CubePrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.0, y=0.0, z=box.bottom + height / 2),
                    orientation=_IDENTITY,
                ),
                size=fm.Vector3(x=length, y=width, z=height),
                color=fm.Color(r=box.rgb[0], g=box.rgb[1], b=box.rgb[2], a=1.0),
            )
        ],
    )


def _coil(
    x: float, z_low: float, z_high: float, turns: int = 6, *, y: float = 0.0
) -> list[fm.Point3]:
    """A zig-zag spring between two heights at distance x, lateral position y (world
    frame)."""
    z = np.linspace(z_low, z_high, 2 * turns + 1)
    offset = (
        0.12
        * np.where(np.arange(z.size) % 2 == 0, 0.0, 1.0)
        * np.where(np.arange(z.size) % 4 == 1, 1.0, -1.0)
    )
    return [fm.Point3(x=x + float(o), y=y, z=float(h)) for o, h in zip(offset, z, strict=True)]
