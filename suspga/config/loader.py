"""Reading a scenario: YAML -> a checked, frozen :class:`~suspga.config.scenario.Scenario`.

This is an edge module: it reads the scenario and any road file it names, and
checks everything once, so that the computation downstream never meets bad
input. Every problem raises :class:`~suspga.errors.InputError` naming the file,
the dotted key and what is wrong. Defaults live here and in the records' own
defaults, nowhere else.

The vehicle kind is read from the MJCF's ``<custom><text name="suspga_kind">``
declaration once, here, with no MuJoCo: compiling the MJCF and checking the kind's
elements is the simulator's own builder's job (``suspga.sim.model.check_model``, which
the CLI runs right after loading, before anything is written).
"""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from suspga.config.components import SECTION_OF, read_corners, section_keys
from suspga.config.scenario import (
    MAX_GENERATIONS,
    MAX_POPULATION,
    GASpec,
    Gene,
    Scenario,
    SimulationSpec,
)
from suspga.config.yaml_reader import Reader, did_you_mean, number, safe_load
from suspga.errors import InputError
from suspga.optim.driver import STOP_DEFAULTS, StopRules
from suspga.optim.ga import MODES, GAParams, default_population, params_for
from suspga.optim.pareto_spec import ParetoSpec
from suspga.ride.objectives import (
    OBJECTIVES,
    PAPER_ALPHA,
    PAPER_LIMITS,
    PAPER_METRICS,
    Constraint,
    ObjectiveSpec,
)
from suspga.roads import files as road_files
from suspga.roads import iso8608
from suspga.roads.events import SHAPES, Event, EventRoad
from suspga.roads.profile import UNITS_TO_M, ProfileRoad, Road, SineRoad
from suspga.roads.two_track import TRACKS, FlatRoad, TwoTrackRoad
from suspga.vehicles import DEFAULT_KIND, KINDS
from suspga.vehicles.base import Kind, Parameter
from suspga.vehicles.components import Fitted, compose, corner_values, parameter_names

INTEGRATOR_NAMES = ("implicitfast", "implicit", "euler", "rk4")
MAX_STEPS = 5_000_000  # one design's run (about 0.6 GB of trajectory); beyond, a typo
MAX_SCENARIO_BYTES = 1024 * 1024
DEFAULT_SCENARIO = "paper_pa42.yaml"
KIND_TEXT = "suspga_kind"  # <custom><text name="suspga_kind" data="half_car"/>
_PACKAGE_DIR = Path(__file__).resolve().parent.parent


def shipped(folder: str, relative: str) -> Path:
    """A file shipped with suspga (``mjcf``, ``scenarios``): ``<repo>/<folder>/...`` in a
    source checkout, ``suspga/<folder>/...`` in an installed wheel."""
    for root in (_PACKAGE_DIR.parent / folder, _PACKAGE_DIR / folder):
        if (root / relative).is_file():
            return root / relative
    return _PACKAGE_DIR.parent / folder / relative


def default_scenario_path() -> Path:
    """The default study's scenario: the report's measured-road set-up (stand-in road)."""
    return shipped("scenarios", DEFAULT_SCENARIO)


def resolve_model_path(model: str, *, base_dir: Path) -> Path:
    """The MJCF file of a scenario's ``vehicle.model``: a folder name under ``mjcf/``
    (``quarter_car`` -> ``mjcf/quarter_car/quarter_car.xml``) or a path to an MJCF file,
    relative to ``base_dir`` (the scenario file's folder)."""
    if model.endswith(".xml"):
        return (base_dir / model).resolve()
    return shipped("mjcf", f"{model}/{model}.xml")


def load(path: str | Path) -> Scenario:
    """Reads and checks a scenario file.

    Args:
        path: the YAML file.

    Raises:
        InputError: anything wrong with the file, a key, or a road file it names.
    """
    path = Path(path)
    name = str(path)
    try:
        if not path.is_file() and path.exists():
            raise InputError("not a regular file", file=name)
        if path.stat().st_size > MAX_SCENARIO_BYTES:
            raise InputError(f"larger than {MAX_SCENARIO_BYTES} bytes", file=name)
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read scenario ({exc.strerror or exc})", file=name) from None
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", file=name) from None
    try:
        data = safe_load(text)
    except RecursionError:
        raise InputError("YAML nested too deeply", file=name) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise InputError(f"YAML syntax error: {problem}", file=name, key=where) from None
    return from_mapping(data, file=name, base_dir=path.resolve().parent)


