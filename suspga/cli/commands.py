"""The commands: each reads its input (checked first, at the edge), runs the
computation and emits its result through :func:`~suspga.cli.output.emit` (one JSON
object, or tables). Bad input ends with one line on stderr and exit status 2,
before anything is written.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import warnings
from pathlib import Path
from typing import IO, Any

import numpy as np

from suspga import api, config, report
from suspga.cli import output
from suspga.cli.output import emit, gene_value
from suspga.cli.signals import stop_status, supervised
from suspga.config.scenario import Scenario
from suspga.errors import InputError
from suspga.log import layout as foxglove_layout
from suspga.log import linkage as linkage_log
from suspga.log import writer as runlog
from suspga.log.reader import RunRecord, read_log
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.roads import files as road_files
from suspga.roads import iri
from suspga.roads.profile import Profile, as_profile
from suspga.roads.two_track import TRACKS, TwoTrackRoad, coherence
from suspga.sim.evaluation import Evaluator
from suspga.vehicles import ALL_UNITS, KINDS


def _check_output(path: Path, flag: str) -> None:
    """Refuses an output path before any work is done."""
    parent = path.resolve().parent
    if not parent.is_dir():
        raise InputError(f"folder {parent} does not exist", file=flag)
    if not os.access(parent, os.W_OK):
        raise InputError(f"folder {parent} is not writable", file=flag)
    if path.is_dir():
        raise InputError(f"{path} is a folder", file=flag)


def _iri_payload(result: iri.IriResult) -> dict:
    return {
        "iri_m_per_km": result.iri_m_per_km,
        "iri_in_per_mi": result.iri_in_per_mi,
        "segments": [
            {"start": s.start_m, "end": s.end_m, "iri_m_per_km": s.iri_m_per_km}
            for s in result.segments
        ],
    }


@contextlib.contextmanager
def _profile_numbers(source: str):
    """Numerical trouble with a profile (an overflow, a filter's bad coefficients, a
    resampling that explodes) is the input's fault: one line naming it, no warnings."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            yield
        except (ValueError, FloatingPointError, ArithmeticError, Warning) as exc:
            raise InputError(
                f"the profile's numbers break down ({exc})"[:300], file=source
            ) from None


def _roughness(profile: Profile, source: str, segment_m: float) -> iri.IriResult:
    with _profile_numbers(source):
        result = iri.iri(iri.resample(profile), segment_m=segment_m)
    values = [result.iri_m_per_km, *(s.iri_m_per_km for s in result.segments)]
    if not np.all(np.isfinite(values)):
        raise InputError(
            "its IRI is not finite: resampling the irregular spacing explodes", file=source
        )
    return result


