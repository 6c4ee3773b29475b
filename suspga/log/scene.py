"""The 3D replay in Foxglove: a kind's :class:`~suspga.vehicles.base.Rig` as
``foxglove.FrameTransforms`` and ``foxglove.SceneUpdate`` messages.

The kind says what moves where (boxes, wheels, springs, a linkage's links, in the
world frame); this module only draws: the road as a line, wheels as cylinders, bodies
as boxes locked to their frames, springs as zig-zag lines, links as lines through
their points.

Vertical motion is drawn exaggerated when it is small (:func:`exaggeration`: mm of
motion over a smooth road would look still): every height is scaled about its rest
value by one factor, the road's with it, so that the wheel stays on the road, and the
scene says the factor above the body.

A wheel off the road is drawn red (a shell around it and the gap on both its faces);
a spring whose stop is engaged turns red. A controlled damper or actuator is drawn as a
bar beside its spring, its colour its setting: pale blue at c_min (or no force), deep
magenta at c_max (or the force limit), the scene's label says so.

The scene is complete at every instant, also after a seek (when the viewer replays
only the latest message of each topic before the new time): everything that does not
change shape (the road, the wheels, the bodies, locked to their frames) is one message
on its own topic, ``/scene/static``; each frame's springs and links go to ``/scene`` and each
frame's transforms, with a ``ground`` frame under the car for a grid that follows
it, to ``/tf``. Every transform and entity carries its log time.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from foxglove import messages as fm

from suspga.roads.profile import RoadInput
from suspga.vehicles.base import WHEEL_RADIUS_M, Box, Rig

NS = 1_000_000_000
REPLAY_RATE_HZ = 50.0  # 3D replay frames
_IDENTITY = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
_ORIGIN = fm.Pose(position=fm.Vector3(x=0.0, y=0.0, z=0.0), orientation=_IDENTITY)
_AXLE = fm.Quaternion(x=0.7071068, y=0.0, z=0.0, w=0.7071068)  # a cylinder's axis along y
WHEEL_WIDTH_M = 0.2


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
    factor = exaggeration(rig, lines.values())
    rig = held(scaled(rig, factor), max(1, round(EVENT_HOLD_S / road.timestep_s)))
    lines = {y: _scaled_road(r, factor) for y, r in lines.items()}
    # the road from behind the rearmost wheel (on the flat approach at the start)
    start = min(float(x[0]) for _, x, _ in rig.wheels) - APPROACH_M
    static = [
        *(_road_entity(r, stamp, y, len(lines) > 1, start) for y, r in lines.items()),
        *(_wheel_entity(name, stamp) for name, _, _ in rig.wheels),
        *(_box_entity(b, stamp) for b in rig.boxes),
    ]
    labels = [f"vertical motion x{factor}"] if factor > 1 else []
    if any(s.setting is not None for s in rig.springs):
        labels.append("damper: pale blue soft, magenta hard")
    if labels:
        static.append(_label_entity(rig.boxes[0], " | ".join(labels), stamp))
    yield STATIC, start_ns, fm.SceneUpdate(entities=static)
    step = max(1, round(1.0 / (REPLAY_RATE_HZ * road.timestep_s)))
    lead = rig.boxes[0]
    for k in range(0, road.nstep, step):
        t_ns = start_ns + round(float(road.time_s[k]) * NS)
        stamp = _stamp(t_ns)
        transforms = [
            _transform(
                b.frame, float(b.x[k]), float(b.z[k]), float(b.pitch[k]), stamp,
                roll=0.0 if b.roll is None else float(b.roll[k]), y=b.y,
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
            _line_entity(
                f"damper_{i}",
                _bar(float(s.x[k]) + DAMPER_OFFSET_M, float(s.low[k]), float(s.high[k]), s.y),
                setting_rgb(float(s.setting[k])),
                0.09,
                stamp,
            )
            for i, s in enumerate(rig.springs)
            if s.setting is not None
        ]
        coils += [
            _line_entity(
                link.name, [fm.Point3(x=float(a), y=float(b), z=float(c)) for a, b, c in
                            link.points[k]], link.rgb, link.width, stamp,
            )
            for link in rig.links
        ]  # fmt: skip
        coils += [
            _contact_entity(
                name, float(x[k]), float(z[k]), rig.airborne[name][k],
                *_nearest(lines, rig.wheel_y.get(name, 0.0)), stamp,
                wheel_y=rig.wheel_y.get(name, 0.0),
            )
            for name, x, z in rig.wheels
            if name in rig.airborne
        ]  # fmt: skip
        yield MOVING, t_ns, fm.SceneUpdate(entities=coils)


ROAD_POINTS = 1000  # at most, per road line
APPROACH_M = 1.0  # the road drawn behind the rearmost wheel at t = 0, m
MOTION_DRAWN_M = 0.05  # the largest vertical motion drawn, once exaggerated, m
FACTORS = (1, 2, 5, 10, 20, 50, 100)


def exaggeration(rig: Rig, roads) -> int:
    """The factor vertical motion is drawn with: the largest of :data:`FACTORS` that
    draws the largest motion (a body's or a wheel's from rest, a road's elevation) at
    most :data:`MOTION_DRAWN_M` tall; 1 when it is already that large."""
    moves = [np.abs(b.z - b.z[0]) for b in rig.boxes]
    moves += [np.abs(z - z[0]) for _, _, z in rig.wheels]
    moves += [np.abs(r.elevation_m) for r in roads]
    largest = max((float(np.max(m)) for m in moves if m.size), default=0.0)
    if not np.isfinite(largest) or largest <= 0.0:
        return 1
    return max(k for k in FACTORS if k == 1 or k * largest <= MOTION_DRAWN_M)


def scaled(rig: Rig, factor: float) -> Rig:
    """The rig with every height scaled about its rest value (t = 0) and every angle
    by ``factor``; horizontal positions as they are."""
    if factor == 1:
        return rig

    def about_rest(z: np.ndarray) -> np.ndarray:
        return z[0] + factor * (z - z[0])

    boxes = tuple(
        dataclasses.replace(
            b, z=about_rest(b.z), pitch=factor * b.pitch,
            roll=None if b.roll is None else factor * b.roll,
        )
        for b in rig.boxes
    )  # fmt: skip
    wheels = tuple((name, x, about_rest(z)) for name, x, z in rig.wheels)
    springs = tuple(
        dataclasses.replace(s, low=about_rest(s.low), high=about_rest(s.high)) for s in rig.springs
    )
    links = tuple(
        dataclasses.replace(link, points=_points_about_rest(link.points, factor))
        for link in rig.links
    )
    return dataclasses.replace(rig, boxes=boxes, wheels=wheels, springs=springs, links=links)


def _points_about_rest(points: np.ndarray, factor: float) -> np.ndarray:
    """A link's points (nstep, k, 3) with their moves from rest across (y) and up (z)
    scaled by ``factor``, along the road (x) as they are: the arms swing as the wheel
    and body they join do."""
    out = points.copy()
    out[..., 1:] = points[:1, :, 1:] + factor * (points[..., 1:] - points[:1, :, 1:])
    return out


EVENT_HOLD_S = 0.25  # a lift-off or a stop engaged stays drawn this long, s


def _recent(flags: np.ndarray, samples: int) -> np.ndarray:
    """Whether ``flags`` held at any of the last ``samples`` samples, (nstep,)."""
    count = np.cumsum(np.concatenate([[0], flags.astype(int)]))
    start = np.maximum(np.arange(flags.size) + 1 - samples, 0)
    return count[1:] - count[start] > 0


def held(rig: Rig, samples: int) -> Rig:
    """The rig with each lift-off and stop engagement drawn for at least ``samples``
    samples: an event shorter than a replay frame (a wheel off the road for 20 ms)
    is then in a frame, and on screen long enough to be seen at full speed."""
    airborne = {name: _recent(np.asarray(a), samples) for name, a in rig.airborne.items()}
    springs = tuple(
        s if s.engaged is None else dataclasses.replace(s, engaged=_recent(s.engaged, samples))
        for s in rig.springs
    )
    return dataclasses.replace(rig, airborne=airborne, springs=springs)


def _scaled_road(road: RoadInput, factor: float) -> RoadInput:
    """The road with its elevation (from the start's, 0) scaled by ``factor``."""
    if factor == 1:
        return road
    return dataclasses.replace(road, elevation_m=factor * road.elevation_m)


SPRING_RGB = (0.85, 0.6, 0.2)
STOP_RGB = (0.85, 0.1, 0.1)  # a spring whose bump or rebound stop is engaged
AIR_RGB = (0.9, 0.1, 0.1)  # the gap under a wheel off the road
SOFT_RGB = (0.55, 0.8, 1.0)  # a controlled damper at c_min, an actuator at no force
HARD_RGB = (0.75, 0.0, 0.55)  # at c_max, at the force limit
DAMPER_OFFSET_M = 0.3  # the controlled element's bar, ahead of its spring


def setting_rgb(setting: float) -> tuple[float, float, float]:
    """The colour of a setting from 0 (soft) to 1 (hard), clipped."""
    u = min(max(setting, 0.0), 1.0) if np.isfinite(setting) else 0.0
    return tuple(a + u * (b - a) for a, b in zip(SOFT_RGB, HARD_RGB, strict=True))


def _bar(x: float, low: float, high: float, y: float) -> list[fm.Point3]:
    """A damper's body and rod between two heights: a straight line."""
    return [fm.Point3(x=x, y=y, z=low), fm.Point3(x=x, y=y, z=high)]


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
    *,
    wheel_y: float = 0.0,
) -> fm.SceneEntity:
    """Under a wheel (on the road line at ``y``): its contact patch on the road (dark),
    or, when the tyre is off the road, the wheel in a red shell and a red line across
    the gap on each of its faces (the wheel hides one under its centre)."""
    ground = float(np.interp(x, road.distance_m, road.elevation_m))
    if not airborne:
        points = [fm.Point3(x=x - 0.1, y=y, z=ground), fm.Point3(x=x + 0.1, y=y, z=ground)]
        return _line_entity(f"contact_{wheel}", points, (0.1, 0.1, 0.1), 0.05, stamp)
    colour = fm.Color(r=AIR_RGB[0], g=AIR_RGB[1], b=AIR_RGB[2], a=1.0)
    gaps = [
        fm.LinePrimitive(
            type=fm.LinePrimitiveLineType.LineStrip,
            pose=_ORIGIN,
            thickness=0.05,
            scale_invariant=False,
            points=[fm.Point3(x=x, y=face, z=ground), fm.Point3(x=x, y=face, z=z - WHEEL_RADIUS_M)],
            color=colour,
        )
        for face in (wheel_y - WHEEL_WIDTH_M, wheel_y + WHEEL_WIDTH_M)
    ]
    shell = fm.CylinderPrimitive(
        pose=fm.Pose(position=fm.Vector3(x=x, y=wheel_y, z=z), orientation=_AXLE),
        size=fm.Vector3(
            x=2 * WHEEL_RADIUS_M + 0.04, y=2 * WHEEL_RADIUS_M + 0.04, z=WHEEL_WIDTH_M + 0.04
        ),
        bottom_scale=1.0,
        top_scale=1.0,
        color=fm.Color(r=AIR_RGB[0], g=AIR_RGB[1], b=AIR_RGB[2], a=0.7),
    )
    return fm.SceneEntity(
        timestamp=stamp, frame_id="world", id=f"contact_{wheel}", lines=gaps, cylinders=[shell]
    )


def _label_entity(box: Box, text: str, stamp: fm.Timestamp) -> fm.SceneEntity:
    """A label above a body (locked to its frame), facing the camera."""
    return fm.SceneEntity(
        timestamp=stamp,
        frame_id=box.frame,
        id=f"{box.frame}_label",
        frame_locked=True,
        texts=[
            fm.TextPrimitive(
                pose=fm.Pose(
                    position=fm.Vector3(x=0.0, y=0.0, z=box.bottom + box.size[2] + 0.35),
                    orientation=_IDENTITY,
                ),
                billboard=True,
                font_size=16.0,
                scale_invariant=True,
                color=fm.Color(r=1.0, g=1.0, b=1.0, a=1.0),
                text=text,
            )
        ],
    )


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
    road: RoadInput,
    stamp: fm.Timestamp,
    y: float = 0.0,
    named_by_y: bool = False,
    start_m: float | None = None,
) -> fm.SceneEntity:
    """The road surface under a wheel path at lateral position ``y`` (at most about
    4,000 points); ``named_by_y``: one of several lines, ``road_left``/``road_right``;
    ``start_m``: drawn from there (m along the road), flat at the start's elevation
    before the road input begins (the approach a rear wheel stands on)."""
    x = road.distance_m[:: max(1, len(road.distance_m) // ROAD_POINTS)]
    z = np.interp(x, road.distance_m, road.elevation_m)
    if start_m is not None and start_m < x[0]:
        x, z = np.concatenate([[start_m], x]), np.concatenate([[road.elevation_m[0]], z])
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
                    orientation=_AXLE,
                ),
                size=fm.Vector3(x=2 * WHEEL_RADIUS_M, y=2 * WHEEL_RADIUS_M, z=WHEEL_WIDTH_M),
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