def from_mapping(data: Any, *, file: str = "<memory>", base_dir: Path = Path()) -> Scenario:
    """Checks a scenario mapping (as from YAML) and resolves it.

    Args:
        data: the mapping.
        file: name used in error messages.
        base_dir: folder that relative paths (road files, MJCF) are resolved against.
    """
    top = Reader(
        data,
        file,
        "",
        {
            "name",
            "description",
            "vehicle",
            "road",
            "speed",
            "speed_combine",
            "simulation",
            "design",
            "objective",
            "metrics",
            "ga",
            "algorithm",
            "objectives",
            "constraints",
            "nsga2",
        },
    )
    scenario_name = top.string("name", Path(file).stem)

    raw_vehicle = top.raw("vehicle", {})
    # the kind comes from the MJCF: the model first, then the keys of that kind only
    veh = Reader(
        raw_vehicle, file, "vehicle", set(raw_vehicle) if isinstance(raw_vehicle, dict) else set()
    )
    model_path = resolve_model_path(veh.string("model", DEFAULT_KIND), base_dir=base_dir)
    if not model_path.is_file():
        raise veh.error("model", f"no MJCF file at {model_path}")
    mjcf_xml, kind = _read_mjcf(model_path, veh)
    by_key = {p.key: p for p in kind.parameters.values()}
    veh = Reader(
        top.raw("vehicle", {}), file, "vehicle", {"model", *by_key, *section_keys(kind.corners)}
    )
    base = dict(kind.defaults)
    for key, p in by_key.items():
        if veh.has(key):
            base[p.name] = _parameter_value(veh, key, veh.raw(key), p)
    chosen, component_values = read_corners(veh, kind.corners, base_dir)
    base.update(component_values)
    kind = compose(kind, chosen)

    speeds = _speeds(top)
    speed = speeds[0]
    if len(speeds) == 1 and top.has("speed_combine"):
        raise top.error("speed_combine", "only for a list of speeds")
    speed_combine = top.choice("speed_combine", SPEED_COMBINES, "max")

    sim = Reader(
        top.raw("simulation", {}), file, "simulation", {"timestep", "integrator", "duration"}
    )
    simulation = SimulationSpec(
        timestep_s=sim.number("timestep", 0.001, positive=True),
        integrator=sim.choice("integrator", INTEGRATOR_NAMES, "implicitfast"),
        duration_s=sim.number("duration", positive=True) if sim.has("duration") else None,
    )

    road = _road(top.raw("road"), file, base_dir) if top.has("road") else None
    if road is None:
        raise top.error("road", "missing")
    road_keys = Reader(top.raw("road"), file, "road", ROAD_KEYS)
    envelope = road_keys.number("envelope", 0.0, minimum=0.0)
    if envelope > MAX_ENVELOPE_M:
        raise road_keys.error(
            "envelope", f"{envelope:g} m is no tyre contact length (at most {MAX_ENVELOPE_M:g} m)"
        )
    if getattr(road, "needs_envelope", False) and not envelope:
        raise road_keys.error(
            "envelope", "a step has a vertical edge: give the tyre's contact length (m)"
        )

    design = _design(top.raw("design"), file, kind) if top.has("design") else None
    if not design:
        raise top.error("design", f"missing (name at least {', '.join(kind.required)} with bounds)")
    names = {g.name for g in design}
    _complete_components(veh, kind, base, names)
    for gene in design:
        if kind.parameters[gene.name].field is None and gene.low < 0:
            raise InputError(
                f"must be at least 0, got {gene.low:g}", file=file, key=f"design.{gene.name}"
            )
    for required in kind.required:
        if required not in names and required not in base:
            raise top.error("design", f"{required} is neither a gene nor a vehicle value")

    objective = _objective(top.raw("objective", {}), file, kind)
    met = Reader(top.raw("metrics", {}), file, "metrics", {"body_freq"})
    body_freq = met.choice("body_freq", kind.body_freq_methods, "spring")
    ga = _ga(top.raw("ga", {}), file, sum(not g.pinned for g in design))
    algorithm = top.choice("algorithm", ALGORITHMS, "ga")
    pareto = _pareto(top, file, kind) if algorithm == "nsga2" else None
    if algorithm == "ga":
        for key in ("objectives", "constraints", "nsga2"):
            if top.has(key):
                raise top.error(key, "only for algorithm: nsga2")

    scenario = Scenario(
        name=scenario_name,
        source=file,
        model_path=model_path,
        vehicle=base,
        road=road,
        speed_mps=speed,
        speeds_mps=speeds if len(speeds) > 1 else (),
        speed_combine=speed_combine,
        simulation=simulation,
        road_envelope_m=envelope,
        design=design,
        objective=objective,
        body_freq=body_freq,
        ga=ga,
        algorithm=algorithm,
        pareto=pareto,
        kind_name=kind.name,
        components=chosen,
        mjcf_xml=mjcf_xml,
        raw=data,
        base_dir=base_dir,
    )
    _check_run(scenario, top, sim)
    return scenario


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
MAX_ROAD_SAMPLES = 20_000_000


