"""The ``road:`` section: sine, file, ISO 8608, event and two-track roads, checked and
read (road files through ``suspga.roads.files``)."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np

from suspga.config.paths import scenario_path
from suspga.config.yaml_reader import Reader, number
from suspga.errors import InputError
from suspga.roads import files as road_files
from suspga.roads import iso8608
from suspga.roads.events import SHAPES, Event, EventRoad
from suspga.roads.profile import UNITS_TO_M, ProfileRoad, Road, SineRoad
from suspga.roads.two_track import TRACKS, FlatRoad, TwoTrackRoad

SINE_KEYS = {"kind", "wavelength", "amplitude", "length", "start", "envelope"}
FILE_KEYS = {
    "kind",
    "path",
    "format",
    "channel",
    "units",
    "distance_units",
    "elevation_units",
    "envelope",
    "right_channel",
}
ISO_KEYS = {
    "kind", "class", "gd_n0", "length", "spacing", "seed", "band", "waviness", "envelope",
    "tracks",
}  # fmt: skip
EVENT_KEYS = {"kind", "length", "background", "events", "envelope"}
TWO_TRACK_KEYS = {"kind", "left", "right", "envelope"}
TRACK_KEYS = {"width", "coherence"}
ALL_EVENT_KEYS = {"length", "depth", "height", "ramp"}
MAX_ENVELOPE_M = 1.0  # a tyre's contact length is 0.1-0.3 m
MAX_ROAD_SAMPLES = 4_000_000  # synthesised samples, both paths: about 1 GB at the peak


ROAD_KEYS = SINE_KEYS | FILE_KEYS | ISO_KEYS | EVENT_KEYS | TWO_TRACK_KEYS


def read_road(data: Any, file: str, base_dir: Path, key: str = "road") -> Road:
    head = Reader(data, file, key, ROAD_KEYS)
    kinds = ("sine", "file", "iso8608", "event")
    kind = head.choice("kind", (*kinds, "two_track") if key == "road" else kinds)
    if kind == "two_track":
        return _two_track_road(Reader(data, file, key, TWO_TRACK_KEYS), base_dir)
    if kind == "event":
        return _event_road(Reader(data, file, key, EVENT_KEYS))
    if kind == "sine":
        r = Reader(data, file, key, SINE_KEYS)
        return SineRoad(
            wavelength_m=r.number("wavelength", positive=True),
            amplitude_m=r.number("amplitude", minimum=0.0),
            length_m=r.number("length", positive=True),
            start=r.choice("start", ("sin", "one_minus_cos"), "sin"),
        )
    if kind == "iso8608":
        keys = ISO_KEYS if key == "road" else ISO_KEYS - {"tracks"}
        return _iso_road(Reader(data, file, key, keys))
    r = Reader(data, file, key, FILE_KEYS if key == "road" else FILE_KEYS - {"right_channel"})
    units = tuple(UNITS_TO_M)
    both = r.choice("units", units, "m") if r.has("units") else None
    road_path = scenario_path(r, "path", base_dir)
    if not road_path.exists():
        raise r.error("path", f"no road file at {road_path}")

    def read(channel_key: str) -> ProfileRoad:
        channel = r.number(channel_key, 1.0, minimum=1.0)
        if channel != int(channel):
            raise r.error(channel_key, f"must be a whole number, got {channel:g}")
        fmt = r.choice("format", road_files.FORMATS, "auto")
        distance_units = (
            r.choice("distance_units", units, both) if r.has("distance_units") else both
        )
        elevation_units = (
            r.choice("elevation_units", units, both) if r.has("elevation_units") else both
        )
        try:
            profile = road_files.read_road_file(
                road_path,
                fmt=fmt,
                distance_units=distance_units,
                elevation_units=elevation_units,
                channel=int(channel),
            )
        except InputError as exc:  # the road file's own problem, under the scenario's key
            where = f"{exc.key}: " if exc.key else ""
            raise r.error("path", f"{road_path.name}: {where}{exc.problem}") from None
        return ProfileRoad(profile=profile, source=f"{road_path} channel {int(channel)}")

    if not r.has("right_channel"):
        return read("channel")
    left, right = read("channel"), read("right_channel")
    return TwoTrackRoad(left, right, None, "measured", f"{road_path} (both wheel paths)")


def _two_track_road(r: Reader, base_dir: Path) -> TwoTrackRoad:
    """Any two roads, one per wheel path (``road.left``, ``road.right``); ``flat`` for
    a level path as long as the other."""
    raw = {side: r.raw(side) for side in TRACKS}
    roads: dict[str, Road] = {}
    for side in TRACKS:
        if raw[side] != "flat":
            if not isinstance(raw[side], dict):
                raise r.error(side, "must be a road mapping (with its kind) or flat")
            if "envelope" in raw[side]:
                raise r.error(f"{side}.envelope", "give envelope once, on road, for both paths")
            roads[side] = read_road(raw[side], r.file, base_dir, key=r.sub(side))
    if not roads:
        raise r.error("left", "one path at least must be a road, not flat")
    for side in TRACKS:
        if side not in roads:
            roads[side] = FlatRoad(next(iter(roads.values())).length_m)
    left, right = roads["left"].length_m, roads["right"].length_m
    if abs(left - right) > 1e-6 * max(left, right):
        raise r.error(
            "right", f"the paths are {left:g} m and {right:g} m long: give both the same length"
        )
    names = " | ".join(
        f"{side}: {getattr(roads[side], 'source', '') or type(roads[side]).__name__}"
        for side in TRACKS
    )
    return TwoTrackRoad(roads["left"], roads["right"], None, "measured", names)


EVENT_FIELDS = {
    "cosine_dip": ("length", "depth"),
    "half_sine": ("length", "height"),
    "hump": ("length", "height"),
    "flat_top": ("length", "height", "ramp"),
    "pothole": ("length", "depth", "ramp"),
    "step": ("height",),
}


def _event_road(r: Reader) -> EventRoad:
    """Events (``road.events``: a list of mappings) on a flat road or on an ISO 8608
    one (``road.background``: ``flat`` or an ``iso8608`` mapping)."""
    length = r.number("length", positive=True)
    background = None
    raw = r.raw("background", "flat")
    if raw != "flat":
        if not isinstance(raw, dict) or raw.get("kind") != "iso8608":
            raise r.error("background", "must be flat or a mapping with kind: iso8608")
        bg = Reader(raw, r.file, r.sub("background"), ISO_KEYS - {"envelope"})
        background = _iso_road(bg)
        if background.length_m < length - 1e-9:
            raise bg.error("length", f"{background.length_m:g} m is shorter than the road")
    items = r.raw("events")
    if not isinstance(items, list) or not items:
        raise r.error("events", "must be a list of events (shape, start and its sizes)")
    events = []
    for i, item in enumerate(items):
        e = Reader(item, r.file, f"road.events[{i}]", {"shape", "start", *ALL_EVENT_KEYS})
        shape = e.choice("shape", SHAPES)
        e = Reader(item, r.file, f"road.events[{i}]", {"shape", "start", *EVENT_FIELDS[shape]})
        start = e.number("start", minimum=0.0)
        size = {k: e.number(k, positive=True) for k in EVENT_FIELDS[shape]}
        event_length = size.get("length", 0.0)
        ramp = size.get("ramp", 0.0)
        if ramp and 2 * ramp > event_length:
            raise e.error("ramp", f"two ramps of {ramp:g} m do not fit in {event_length:g} m")
        if start + event_length > length:
            raise e.error("start", f"the event ends at {start + event_length:g} m, past the road")
        height = size.get("height", 0.0) or -size.get("depth", 0.0)
        events.append(Event(shape, start, event_length, height, ramp))
    events.sort(key=lambda ev: ev.start_m)
    for a, b in itertools.pairwise(events):
        if b.start_m < a.end_m or (a.shape == "step" and b.start_m == a.start_m):
            raise r.error("events", f"the events at {a.start_m:g} m and {b.start_m:g} m overlap")
    names = ", ".join(f"{e.shape} at {e.start_m:g} m" for e in events)
    under = background.source if background is not None else "flat"
    return EventRoad(length, tuple(events), background, f"events ({names}) on {under}")


def _iso_road(r: Reader) -> ProfileRoad:
    """ISO 8608 synthesis: ``class: C`` or ``gd_n0`` (m^3), seeded."""
    if r.has("class") == r.has("gd_n0"):
        raise r.error("class", "give exactly one of class (A-H) and gd_n0 (m^3)")
    if r.has("class"):
        grade = r.choice("class", list(iso8608.CLASS_CENTRES))
        gd_n0 = iso8608.CLASS_CENTRES[grade]
    else:
        gd_n0 = r.number("gd_n0", positive=True)
        if gd_n0 > 1e-2:
            raise r.error("gd_n0", f"{gd_n0:g} m^3 is far beyond class H; units are m^3")
    length = r.number("length", positive=True)
    spacing = r.number("spacing", 0.1, positive=True)
    samples = length / spacing * (2 if r.has("tracks") else 1)
    if samples > MAX_ROAD_SAMPLES:
        raise r.error(
            "length",
            f"{samples:.3g} samples (length / spacing, both paths) exceed the limit "
            f"{MAX_ROAD_SAMPLES}",
        )
    seed = r.number("seed", 0.0, minimum=0.0)
    if seed != int(seed):
        raise r.error("seed", f"must be a whole number, got {seed:g}")
    band = iso8608.BAND
    if r.has("band"):
        raw = r.raw("band")
        if not isinstance(raw, list) or len(raw) != 2:
            raise r.error("band", "must be [n_min, n_max] in cycle/m")
        band = (
            number(raw[0], r, "band", positive=True),
            number(raw[1], r, "band", positive=True),
        )
        if band[0] >= band[1]:
            raise r.error("band", f"inverted band [{band[0]:g}, {band[1]:g}]")
    waviness = r.number("waviness", 2.0, positive=True)
    source = f"ISO 8608 Gd(n0)={gd_n0:.4g} m^3 (class {iso8608.class_of(gd_n0)}), seed {int(seed)}"
    settings = {
        "gd_n0": gd_n0,
        "length_m": length,
        "spacing_m": spacing,
        "rng": np.random.default_rng(int(seed)),
        "band": band,
        "waviness": waviness,
    }
    if not r.has("tracks"):
        return ProfileRoad(profile=iso8608.synthesize(**settings), source=source)
    t = Reader(r.raw("tracks"), r.file, r.sub("tracks"), TRACK_KEYS)
    width = t.number("width", positive=True)
    if width > 5.0:
        raise t.error("width", f"{width:g} m is no track width (at most 5 m)")
    coherence = t.choice("coherence", iso8608.COHERENCE_MODELS, "isotropic")
    left, right = iso8608.synthesize_pair(**settings, track_width_m=width, coherence=coherence)
    return TwoTrackRoad(
        ProfileRoad(left, f"{source}, left path"),
        ProfileRoad(right, f"{source}, right path"),
        width,
        coherence,
        f"{source}, two paths {width:g} m apart ({coherence} coherence)",
    )
