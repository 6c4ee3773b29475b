"""Reading a scenario: YAML -> a checked, frozen :class:`~suspga.config.scenario.Scenario`.

This is an edge module: it reads the scenario and any road file it names, and
checks everything once, so that the computation downstream never meets bad
input. Every problem raises :class:`~suspga.errors.InputError` naming the file,
the dotted key and what is wrong; each section is read by its own module (the
package's ``__init__`` lists them). Defaults live in the section readers and the
records' own defaults, nowhere else.

The vehicle kind is read from the MJCF's ``<custom><text name="suspga_kind">``
declaration once, here, with no MuJoCo: compiling the MJCF and checking the kind's
elements is the simulator's own builder's job (``suspga.sim.model.check_model``, which
``suspga.load`` runs right after reading, before anything is written).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from suspga.config.checks import check_run
from suspga.config.components import (
    SECTION_OF,
    component_corners,
    read_corners,
    section_keys,
)
from suspga.config.control import check_control, control_keys, read_control
from suspga.config.designs import parameter_value, read_design
from suspga.config.optimisers import ALGORITHMS, read_ga, read_objective, read_pareto
from suspga.config.paths import MAX_SCENARIO_BYTES, read_mjcf, resolve_model_path, scenario_path
from suspga.config.roads import MAX_ENVELOPE_M, ROAD_KEYS, read_road
from suspga.config.scenario import (
    Scenario,
    SimulationSpec,
)
from suspga.config.yaml_reader import Reader, number, safe_load
from suspga.control import compose as control
from suspga.errors import InputError
from suspga.linkage import hardpoints as hardpoints_file  # (which reads YAML with this package)
from suspga.vehicles import DEFAULT_KIND
from suspga.vehicles.base import Kind
from suspga.vehicles.components import Fitted, compose, corner_values, parameter_names

INTEGRATOR_NAMES = ("implicitfast", "implicit", "euler", "rk4")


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
        text = path.read_text(encoding="utf-8-sig")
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


MAX_NAME = 100  # characters: a name is a label and part of a log's file name


def _name(top: Reader, default: str) -> str:
    """The scenario's name: printable text, no path separator, at most MAX_NAME long (it
    names the log file, and the terminal prints it)."""
    name = top.string("name", default or "scenario")
    if len(name) > MAX_NAME:
        raise top.error("name", f"{len(name)} characters; at most {MAX_NAME}")
    if not name.isprintable() or any(c in name for c in "/\\"):
        raise top.error("name", "must be printable text without a path separator")
    if name.strip(". ") == "":
        raise top.error("name", "must name something, not only dots")
    return name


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
    scenario_name = _name(top, Path(file).stem)

    raw_vehicle = top.raw("vehicle", {})
    # the kind comes from the MJCF: the model first, then the keys of that kind only
    veh = Reader(
        raw_vehicle, file, "vehicle", set(raw_vehicle) if isinstance(raw_vehicle, dict) else set()
    )
    model_path = resolve_model_path(veh.string("model", DEFAULT_KIND), base_dir=base_dir)
    if not model_path.is_file():
        raise veh.error("model", f"no MJCF file at {model_path}")
    mjcf_xml, kind = read_mjcf(model_path, veh)
    by_key = {p.key: p for p in kind.parameters.values()}
    veh = Reader(
        top.raw("vehicle", {}),
        file,
        "vehicle",
        {"model", *control_keys(kind.corners), *by_key, *section_keys(component_corners(kind))}
        | ({"hardpoints"} if kind.linkage else set()),
    )
    hardpoints = read_hardpoints(veh, base_dir) if kind.linkage else None
    base = dict(kind.defaults)
    for key, p in by_key.items():
        if veh.has(key):
            base[p.name] = parameter_value(veh, key, veh.raw(key), p)
    chosen, component_values = read_corners(veh, component_corners(kind), base_dir)
    base.update(component_values)
    controls = read_control(veh, kind, base, dict(chosen))
    kind = control.compose(compose(kind, chosen), controls)

    speeds = _speeds(top)
    speed = speeds[0]
    if len(speeds) == 1 and top.has("speed_combine"):
        raise top.error("speed_combine", "only for a list of speeds")
    speed_combine = top.choice("speed_combine", SPEED_COMBINES, "max")

    sim = Reader(
        top.raw("simulation", {}), file, "simulation", {"timestep", "integrator", "duration"}
    )
    simulation = SimulationSpec(
        timestep_s=sim.number("timestep", kind.max_timestep_s or 0.001, positive=True),
        integrator=sim.choice("integrator", INTEGRATOR_NAMES, "implicitfast"),
        duration_s=sim.number("duration", positive=True) if sim.has("duration") else None,
    )

    if kind.max_timestep_s is not None and simulation.timestep_s > kind.max_timestep_s:
        raise sim.error(
            "timestep",
            f"{simulation.timestep_s:g} s opens the linkage's loops: at most "
            f"{kind.max_timestep_s:g} s",
        )

    road = read_road(top.raw("road"), file, base_dir) if top.has("road") else None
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

    design = read_design(top.raw("design"), file, kind) if top.has("design") else None
    if not design:
        raise top.error("design", f"missing (name at least {', '.join(kind.required)} with bounds)")
    names = {g.name for g in design}
    _complete_components(veh, kind, base, names)
    for prefix, _ in controls:  # the controller replaces the passive damper
        corner = next(c for c in kind.corners if c.prefix == prefix)
        if corner.cs not in names:
            base[corner.cs] = 0.0
    for gene in design:
        if kind.parameters[gene.name].field is None and gene.low < 0:
            raise InputError(
                f"must be at least 0, got {gene.low:g}", file=file, key=f"design.{gene.name}"
            )
    for required in kind.required:
        if required not in names and required not in base:
            raise top.error("design", f"{required} is neither a gene nor a vehicle value")

    objective = read_objective(top.raw("objective", {}), file, kind)
    met = Reader(top.raw("metrics", {}), file, "metrics", {"body_freq"})
    body_freq = met.choice("body_freq", kind.body_freq_methods, "spring")
    ga = read_ga(top.raw("ga", {}), file, sum(not g.pinned for g in design))
    algorithm = top.choice("algorithm", ALGORITHMS, "ga")
    pareto = read_pareto(top, file, kind) if algorithm == "nsga2" else None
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
        controls=controls,
        hardpoints=hardpoints,
        mjcf_xml=mjcf_xml,
        raw=data,
        base_dir=base_dir,
    )
    check_control(scenario, {g.name: g for g in design})
    check_run(scenario, top, sim)
    return scenario


def read_hardpoints(veh: Reader, base_dir: Path) -> hardpoints_file.Hardpoints:
    """A linkage kind's ``vehicle.hardpoints``: a Chrono::Vehicle suspension JSON or
    YAML file, relative to the scenario's folder (``linkage.hardpoints.load``)."""
    if not veh.has("hardpoints"):
        raise veh.error("hardpoints", "missing (the linkage corner's hardpoints file)")
    path = scenario_path(veh, "hardpoints", base_dir)
    if not path.is_file():
        raise veh.error("hardpoints", f"no hardpoints file at {path}")
    return hardpoints_file.load(path)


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