def cmd_iri(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    path = Path(args.file)
    profile = road_files.read_road_file(
        path,
        fmt=args.format,
        distance_units=args.units,
        elevation_units=args.units,
        channel=args.channel,
    )
    result = _roughness(profile, str(path), args.segment)

    def table(out: IO[str]) -> None:
        out.write(f"{path}: {len(profile.distance_m)} samples over {profile.length_m:.2f} m\n")
        out.write(f"IRI {result.iri_m_per_km:.3f} m/km  ({result.iri_in_per_mi:.1f} in/mi)\n\n")
        out.write(f"{'start (m)':>10} {'end (m)':>10} {'IRI (m/km)':>11}\n")
        for s in result.segments:
            out.write(f"{s.start_m:10.2f} {s.end_m:10.2f} {s.iri_m_per_km:11.3f}\n")

    emit(out, _iri_payload(result), as_json=args.json, table=table)
    return 0


def cmd_road(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    if args.plot is not None:
        _check_output(args.plot, "--plot")
    scen = config.load(args.scenario)
    road = scen.road
    paths = (
        {side: road.track(side) for side in TRACKS}
        if isinstance(road, TwoTrackRoad)
        else {"road": road}
    )
    spacing = road.sampling_m if len(paths) > 1 else None  # both paths on one grid
    with _profile_numbers(scen.source):
        profiles = {
            name: iri.resample(as_profile(r, spacing_m=spacing), spacing)
            for name, r in paths.items()
        }
    results = {name: _roughness(p, scen.source, 100.0) for name, p in profiles.items()}

    def describe(profile: Profile, result: iri.IriResult) -> dict:
        return {
            "length_m": profile.length_m,
            "spacing_m": profile.spacing_m,
            "samples": len(profile.distance_m),
            # about the mean; np.std squares one copy in place (a long profile's memory)
            "rms_elevation_m": float(np.std(profile.elevation_m)),
            **_iri_payload(result),
        }

    first = next(iter(paths))
    info = {
        "scenario": scen.name,
        "source": getattr(road, "source", "") or f"sine, wavelength {road.wavelength_m:g} m",
        **describe(profiles[first], results[first]),
        "speed_mps": scen.speed_mps,
        "duration_s": (scen.nstep - 1) * scen.simulation.timestep_s,
    }
    coh = None
    if len(paths) > 1:
        info["tracks"] = {name: describe(profiles[name], results[name]) for name in paths}
        coh = coherence(road, profiles["left"], profiles["right"])
        info["coherence"] = {
            "model": road.coherence,
            "track_width_m": road.track_width_m,
            "bands_cycle_per_m": coh.bands.tolist(),
            "estimated": coh.band_estimate.tolist(),
            "modelled": None if coh.band_model is None else coh.band_model.tolist(),
        }
    if args.plot is not None:
        report.road_figure(profiles, results, scen.name, args.plot, coherence=coh)

    def table(out: IO[str]) -> None:
        out.write(f"scenario   {scen.name}  ({scen.source})\n")
        out.write(f"road       {info['source']}\n")
        if len(paths) == 1:
            out.write(
                f"length     {info['length_m']:.2f} m, {info['samples']} samples at "
                f"{info['spacing_m']:.4g} m\n"
            )
            out.write(f"rms elev.  {1000 * info['rms_elevation_m']:.2f} mm\n")
            out.write(
                f"IRI        {info['iri_m_per_km']:.3f} m/km ({info['iri_in_per_mi']:.1f} in/mi)\n"
            )
        for name, d in info.get("tracks", {}).items():
            out.write(
                f"{name:<10} {d['length_m']:.2f} m, {d['samples']} samples at "
                f"{d['spacing_m']:.4g} m, rms {1000 * d['rms_elevation_m']:.2f} mm, "
                f"IRI {d['iri_m_per_km']:.3f} m/km\n"
            )
        if coh is not None:
            out.write(f"coherence  left/right, {road.coherence} model\n")
            out.write(f"{'band (cycle/m)':>18} {'estimated':>10} {'model':>8}\n")
            for k, (lo, hi) in enumerate(coh.bands):
                model = "-" if coh.band_model is None else f"{coh.band_model[k]:.3f}"
                out.write(f"{lo:8.2f} - {hi:<7.2f} {coh.band_estimate[k]:10.3f} {model:>8}\n")
        out.write(f"run        {_drives(scen)}\n")
        if args.plot is not None:
            out.write(f"figure     {args.plot}\n")

    emit(out, info, as_json=args.json, table=table)
    return 0


def cmd_simulate(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    scen = api.load(args.scenario)
    design = config.parse_design(scen, args.design)
    (result,) = api.simulate(scen, [design], threads=args.threads)
    payload = {"design": result.design, "metrics": output.json_numbers(result.metrics)}
    if result.failure:
        payload["failure"] = result.failure

    def table(out: IO[str]) -> None:
        _scenario_header(out, scen)
        output.design_table(out, result.design)
        if result.failure:
            out.write(f"FAILED: {result.failure}\n")
        output.metrics_table(out, result.metrics)

    emit(out, payload, as_json=args.json, table=table)
    return 0


def _drives(scen: Scenario) -> str:
    """``7.500 s at 8 m/s, 4.285 s at 14 m/s``: each speed's run."""
    dt = scen.simulation.timestep_s
    return ", ".join(f"{(scen.at_speed(v).nstep - 1) * dt:.3f} s at {v:g} m/s" for v in scen.speeds)


def _scenario_header(out: IO[str], scen: Scenario) -> None:
    out.write(f"scenario  {scen.name}  ({scen.source})\n")
    dt = scen.simulation.timestep_s
    combine = f" ({scen.speed_combine} over the speeds)" if len(scen.speeds) > 1 else ""
    out.write(
        f"road      {_drives(scen)}{combine}, dt {dt:g} s, {scen.simulation.integrator}"
        + (f", tyre envelope {scen.road_envelope_m:g} m" if scen.road_envelope_m else "")
        + "\n"
    )


def cmd_optimize(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    if args.log is not None and args.no_log:
        raise InputError("--log and --no-log contradict each other", file="--log")
    if args.resume is not None:
        if (
            args.scenario
            or args.population
            or args.generations
            or args.batch
            or (args.seed is not None)
        ):
            raise InputError(
                "takes no scenario, --seed, --population, --generations or --batch: "
                "the log holds them",
                file="--resume",
            )
        record = api.read_log(args.resume)
        scen, total = None, _generations_of(record)
        default = args.resume.with_name(args.resume.stem + "-resumed.mcap")
    else:
        record, scen = None, api.load(args.scenario or config.default_scenario_path())
        spec = scen.pareto if scen.algorithm == "nsga2" else scen.ga.params
        total = args.generations or spec.generations
        default = None
    log_path = _log_path(args, default, scen)
    progress = None if args.quiet else output.Progress(err, total)
    common = {
        "executor": args.executor,
        "threads": args.threads,
        "log": log_path,
        "callback": progress,
        "argv": ["suspga", *(args.argv or [])],
    }
    with supervised(progress, log_path, err) as run:
        if record is not None:
            result = api.resume(args.resume, stop=run.stop, **common)
        else:
            result = api.optimize(scen, stop=run.stop, **_run_flags(args), **common)
    if run.interrupted:
        return run.status
    scen = result.scenario
    status = stop_status(result.stop_reason, result.generations, log_path, err)
    if result.algorithm == "nsga2":
        _print_pareto(args, scen, result, out)
    else:
        _print_ga(args, scen, result, out)
    return status


def _run_flags(args: argparse.Namespace) -> dict:
    """The optimiser settings a command line overrides (None: the scenario's)."""
    return {
        "seed": args.seed,
        "population": args.population,
        "generations": args.generations,
        "batch": args.batch,
    }


def _generations_of(record: RunRecord) -> int:
    """The generation limit a log's run was made with (for the progress display)."""
    try:
        settings = json.loads(record.metadata.get("settings", "{}"))
        return int((settings.get("ga") or settings.get("nsga2") or {})["generations"])
    except (KeyError, TypeError, ValueError):
        return 1


def _print_ga(args: argparse.Namespace, scen: Scenario, result: api.Result, out: IO[str]) -> None:
    raw = result.raw
    history = result.history
    polish = (
        history[-1].simulations - history[-2].simulations
        if len(history) > 1 and history[-1].polish
        else 0
    )
    payload = {
        "best": result.best,
        "objective": result.objective,
        "metrics": output.json_numbers(result.metrics),
        **_run_counts(result),
        "mode": result.settings.mode,
        "batch": raw.batch,
        "rounds": result.rounds,
        "polish_simulations": polish,
    }

    def table(out: IO[str]) -> None:
        _scenario_header(out, scen)
        out.write(
            f"GA        mode {result.settings.mode}, population {result.settings.population}, "
            f"seed {result.seed}: "
            f"stopped ({result.stop_reason}) after {result.generations} generations"
            + (f" (the last a polish of {polish} simulations)" if history[-1].polish else "")
            + f", {result.evaluations} evaluations, {result.simulations} simulations "
            f"in {result.rounds} rounds (batch {raw.batch}), "
            f"{result.wall_s:.1f} s\n"
        )
        if result.log is not None:
            out.write(f"log       {result.log}\n")
        out.write("\nbest design\n")
        output.design_table(out, result.best)
        if result.failure:
            out.write(f"FAILED: {result.failure}\n")
        output.metrics_table(out, result.metrics)

    emit(out, payload, as_json=args.json, table=table)


def _run_counts(result: api.Result) -> dict:
    """What an optimisation's JSON reports of any run (GA or NSGA-II)."""
    return {
        "generations": result.generations,
        "evaluations": result.evaluations,
        "simulations": result.simulations,
        "wall_s": result.wall_s,
        "stop_reason": result.stop_reason,
        "seed": result.seed,
        "log": None if result.log is None else str(result.log),
    }


def _log_path(args: argparse.Namespace, default: Path | None, scen: Scenario | None) -> Path | None:
    """The log file this run writes, or None for --no-log: --log, else ``default``, else
    ``logs/<scenario>-<time>-seed<N>.mcap`` (the folder made if missing)."""
    if args.no_log:
        return None
    if args.log is not None:
        return args.log
    if default is not None:
        return default
    seed = args.seed
    if seed is None:
        seed = scen.pareto.seed if scen.algorithm == "nsga2" else scen.ga.seed
    path = runlog.default_log_path(scen, seed)
    try:
        path.parent.mkdir(exist_ok=True)
    except OSError as exc:
        raise InputError(
            f"cannot make the log folder {path.parent} ({exc.strerror or exc})", file="--log"
        ) from None
    return path


def _print_pareto(
    args: argparse.Namespace, scen: Scenario, result: api.Result, out: IO[str]
) -> None:
    """``suspga optimize`` of an ``algorithm: nsga2`` scenario: a Pareto front."""
    payload = {
        "front": result.front,
        "hypervolume": result.hypervolume,
        "reference": list(result.reference),
        **_run_counts(result),
        "rounds": result.rounds,
        "weighted_optimum": result.weighted_optimum,
    }

    def table(out: IO[str]) -> None:
        _scenario_header(out, scen)
        out.write(
            f"NSGA-II   population {result.settings.population}, seed {result.seed}: "
            f"stopped ({result.stop_reason}) after {result.generations} generations, "
            f"{result.evaluations} evaluations, {result.simulations} simulations, "
            f"{result.wall_s:.1f} s\n"
            f"front     {len(result.front)} designs, hypervolume {result.hypervolume:.6g} "
            f"(reference {', '.join(f'{v:.4g}' for v in result.reference)})\n"
        )
        if result.log is not None:
            out.write(f"log       {result.log}\n")
        output.front_table(out, result.front, result.weighted_optimum)

    emit(out, payload, as_json=args.json, table=table)


def cmd_landscape(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    if args.plot is not None:
        _check_output(args.plot, "--plot")
    scen = api.load(args.scenario)
    if len(scen.genes) != 2:
        raise InputError(
            f"a landscape needs exactly two free genes, found {len(scen.genes)}",
            file=scen.source,
            key="design",
        )
    if not args.no_ga and scen.algorithm != "ga":
        raise InputError(
            "the landscape's GA run needs algorithm: ga (or give --no-ga)",
            file=scen.source,
            key="algorithm",
        )
    with Evaluator(scen, threads=args.threads) as evaluator:
        space = DesignSpace.from_genes(scen.genes)
        truth_problem = CachedObjective(evaluator.evaluate, space)
        land = landscape(truth_problem, grid=args.grid)
    ga = None
    if not args.no_ga:
        limit = args.generations or scen.ga.params.generations
        progress = None if args.quiet else output.Progress(err, limit)
        ga = api.optimize(scen, threads=args.threads, callback=progress, **_run_flags(args))
        if progress:
            progress.close()
        seed = ga.seed
    if args.plot is not None:
        report.landscape_figure(
            land,
            f"{scen.name}: objective",
            args.plot,
            ga_point=None if ga is None else np.array(list(ga.best.values())),
        )
    f_star = land.optimum_objective
    payload = {
        "genes": list(land.names),
        "grid": args.grid,
        "grid_best": {
            "design": space.design(land.grid_best),
            "objective": land.grid_best_objective,
        },
        "optimum": {"design": space.design(land.optimum), "objective": f_star},
        "evaluations": truth_problem.evaluations,
        "simulations": truth_problem.simulations,
    }
    if ga is not None:
        payload["ga"] = {
            "best": ga.best,
            "objective": ga.objective,
            "gap": (ga.objective - f_star) / abs(f_star),
            "simulations": ga.simulations,
            "seed": seed,
        }

    def table(out: IO[str]) -> None:
        _scenario_header(out, scen)
        out.write(
            f"grid      {args.grid} x {args.grid} = {args.grid**2} designs, "
            f"{truth_problem.simulations} simulations with the polish\n\n"
        )
        out.write(f"{'':<12}" + "".join(f"{n:>14}" for n in land.names) + f"{'objective':>14}\n")
        rows = [
            ("grid best", land.grid_best, land.grid_best_objective),
            ("optimum", land.optimum, f_star),
        ]
        if ga is not None:
            rows.append(("GA", list(ga.best.values()), ga.objective))
        for label, x, f in rows:
            out.write(f"{label:<12}" + "".join(f"{gene_value(v):>14}" for v in x) + f"{f:>14.6g}\n")
        if ga is not None:
            out.write(
                f"\nGA gap to the optimum: {100 * payload['ga']['gap']:.3f} % "
                f"({ga.simulations} simulations, seed {seed})\n"
            )
        if args.plot is not None:
            out.write(f"figure    {args.plot}\n")

    emit(out, payload, as_json=args.json, table=table)
    return 0


def _summary(record: RunRecord) -> dict:
    best = record.best
    last = record.generations[-1] if record.generations else None
    return {
        "scenario": record.scenario_name,
        "kind": record.kind.name,
        "seed": record.metadata.get("seed"),
        "complete": record.complete,
        "generations": None if last is None else last["generation"],
        "evaluations": None if last is None else last["evaluations"],
        "simulations": None if last is None else last["simulations"],
        "best": None if best is None else best["genes"],
        "objective": None if best is None else best["objective"],
        "metrics": None if best is None else best["metrics"],
        **_front_summary(record),
    }


def _front_summary(record: RunRecord) -> dict:
    """An NSGA-II log's final front and its hypervolume (nothing for a GA log)."""
    if not record.fronts:
        return {}
    final = record.final_front or record.fronts[-1]
    return {
        "front": [{"design": p["genes"], "objectives": p["objectives"]} for p in final["points"]],
        "hypervolume": final["hypervolume"],
        "hypervolume_per_generation": [f["hypervolume"] for f in record.fronts],
        "weighted_optimum": final.get("weighted_optimum"),
    }


def _check_tradeoff(records: list) -> None:
    """Every log of a trade-off figure has a feasible design with its metrics."""
    for r in records:
        designs = report.feasible_designs(r)
        if not designs:
            raise InputError("holds no feasible design to draw", file=str(r.path))
        for name in (report.COMFORT, *report.TRADE_AGAINST):
            if designs[0]["metrics"].get(name) is None:
                raise InputError(
                    f"has no {name} metric for the trade-off figure (a quarter car's)",
                    file=str(r.path),
                )


def cmd_report(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    record = read_log(args.log)
    if record.is_kinematics:
        return _kinematics_report(args, record, out)
    if not record.generations:
        raise InputError("the log holds no complete generation", file=str(args.log))
    compared = [record]
    for other in args.against:
        if other.resolve() == args.log.resolve():
            raise InputError("is the log being reported", file=str(other), key="--against")
        compared.append(read_log(other))
    if args.against or record.kind.controls:
        _check_tradeoff(compared)
    folder = _report_folder(args)
    written = []
    drawers = report.figures(record)
    if args.against or record.kind.controls:
        drawers["tradeoff.png"] = lambda p: report.tradeoff_figure(compared, ALL_UNITS, p)
    for name, draw in drawers.items():
        draw(folder / name)
        written.append(str(folder / name))
    summary = {**_summary(record), "figures": written}

    def table(out: IO[str]) -> None:
        state = (
            "complete" if record.complete else "cut short (read to its last complete generation)"
        )
        out.write(f"log       {args.log} ({state})\n")
        out.write(
            f"scenario  {summary['scenario']} ({summary['kind']}), seed {summary['seed']}: "
            f"{summary['generations']} generations, {summary['evaluations']} evaluations, "
            f"{summary['simulations']} simulations\n"
        )
        if "front" in summary:
            out.write(f"hypervolume {summary['hypervolume']:.6g}\n")
            output.front_table(out, summary["front"], summary["weighted_optimum"])
        else:
            out.write("\nbest design\n")
            output.design_table(out, summary["best"])
            output.metrics_table(
                out,
                {k: (v if v is not None else float("nan")) for k, v in summary["metrics"].items()},
            )
        out.write("\nfigures\n" + "".join(f"  {w}\n" for w in written))

    emit(out, summary, as_json=args.json, table=table)
    return 0


def _report_folder(args: argparse.Namespace) -> Path:
    """The report's folder (``--out``, or beside the log), made if missing."""
    folder = args.out or args.log.with_name(args.log.stem + "-report")
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder} exists and is not a folder", file="--out")
    if not folder.exists():
        _check_output(folder, "--out")  # its parent: there and writable
        try:
            folder.mkdir()
        except OSError as exc:
            raise InputError(
                f"cannot make {folder} ({exc.strerror or exc})", file="--out"
            ) from None
    _check_output(folder / "x.png", "--out")
    return folder


def _kinematics_report(args: argparse.Namespace, record: Any, out: IO[str]) -> int:
    """``suspga report`` of a kinematics log: its K&C curves (kinematics.png)."""
    if args.against:
        raise InputError("a kinematics log has no trade-off to draw", file="--against")
    if not record.kinematics:
        raise InputError("the log holds no travel of its sweep", file=str(args.log))
    k = linkage_log.sweep_of(record.kinematics, record.metadata)
    folder = _report_folder(args)
    figure = folder / "kinematics.png"
    name = Path(record.metadata["file"]).name
    report.kinematics_figure(k, f"{name} ({record.metadata['template']})", figure)
    summary = {
        "log": str(args.log), "file": record.metadata["file"],
        "template": record.metadata["template"], "travels": len(record.kinematics),
        **{key: getattr(k, key) for key in linkage_log.AT_DESIGN}, "figures": [str(figure)],
    }  # fmt: skip

    def table(out: IO[str]) -> None:
        out.write(f"log       {args.log} (kinematics of {summary['file']}, "
                  f"{summary['template']}, {summary['travels']} travels)\n")  # fmt: skip
        out.write(
            f"at design: camber gain {k.camber_gain_deg_per_m:.2f} deg/m, bump steer "
            f"{k.bump_steer_deg_per_m:.2f} deg/m, motion ratio {k.motion_ratio_design:.4f}\n"
        )
        out.write(f"\nfigures\n  {figure}\n")

    emit(out, summary, as_json=args.json, table=table)
    return 0


MAX_TRAVEL_M = 0.3  # a sweep further than this from design is no suspension's
MAX_STEPS = 401


def cmd_kinematics(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    from suspga.linkage import hardpoints, kinematics

    low, high = args.travel
    if not (np.isfinite(low) and np.isfinite(high) and low < high):
        raise InputError("MIN must be below MAX, both finite", file="--travel")
    if max(abs(low), abs(high)) > MAX_TRAVEL_M:
        raise InputError(f"beyond {MAX_TRAVEL_M:g} m of travel", file="--travel")
    if not 2 <= args.steps <= MAX_STEPS:
        raise InputError(f"must lie within 2 and {MAX_STEPS}", file="--steps")
    if args.plot is not None:
        _check_output(args.plot, "--plot")
    if args.log is not None:
        runlog.check_new(args.log)
    corner = hardpoints.load(args.file)
    radius = corner.tyre_radius_m
    if args.tyre_radius is not None:
        radius = hardpoints.check_tyre_radius(args.tyre_radius, "--tyre-radius", "")
    try:
        k = kinematics.sweep(corner, low, high, args.steps, radius)
    except kinematics.Locked as exc:
        raise InputError(str(exc), file=str(args.file)) from None
    if args.plot is not None:
        report.kinematics_figure(k, f"{args.file.name} ({corner.template})", args.plot)
    if args.log is not None:
        linkage_log.write(args.log, corner, k, args.file, sys.argv)
    payload = {"file": str(args.file), "template": corner.template, **k.as_json()}
    if args.log is not None:
        payload["log"] = str(args.log)

    def table(out: IO[str]) -> None:
        out.write(f"{args.file} ({corner.template}), chassis fixed\n")
        ground = k.tyre_radius_m is not None
        out.write(f"{'travel mm':>10}{'camber':>9}{'toe':>9}{'caster':>9}{'kingpin':>9}"
                  f"{'spring mm':>11}{'MR':>8}")  # fmt: skip
        out.write(f"{'RC mm':>9}{'scrub mm':>10}{'trail mm':>10}\n" if ground else "\n")
        for i in range(len(k.travel_m)):
            out.write(
                f"{k.travel_m[i] * 1e3:10.1f}{k.camber_deg[i]:9.3f}{k.toe_deg[i]:9.3f}"
                f"{k.caster_deg[i]:9.3f}{k.kingpin_deg[i]:9.3f}"
                f"{k.spring_length_m[i] * 1e3:11.2f}{k.motion_ratio[i]:8.4f}"
            )
            if ground:
                out.write(
                    f"{k.roll_centre_height_m[i] * 1e3:9.1f}{k.scrub_radius_m[i] * 1e3:10.1f}"
                    f"{k.trail_m[i] * 1e3:10.1f}"
                )
            out.write("\n")
        out.write(
            f"at design: camber gain {k.camber_gain_deg_per_m:.2f} deg/m, bump steer "
            f"{k.bump_steer_deg_per_m:.2f} deg/m (angles in deg; camber + top out, "
            "toe + in)\n"
        )
        if ground:
            out.write(
                f"roll centre {k.roll_centre_height_design_m * 1e3:.1f} mm above the ground "
                f"at design (tyre radius {k.tyre_radius_m:g} m)\n"
            )
        else:
            out.write("roll centre, scrub radius, trail: give --tyre-radius (m)\n")
        if k.wheel_rate_design_n_per_m is not None:
            out.write(
                f"wheel rate {k.wheel_rate_design_n_per_m / 1e3:.1f} N/mm at design (the "
                "file's spring through the motion ratio, k MR^2)\n"
            )

    emit(out, payload, as_json=args.json, table=table)
    return 0


def cmd_hardpoints(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    from suspga.linkage import study as hardpoint_study

    if args.seed is not None and args.seed < 0:
        raise InputError("must be a whole number, 0 or more", file="--seed")
    study = hardpoint_study.load(args.study)
    if study.pareto is not None:
        return _hardpoint_front(study, args, out)
    got = hardpoint_study.run(study, args.seed)
    r = got.result
    payload = {
        "study": study.name,
        "best": got.design,
        "objective": got.metrics["objective"],
        "metrics": {k: v for k, v in got.metrics.items() if k != "objective"},
        "targets": {k: {"value": v, "scale": s} for k, (v, s) in study.targets.items()},
        "stop_reason": r.stop_reason,
        "generations": r.history[-1].generation,
        "evaluations": r.evaluations,
        "simulations": r.simulations,
    }

    def table(out: IO[str]) -> None:
        out.write(
            f"study     {study.name}  ({args.study})\nGA        stopped ({r.stop_reason}) after "
            f"{payload['generations']} generations, {r.evaluations} evaluations, "
            f"{r.simulations} sweeps\n\nbest design\n"
        )
        space = study.space
        for name, value, low, high in zip(space.names, r.best, space.low, space.high, strict=True):
            out.write(f"  {name:<24}{value:10.5f} m   within [{low:g}, {high:g}]\n")
        out.write(f"\n{'metric':<32}{'value':>12}{'target':>10}\n")
        for name, value in payload["metrics"].items():
            if name.endswith("_deviation"):
                continue
            target = study.targets.get(name)
            shown = f"{target[0]:10g}" if target else ""
            out.write(f"{name:<32}{value:12.5g}{shown}\n")
        out.write(f"{'objective':<32}{payload['objective']:12.5g}\n")

    emit(out, payload, as_json=args.json, table=table)
    return 0


def _hardpoint_front(study, args: argparse.Namespace, out: IO[str]) -> int:
    """``suspga hardpoints`` on an NSGA-II study: the front, a design a line."""
    from suspga.linkage import study as hardpoint_study

    r = hardpoint_study.run_pareto(study, args.seed)
    names, objectives = study.space.names, study.pareto.objectives
    front = [
        {"design": dict(zip(names, map(float, x), strict=True)),
         "objectives": dict(zip(objectives, map(float, f), strict=True))}
        for x, f in zip(r.genes, r.objectives, strict=True)
    ]  # fmt: skip
    payload = {
        "study": study.name, "front": front, "hypervolume": r.hypervolume,
        "reference": [float(v) for v in r.reference], "generations": study.pareto.generations,
        "evaluations": r.evaluations, "simulations": r.simulations, "stop_reason": r.stop_reason,
    }  # fmt: skip

    def table(out: IO[str]) -> None:
        out.write(
            f"study     {study.name}  ({args.study})\nNSGA-II   {r.stop_reason}: "
            f"{len(front)} designs on the front, hypervolume {r.hypervolume:.6g}, "
            f"{r.evaluations} evaluations, {r.simulations} sweeps\n\n"
        )
        columns = (*names, *objectives)
        width = max(12, *(len(n) + 2 for n in columns))
        out.write("".join(f"{n:>{width}}" for n in columns) + "\n")
        for x, f in zip(r.genes, r.objectives, strict=True):
            out.write("".join(f"{v:{width}.6g}" for v in (*x, *f)) + "\n")

    emit(out, payload, as_json=args.json, table=table)
    return 0


def cmd_inspect(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    record = read_log(args.log)
    start, end = record.time_span_ns
    info = {
        "log": str(args.log),
        "scenario": record.scenario_name,
        "complete": record.complete,
        "schema_version": record.schema_version,
        "topics": {
            t: {"messages": n, "schema": record.schemas.get(t, "")}
            for t, n in sorted(record.counts.items())
        },
        "attachments": sorted(record.attachments),
        "time_span_s": (end - start) / 1e9,
        "metadata": record.metadata,
        **{k: v for k, v in _summary(record).items() if k != "scenario"},
    }

    def table(out: IO[str]) -> None:
        out.write(f"log        {args.log} ({'complete' if record.complete else 'cut short'})\n")
        if record.is_kinematics:
            meta = record.metadata
            out.write(f"sweep      kinematics of {meta['file']} ({meta['template']}), "
                      f"{len(record.kinematics)} travels\n")  # fmt: skip
        else:
            out.write(
                f"scenario   {record.scenario_name} ({info['kind']}), seed {info['seed']}; "
                f"log schema {info['schema_version']}\n"
            )
        out.write(f"time span  {info['time_span_s']:.3f} s\n")
        out.write(f"attached   {', '.join(info['attachments'])}\n\n")
        out.write(f"{'topic':<32} {'messages':>9}  schema\n")
        for topic, t in info["topics"].items():
            out.write(f"{topic:<32} {t['messages']:>9}  {t['schema']}\n")
        if info["best"]:
            if not record.is_pareto:
                what = "best"
            elif info.get("weighted_optimum"):
                what = "weighted-sum optimum under the constraints"
            else:
                what = "front point with the lowest single objective"
            out.write(
                f"\n{what} after {info['generations']} generations: "
                + ", ".join(f"{k}={gene_value(v)}" for k, v in info["best"].items())
                + f", objective {info['objective']:.6g}\n"
            )
        if "front" in info:
            out.write(
                f"front      {len(info['front'])} designs, hypervolume {info['hypervolume']:.6g}\n"
            )

    emit(out, info, as_json=args.json, table=table)
    return 0


def cmd_layout(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    _check_output(args.out, "--out")
    kind, algorithm, genes, objectives = KINDS["quarter_car"], "ga", {}, []
    record = None if args.for_log is None else read_log(args.for_log)
    if record is not None and record.is_kinematics:
        if not record.kinematics:
            raise InputError("the log holds no travel of its sweep", file=str(args.for_log))
        layout = foxglove_layout.kinematics_layout(record.kinematics[0], record.metadata)
    else:
        if record is not None:
            kind, algorithm = record.kind, ("nsga2" if record.fronts else "ga")
            genes = record.response_genes
            objectives = record.fronts[-1]["objectives"] if record.fronts else []
        layout = foxglove_layout.build_layout(kind, algorithm, genes, objectives)
    text = json.dumps(layout, indent=1) + "\n"
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, args.out)
    out.write(f"wrote {args.out}: in Foxglove, Layouts > Import from file, then open a log\n")
    return 0


COMMANDS = {
    "simulate": cmd_simulate,
    "optimize": cmd_optimize,
    "landscape": cmd_landscape,
    "report": cmd_report,
    "inspect": cmd_inspect,
    "kinematics": cmd_kinematics,
    "hardpoints": cmd_hardpoints,
    "layout": cmd_layout,
    "iri": cmd_iri,
    "road": cmd_road,
}