# beyond these a value is a typo or an attack, not a vehicle (SI units)
PHYSICAL_LIMITS = {
    "N/m": 1e10,
    "N.s/m": 1e9,
    "kg": 1e6,
    "kg.m^2": 1e8,
    "m": 50.0,
    "m/s": 100.0,
    "-": 100.0,
    "N/m^2": 1e13,
    "N/m^3": 1e16,
}


def _complete_components(veh: Reader, kind: Kind, base: dict[str, float], genes: set[str]) -> None:
    """Every component parameter a corner uses has a value or is a gene (the motion
    ratio defaults to 1); a nonlinear damper replaces the corner's linear damping."""
    for corner, spec in kind.fitted():
        if spec.spring == "table":
            if corner.ks in genes:
                raise InputError(
                    f"the spring table replaces the linear spring {corner.ks}: not a gene here",
                    file=veh.file,
                    key=f"design.{corner.ks}",
                )
            # for the metrics that take a rate (the body frequency): the table's at ride
            values = corner_values(corner, {**base, corner.ks: 0.0, corner.cs: 0.0})
            fitted = Fitted(spec, values)
            base[corner.ks] = fitted.spring_rate(
                fitted.static_compression(corner.static_load(base))
            )
        if spec.damper != "linear":
            if corner.cs in genes:
                raise InputError(
                    f"the {spec.damper} damper replaces the linear damping {corner.cs}: "
                    "not a gene here",
                    file=veh.file,
                    key=f"design.{corner.cs}",
                )
            base[corner.cs] = 0.0
        for name in parameter_names(spec):
            key = corner.prefix + name
            if key in base or key in genes:
                continue
            if name == "motion_ratio":
                base[key] = 1.0
                continue
            section, field = SECTION_OF[name]
            raise veh.error(f"{corner.prefix}{section}.{field}", f"missing (or make {key} a gene)")


def _parameter_value(r: Reader, key: str, raw: Any, parameter: Parameter) -> float:
    """A parameter's value from the YAML: a number of its sign (positive; at least 0
    when it may be absent, any sign when signed), within physical limits."""
    value = number(
        raw,
        r,
        key,
        positive=not (parameter.signed or parameter.may_be_zero),
        minimum=0.0 if parameter.may_be_zero and not parameter.signed else None,
    )
    return _physical(r, key, value, parameter)


def _physical(r: Reader, key: str, value: float, parameter: Parameter) -> float:
    limit = PHYSICAL_LIMITS[parameter.unit]
    if abs(value) > limit:
        raise r.error(key, f"{value:g} {parameter.unit} is beyond any vehicle (at most {limit:g})")
    return value


def _read_mjcf(path: Path, veh: Reader) -> tuple[str, Kind]:
    """The MJCF's text and the known kind it declares (none declared: the quarter car)."""
    if path.stat().st_size > MAX_SCENARIO_BYTES * 8:
        raise veh.error("model", f"MJCF {path} is larger than {MAX_SCENARIO_BYTES * 8} bytes")
    try:
        text = path.read_text(encoding="utf-8")
        root = ET.fromstring(text)
    except (OSError, UnicodeDecodeError) as exc:
        raise veh.error("model", f"cannot read MJCF {path.name} ({exc})") from None
    except ET.ParseError as exc:
        raise veh.error("model", f"MJCF {path.name}: not XML ({exc})"[:300]) from None
    declared = root.find(f"./custom/text[@name='{KIND_TEXT}']")
    name = DEFAULT_KIND if declared is None else declared.get("data", "")
    if name not in KINDS:
        raise veh.error(
            "model",
            f"MJCF {path.name} declares the unknown kind {name!r} (known: {', '.join(KINDS)})",
        )
    return text, KINDS[name]


ROAD_KEYS = SINE_KEYS | FILE_KEYS | ISO_KEYS | EVENT_KEYS | TWO_TRACK_KEYS


def _road(data: Any, file: str, base_dir: Path, key: str = "road") -> Road:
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
    try:
        road_path = (base_dir / r.string("path")).resolve()
    except (OSError, RuntimeError) as exc:
        raise r.error("path", f"cannot resolve the road path ({exc})") from None
    if not road_path.exists():
        raise r.error("path", f"no road file at {road_path}")

    def read(channel_key: str) -> ProfileRoad:
        channel = r.number(channel_key, 1.0, minimum=1.0)
        if channel != int(channel):
            raise r.error(channel_key, f"must be a whole number, got {channel:g}")
        profile = road_files.read_road_file(
            road_path,
            fmt=r.choice("format", road_files.FORMATS, "auto"),
            distance_units=(
                r.choice("distance_units", units, both) if r.has("distance_units") else both
            ),
            elevation_units=(
                r.choice("elevation_units", units, both) if r.has("elevation_units") else both
            ),
            channel=int(channel),
        )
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
            roads[side] = _road(raw[side], r.file, base_dir, key=r.sub(side))
    if not roads:
        raise r.error("left", "one path at least must be a road, not flat")
    for side in TRACKS:
        if side not in roads:
            roads[side] = FlatRoad(next(iter(roads.values())).length_m)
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
    if length / spacing > MAX_ROAD_SAMPLES:
        raise r.error(
            "length", f"{length / spacing:.3g} samples exceed the limit {MAX_ROAD_SAMPLES}"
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


def _design(data: Any, file: str, kind: Kind) -> tuple[Gene, ...]:
    r = Reader(data, file, "design", set(kind.parameters))
    genes = []
    for name, value in r.data.items():
        p = kind.parameters[name]
        if isinstance(value, list):
            if len(value) != 2:
                raise r.error(name, f"bounds must be [min, max], got {len(value)} values")
            low, high = (_parameter_value(r, name, v, p) for v in value)
            if low > high:
                raise r.error(name, f"inverted bounds [{low:g}, {high:g}]")
        else:
            low = high = _parameter_value(r, name, value, p)
        genes.append(Gene(name, low, high))
    return tuple(genes)


def _objective(data: Any, file: str, kind: Kind) -> ObjectiveSpec:
    r = Reader(
        data, file, "objective", {"kind", "alpha", "limits", "metric", "weights", "constraints"}
    )
    paper = PAPER_METRICS <= set(kind.metrics)  # the report's objective needs its metrics
    objective_kind = r.choice("kind", list(OBJECTIVES), "paper" if paper else "metric")
    if objective_kind == "paper" and not paper:
        raise r.error(
            "kind",
            f"paper needs the metrics {', '.join(sorted(PAPER_METRICS))}; a {kind.name} "
            "has other metrics",
        )
    alpha = PAPER_ALPHA
    if r.has("alpha"):
        raw = r.raw("alpha")
        if not isinstance(raw, list) or len(raw) != 5:
            raise r.error("alpha", "must be a list of five numbers a1..a5")
        alpha = tuple(number(v, r, "alpha", minimum=0.0) for v in raw)
    lim = Reader(r.raw("limits", {}), file, "objective.limits", set(PAPER_LIMITS))
    limits = {k: lim.number(k, v, positive=True) for k, v in PAPER_LIMITS.items()}
    metric = r.choice("metric", list(kind.metrics), kind.default_metric)
    weights: dict[str, float] = {}
    if r.has("weights"):
        w = Reader(r.raw("weights"), file, "objective.weights", set(kind.metrics))
        weights = {k: w.number(k) for k in w.data}
        if not weights:
            raise r.error("weights", "needs at least one metric")
    elif objective_kind == "weighted":
        raise r.error("weights", "missing (metric -> weight)")
    return ObjectiveSpec(
        kind=objective_kind,
        alpha=alpha,
        limits=limits,
        metric=metric,
        weights=weights,
        constraints=_constraints(r.raw("constraints", {}), file, "objective.constraints", kind),
    )


GA_KEYS = {
    "mode", "population", "generations", "seed", "q", "crossover_rate", "heuristic_share",
    "mutation_rate", "boundary_share", "uniform_share", "b", "elite", "offspring",
    "quadratic", "polish", "batch", "converge_rtol", "stall_generations", "stall_rtol",
    "model_rtol", "corners",
}  # fmt: skip


def _whole(r: Reader, key: str, default: int, *, minimum: int, maximum: int) -> int:
    value = r.number(key, float(default))
    if value != int(value) or not minimum <= value <= maximum:
        raise r.error(key, f"must be a whole number in [{minimum}, {maximum}], got {value:g}")
    return int(value)


def _offspring(r: Reader, default: int) -> int:
    """ga.offspring: 0 (generational) or 2 or more children per generation."""
    value = r.number("offspring", float(default))
    if value != int(value) or not (value == 0 or 2 <= value <= MAX_POPULATION):
        raise r.error(
            "offspring",
            f"must be 0 (generational) or a whole number in [2, {MAX_POPULATION}], got {value:g}",
        )
    return int(value)


def _ga(data: Any, file: str, genes: int) -> GASpec:
    r = Reader(data, file, "ga", GA_KEYS)
    base = params_for(r.choice("mode", MODES, "suspga"))
    base = replace(base, population=default_population(base.mode, genes))
    rates = {}
    for key in (
        "q",
        "crossover_rate",
        "heuristic_share",
        "mutation_rate",
        "boundary_share",
        "uniform_share",
    ):
        value = r.number(key, getattr(base, key), minimum=0.0)
        if value > 1.0 or (key == "q" and value == 0.0):
            raise r.error(key, f"must be a probability in (0, 1], got {value:g}")
        rates[key] = value
    if rates["boundary_share"] + rates["uniform_share"] > 1.0:
        raise r.error("uniform_share", "boundary_share + uniform_share must not exceed 1")
    population = _whole(r, "population", base.population, minimum=2, maximum=MAX_POPULATION)
    params = GAParams(
        mode=base.mode,
        population=population,
        generations=_whole(r, "generations", base.generations, minimum=1, maximum=MAX_GENERATIONS),
        b=r.number("b", base.b, positive=True),
        elite=_whole(r, "elite", base.elite, minimum=0, maximum=population - 1),
        offspring=_offspring(r, base.offspring),
        quadratic=r.flag("quadratic", base.quadratic),
        polish=r.flag("polish", base.polish),
        corners=r.flag("corners", base.corners),
        batch=_whole(r, "batch", base.batch, minimum=0, maximum=MAX_POPULATION),
        **rates,
    )
    defaults = STOP_DEFAULTS[base.mode]
    stop = StopRules(
        converge_rtol=r.number("converge_rtol", defaults.converge_rtol, minimum=0.0),
        stall_generations=_whole(
            r, "stall_generations", defaults.stall_generations, minimum=0, maximum=MAX_GENERATIONS
        ),
        stall_rtol=r.number("stall_rtol", defaults.stall_rtol, minimum=0.0),
        model_rtol=r.number("model_rtol", defaults.model_rtol, minimum=0.0),
    )
    seed = _whole(r, "seed", 0, minimum=0, maximum=2**63 - 1)
    return GASpec(params=params, seed=seed, stop=stop)


ALGORITHMS = ("ga", "nsga2")
NSGA2_KEYS = {"population", "generations", "seed", "eta_crossover", "eta_mutation", "reference"}


def _constraints(data: Any, file: str, key: str, kind: Kind) -> tuple[Constraint, ...]:
    """``metric: {min: ..., max: ...}`` bounds."""
    cons = Reader(data, file, key, set(kind.metrics))
    constraints = []
    for metric in cons.data:
        bound = Reader(cons.raw(metric), file, cons.sub(metric), {"min", "max"})
        low = bound.number("min") if bound.has("min") else None
        high = bound.number("max") if bound.has("max") else None
        if low is None and high is None:
            raise cons.error(metric, "needs min, max or both")
        if low is not None and high is not None and low > high:
            raise cons.error(metric, f"min {low:g} is above max {high:g}")
        constraints.append(Constraint(metric, low, high))
    return tuple(constraints)


def _pareto(top: Reader, file: str, kind: Kind) -> ParetoSpec:
    """The ``objectives``, ``constraints`` and ``nsga2`` sections of an NSGA-II study."""
    raw = top.raw("objectives")
    if raw is None:
        raise top.error("objectives", "missing (a list of metrics to minimise)")
    if not isinstance(raw, list) or len(raw) < 2:
        raise top.error("objectives", "must be a list of at least two metric names")
    for i, name in enumerate(raw):
        if not isinstance(name, str) or name not in kind.metrics:
            raise InputError(
                f"not a {kind.name} metric: {name!r} (metrics: {', '.join(kind.metrics)})"[:300],
                file=file,
                key=f"objectives[{i}]",
            )
    if len(set(raw)) != len(raw):
        raise top.error("objectives", "names a metric twice")
    constraints = _constraints(top.raw("constraints", {}), file, "constraints", kind)
    r = Reader(top.raw("nsga2", {}), file, "nsga2", NSGA2_KEYS)
    reference = None
    if r.has("reference"):
        ref = r.raw("reference")
        if not isinstance(ref, list) or len(ref) != len(raw):
            raise r.error("reference", f"must be a list of {len(raw)} numbers, one per objective")
        reference = tuple(number(v, r, "reference") for v in ref)
    defaults = ParetoSpec(objectives=tuple(raw))
    return ParetoSpec(
        objectives=tuple(raw),
        constraints=tuple(constraints),
        population=_whole(r, "population", defaults.population, minimum=4, maximum=MAX_POPULATION),
        generations=_whole(
            r, "generations", defaults.generations, minimum=1, maximum=MAX_GENERATIONS
        ),
        seed=_whole(r, "seed", 0, minimum=0, maximum=2**63 - 1),
        eta_crossover=r.number("eta_crossover", defaults.eta_crossover, positive=True),
        eta_mutation=r.number("eta_mutation", defaults.eta_mutation, positive=True),
        reference=reference,
    )


SPEED_COMBINES = ("max", "mean")
MAX_SPEEDS = 20


def _speeds(top: Reader) -> tuple[float, ...]:
    """``speed``: one speed (m/s), or a list of them driven as one study."""
    raw = top.raw("speed")
    if isinstance(raw, list):
        if not raw or len(raw) > MAX_SPEEDS:
            raise top.error("speed", f"give 1 to {MAX_SPEEDS} speeds, got {len(raw)}")
        speeds = tuple(number(v, top, "speed", positive=True) for v in raw)
        if len(set(speeds)) != len(speeds):
            raise top.error("speed", "a speed is listed twice")
    else:
        speeds = (top.number("speed", positive=True),)
    for v in speeds:
        if v > 150:
            raise top.error("speed", f"{v:g} m/s is beyond any road vehicle (max 150)")
    return speeds


def _check_run(scenario: Scenario, top: Reader, sim: Reader) -> None:
    """Run length against the road, memory, and integrator stability, at every speed."""
    for speed in scenario.speeds:
        _check_speed(scenario.at_speed(speed), top, sim)


def _check_speed(scenario: Scenario, top: Reader, sim: Reader) -> None:
    dt = scenario.simulation.timestep_s
    road_time = scenario.road.length_m / scenario.speed_mps
    if (
        scenario.simulation.duration_s is not None
        and scenario.simulation.duration_s > road_time + 1e-9
    ):
        raise sim.error(
            "duration",
            f"{scenario.simulation.duration_s:g} s is longer than the road "
            f"({scenario.road.length_m:g} m at {scenario.speed_mps:g} m/s = {road_time:.4g} s)",
        )
    if scenario.nstep < 3:
        raise top.error(
            "road",
            f"road is {scenario.road.length_m:g} m: fewer than 3 samples at this speed "
            "and timestep",
        )
    if scenario.nstep > MAX_STEPS:
        raise sim.error("timestep", f"{scenario.nstep} steps per run exceed the limit {MAX_STEPS}")
    limit = max_stable_timestep(scenario)
    if dt >= limit:
        raise sim.error(
            "timestep",
            f"{dt:g} s is too large to be stable with {scenario.simulation.integrator} "
            f"(limit {limit:.3g} s for the stiffest design)",
        )


def max_stable_timestep(scenario: Scenario) -> float:
    """Largest timestep (s) at which the integrator stays stable over the design space.

    Uses the kind's linear model at every corner of the design bounds. MuJoCo's
    ``euler``/``implicit*`` integrators treat joint damping implicitly, so the
    limit is the symplectic-Euler bound 2/omega_max on the undamped
    frequencies; ``rk4`` is explicit in everything: |lambda|_max dt < 2.78. A corner
    with nonlinear components is taken at its stiffest: its damper's steepest slope
    as the damping, its stiffer stop's rate added to the spring.
    """
    corners = [{}]
    for g in scenario.design:
        corners = [{**c, g.name: v} for c in corners for v in {g.low, g.high}]
    kind = scenario.kind
    dampers = [n for n, p in kind.parameters.items() if p.unit == "N.s/m"]
    limit = math.inf
    for corner in corners:
        p = scenario.parameters(corner)
        for place, chosen in kind.fitted():
            fitted = Fitted(chosen, corner_values(place, p))
            p[place.cs] = fitted.max_damping()
            p[place.ks] = p[place.ks] + fitted.stop_rate()
        if scenario.simulation.integrator == "rk4":
            a, _ = kind.matrices(p)
            rate = float(np.max(np.abs(np.linalg.eigvals(a))))
            limit = min(limit, 2.78 / rate)
        else:
            a, _ = kind.matrices({**p, **dict.fromkeys(dampers, 0.0)})
            omega = float(np.max(np.abs(np.linalg.eigvals(a))))
            limit = min(limit, 2.0 / omega)
    return limit


def parse_design(
    scenario: Scenario, assignments: list[str], *, source: str = "--design"
) -> dict[str, float]:
    """Parses ``name=value`` assignments against the scenario's genes.

    Args:
        scenario: the scenario (bounds).
        assignments: e.g. ``["ks=71744", "cs=48774"]``; a gene at most once.
        source: name used in error messages.

    Returns:
        name -> value for the named genes; midpoints for the genes not named.
    """
    values: dict[str, object] = {}
    for item in assignments:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep:
            raise InputError(f"expected name=value, got {item!r}", file=source)
        if key in values:
            raise InputError("given twice", file=source, key=key)
        try:
            values[key] = float(text)
        except ValueError:
            raise InputError(f"not a number: {text!r}", file=source, key=key) from None
    return check_design(scenario, values, source=source)


def check_design(scenario: Scenario, design: Any, *, source: str = "design") -> dict[str, float]:
    """A design checked against the scenario's genes.

    Args:
        scenario: the scenario (bounds).
        design: gene name -> value (SI units).
        source: name used in error messages.

    Returns:
        name -> value of every gene, in the scenario's order; the genes not given at
        their midpoints.
    """
    if not isinstance(design, dict):
        raise InputError(
            f"a design must be a mapping gene -> value, got {type(design).__name__}", file=source
        )
    by_name = {g.name: g for g in scenario.design}
    values = {g.name: g.midpoint for g in scenario.design}
    for key, value in design.items():
        if key not in by_name:
            raise InputError(
                f"not a design gene ({did_you_mean(str(key), by_name)}genes: {', '.join(by_name)})",
                file=source,
                key=str(key),
            )
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"not a number: {value!r}", file=source, key=key)
        value = float(value)
        gene = by_name[key]
        if not math.isfinite(value) or not gene.low <= value <= gene.high:
            raise InputError(
                f"{value:g} is outside the bounds [{gene.low:g}, {gene.high:g}]",
                file=source,
                key=key,
            )
        values[key] = value
    return values


def free_genes(scenario: Scenario) -> tuple[Gene, ...]:
    """The genes an optimiser may move.

    Raises:
        InputError: every gene is pinned (``design``).
    """
    if not scenario.genes:
        raise InputError(
            "no free gene to optimise (every gene is pinned)", file=scenario.source, key="design"
        )
    return scenario.genes
