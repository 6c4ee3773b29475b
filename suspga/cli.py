"""Command-line interface: the terminal edge of suspga.

Every command reads its input through :mod:`suspga.scenario` (which checks it all
first), runs the pure computation, and prints. Bad input of any kind ends with
one line on stderr and exit status 2, before anything is written.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import os
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import IO

import numpy as np

from suspga import (
    __version__,
    console,
    executors,
    foxglove_layout,
    iri,
    logreader,
    report,
    road_files,
    roads,
    runlog,
    scenario,
)
from suspga.errors import InputError
from suspga.evaluation import Evaluator
from suspga.optim.driver import StopRules
from suspga.optim.ga import GAParams
from suspga.optim.landscape import landscape
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.optim.termination import StopRequest
from suspga.study import run_pareto_study, run_study


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump) through InputError."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise InputError(message, file=self.prog)


def _add_ga_flags(parser: argparse.ArgumentParser) -> None:
    """The flags every GA-running command shares."""
    parser.add_argument("--seed", type=_natural, default=None, help="GA seed (default: ga.seed)")
    parser.add_argument(
        "--population",
        type=_at_least_two,
        default=None,
        help="individuals per generation (default: ga.population)",
    )
    parser.add_argument(
        "--generations",
        type=_positive_int,
        default=None,
        help="generation limit (default: ga.generations)",
    )
    parser.add_argument(
        "--threads", type=_threads, default=None, help="rollout threads (default: all cores)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.add_argument("--quiet", action="store_true", help="no progress display on stderr")


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


MAX_THREADS = 256


def _executor(text: str) -> str:
    try:
        return executors.parse_executor(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(exc.problem) from None


def _threads(text: str) -> int:
    value = _positive_int(text)
    if value > MAX_THREADS:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_THREADS}, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="suspga",
        description="MuJoCo-backed suspension design study (quarter car, ride metrics, GA).",
    )
    parser.add_argument("--version", action="version", version=f"suspga {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    sim = commands.add_parser(
        "simulate",
        help="simulate one design and print its ride metrics",
        description="Simulate one design over the scenario's road and print its ride metrics.",
    )
    sim.add_argument("scenario", help="scenario YAML file")
    sim.add_argument(
        "--design",
        nargs="+",
        default=[],
        metavar="NAME=VALUE",
        help="gene values, e.g. ks=71744 cs=48774 (default: midpoint of each gene's bounds)",
    )
    sim.add_argument(
        "--threads", type=_threads, default=None, help="rollout threads (default: all cores)"
    )
    sim.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    sim.set_defaults(run=cmd_simulate)

    opt = commands.add_parser(
        "optimize",
        help="tune the design genes with the report's GA",
        description="Run the genetic algorithm over the scenario's design genes. Without a "
        "scenario, the default study: the report's measured-road set-up on its stand-in road.",
    )
    opt.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help="scenario YAML file (default: scenarios/paper_pa42.yaml)",
    )
    _add_ga_flags(opt)
    opt.add_argument(
        "--log",
        type=Path,
        default=None,
        metavar="PATH",
        help="MCAP log to write (default: logs/<scenario>-<UTC time>-seed<N>.mcap)",
    )
    opt.add_argument("--no-log", action="store_true", help="write no log")
    opt.add_argument(
        "--executor",
        type=_executor,
        default="local",
        metavar="local|dask-local:N|dask://HOST:PORT",
        help="where populations are evaluated (default: local threads)",
    )
    opt.add_argument(
        "--resume",
        type=Path,
        default=None,
        metavar="LOG",
        help="continue the run in LOG from its last completed generation "
        "(new log: LOG-resumed.mcap unless --log)",
    )
    opt.set_defaults(run=cmd_optimize)

    land = commands.add_parser(
        "landscape",
        help="ground truth: the objective on a grid of two genes",
        description="Evaluate the objective over a grid of the 2-gene design space, polish "
        "the best point with a local optimiser, and compare the GA's answer.",
    )
    land.add_argument("scenario", help="scenario YAML file with two free genes")
    land.add_argument("--grid", type=_grid_size, default=41, help="points per axis (default 41)")
    land.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="PNG",
        help="write the contour with the optimum and the GA's answer",
    )
    land.add_argument("--no-ga", action="store_true", help="skip the GA run")
    _add_ga_flags(land)
    land.set_defaults(run=cmd_landscape)

    rep = commands.add_parser(
        "report",
        help="the report's figures and a summary table from a run log",
        description="Draw the report's figure set (Figs. 5-11) from an MCAP run log alone.",
    )
    rep.add_argument("log", type=Path, help="MCAP run log (a cut-short log works too)")
    rep.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="folder for the PNG files (default: next to the log, <log>-report/)",
    )
    rep.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    rep.set_defaults(run=cmd_report)

    ins = commands.add_parser(
        "inspect",
        help="what is in a run log",
        description="Topics, counts, time span, best design of a log.",
    )
    ins.add_argument("log", type=Path, help="MCAP run log")
    ins.add_argument("--json", action="store_true", help="print one JSON object")
    ins.set_defaults(run=cmd_inspect)

    lay = commands.add_parser(
        "layout",
        help="write the Foxglove layout for suspga logs",
        description="Write the Foxglove layout (import it once in "
        "Foxglove: Layouts > Import from file).",
    )
    lay.add_argument(
        "--out",
        type=Path,
        default=Path("suspga-layout.json"),
        metavar="FILE",
        help="where to write it (default: suspga-layout.json)",
    )
    lay.add_argument(
        "--for",
        dest="for_log",
        type=Path,
        metavar="LOG",
        help="fit the layout to this log (GA or NSGA-II, quarter or half car); "
        "default: a GA run of the quarter car",
    )
    lay.set_defaults(run=cmd_layout)

    iri_cmd = commands.add_parser(
        "iri",
        help="International Roughness Index of a profile file",
        description="IRI (ASTM E1926) of a profile file, whole and per segment.",
    )
    iri_cmd.add_argument("file", help="two-column text/CSV (distance, elevation) or UMTRI ERD file")
    iri_cmd.add_argument(
        "--segment",
        type=_positive_float,
        default=100.0,
        metavar="M",
        help="segment length in metres (default 100)",
    )
    iri_cmd.add_argument(
        "--units",
        choices=list(roads.UNITS_TO_M),
        default=None,
        help="units of both columns (default: m, or what an ERD file says)",
    )
    iri_cmd.add_argument(
        "--format",
        choices=list(road_files.FORMATS),
        default="auto",
        help="file format (default: detect)",
    )
    iri_cmd.add_argument("--channel", type=_positive_int, default=1, help="ERD channel (default 1)")
    iri_cmd.add_argument(
        "--json", action="store_true", help="print one JSON object and nothing else"
    )
    iri_cmd.set_defaults(run=cmd_iri)

    road_cmd = commands.add_parser(
        "road",
        help="describe a scenario's road (length, roughness, PSD)",
        description="Length, spacing, RMS elevation and IRI of a scenario's road.",
    )
    road_cmd.add_argument("scenario", help="scenario YAML file")
    road_cmd.add_argument(
        "--json", action="store_true", help="print one JSON object and nothing else"
    )
    road_cmd.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="PNG",
        help="write a figure of the profile and its PSD against ISO 8608",
    )
    road_cmd.set_defaults(run=cmd_road)
    return parser


def _grid_size(text: str) -> int:
    value = _positive_int(text)
    if not 3 <= value <= 501:
        raise argparse.ArgumentTypeError(f"must be in [3, 501], got {value}")
    return value


def _natural(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def _at_least_two(text: str) -> int:
    value = _positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"must be at least 2, got {value}")
    if value > scenario.MAX_POPULATION:
        raise argparse.ArgumentTypeError(f"must be at most {scenario.MAX_POPULATION}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value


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


def _roughness(profile: roads.Profile, source: str, segment_m: float) -> iri.IriResult:
    try:
        return iri.iri(iri.resample(profile), segment_m=segment_m)
    except ValueError as exc:
        raise InputError(str(exc), file=source) from None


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
    if args.json:
        json.dump(_iri_payload(result), out)
        out.write("\n")
        return 0
    out.write(f"{path}: {len(profile.distance_m)} samples over {profile.length_m:.2f} m\n")
    out.write(f"IRI {result.iri_m_per_km:.3f} m/km  ({result.iri_in_per_mi:.1f} in/mi)\n\n")
    out.write(f"{'start (m)':>10} {'end (m)':>10} {'IRI (m/km)':>11}\n")
    for s in result.segments:
        out.write(f"{s.start_m:10.2f} {s.end_m:10.2f} {s.iri_m_per_km:11.3f}\n")
    return 0


def cmd_road(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    if args.plot is not None:
        _check_output(args.plot, "--plot")
    scen = scenario.load(args.scenario)
    profile = iri.resample(roads.as_profile(scen.road))
    result = _roughness(profile, scen.source, 100.0)
    elevation = profile.elevation_m - np.mean(profile.elevation_m)
    info = {
        "scenario": scen.name,
        "source": getattr(scen.road, "source", "")
        or f"sine, wavelength {scen.road.wavelength_m:g} m",
        "length_m": profile.length_m,
        "spacing_m": profile.spacing_m,
        "samples": len(profile.distance_m),
        "rms_elevation_m": float(np.sqrt(np.mean(elevation**2))),
        "speed_mps": scen.speed_mps,
        "duration_s": (scen.nstep - 1) * scen.simulation.timestep_s,
        **_iri_payload(result),
    }
    if args.plot is not None:
        report.road_figure(profile, result, scen.name, args.plot)
    if args.json:
        json.dump(info, out)
        out.write("\n")
        return 0
    out.write(f"scenario   {scen.name}  ({scen.source})\n")
    out.write(f"road       {info['source']}\n")
    out.write(
        f"length     {info['length_m']:.2f} m, {info['samples']} samples at "
        f"{info['spacing_m']:.4g} m\n"
    )
    out.write(f"rms elev.  {1000 * info['rms_elevation_m']:.2f} mm\n")
    out.write(f"IRI        {result.iri_m_per_km:.3f} m/km ({result.iri_in_per_mi:.1f} in/mi)\n")
    out.write(f"run        {info['duration_s']:.3f} s at {scen.speed_mps:g} m/s\n")
    if args.plot is not None:
        out.write(f"figure     {args.plot}\n")
    return 0


def cmd_simulate(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    scen = scenario.load(args.scenario)
    design = scenario.parse_design(scen, args.design)
    with Evaluator(scen, threads=args.threads) as evaluator:
        result = evaluator.evaluate([design])
    metrics = result.row(0)
    if args.json:
        payload = {"design": design, "metrics": console.json_numbers(metrics)}
        if result.failure[0]:
            payload["failure"] = result.failure[0]
        json.dump(payload, out, allow_nan=False)
        out.write("\n")
        return 0
    _scenario_header(out, scen)
    console.design_table(out, design)
    if result.failure[0]:
        out.write(f"FAILED: {result.failure[0]}\n")
    console.metrics_table(out, metrics)
    return 0


def _scenario_header(out: IO[str], scen: scenario.Scenario) -> None:
    out.write(f"scenario  {scen.name}  ({scen.source})\n")
    out.write(
        f"road      {(scen.nstep - 1) * scen.simulation.timestep_s:.3f} s at "
        f"{scen.speed_mps:g} m/s, dt {scen.simulation.timestep_s:g} s, "
        f"{scen.simulation.integrator}"
        + (f", tyre envelope {scen.road_envelope_m:g} m" if scen.road_envelope_m else "")
        + "\n"
    )


def _ga_settings(args: argparse.Namespace, scen: scenario.Scenario) -> tuple[GAParams, int]:
    """The scenario's GA settings with the command-line overrides."""
    spec = scen.ga
    overrides = {
        k: v
        for k, v in (("population", args.population), ("generations", args.generations))
        if v is not None
    }
    if "population" in overrides and spec.params.elite >= overrides["population"]:
        raise InputError(f"must exceed ga.elite ({spec.params.elite})", file="--population")
    if not scen.genes:
        raise InputError(
            "no free gene to optimise (every gene is pinned)", file=scen.source, key="design"
        )
    seed = spec.seed if args.seed is None else args.seed
    return dataclasses.replace(spec.params, **overrides), seed


def _resume_settings(
    args: argparse.Namespace,
) -> tuple[scenario.Scenario, GAParams, StopRules, int, logreader.RunRecord]:
    """Scenario, GA settings and seed of the run a log records, for ``--resume``."""
    source = str(args.resume)
    if args.scenario or args.population or args.generations or args.seed is not None:
        raise InputError(
            "takes no scenario, --seed, --population or --generations: the log holds them",
            file="--resume",
        )
    record = logreader.read_log(args.resume)
    try:
        settings = json.loads(record.metadata["settings"])
        if "nsga2" in settings:
            raise InputError(
                "only GA runs resume; an NSGA-II run is rerun (same seed, same front)",
                file=source,
            )
        params = GAParams(**settings["ga"])
        stop = StopRules(**settings["stop"])
        seed = int(record.metadata["seed"])
        scen_path = Path(record.metadata["scenario_file"])
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"the log's settings are unreadable ({exc})", file=source) from None
    scen = scenario.load(scen_path)
    if scen.name != record.scenario_name:
        raise InputError(f"{scen_path} is no longer the scenario the log ran", file=source)
    return scen, params, stop, seed, record


def cmd_optimize(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    record = None
    if args.resume is not None:
        scen, params, stop, seed, record = _resume_settings(args)
    else:
        scen = scenario.load(args.scenario or scenario.default_scenario_path())
        if scen.algorithm == "nsga2":
            return _optimize_pareto(args, scen, out, err)
        params, seed = _ga_settings(args, scen)
        stop = scen.ga.stop
    log_path = _log_path(args, scen, seed)
    progress = None if args.quiet else console.Progress(err, params.generations)
    with _supervised(progress, log_path, err) as run:
        study = run_study(
            scen,
            params,
            seed,
            stop=stop,
            threads=args.threads,
            log_path=log_path,
            argv=["suspga", *(args.argv or [])],
            on_generation=[progress] if progress else [],
            extra_rules=[run.stop],
            resume_from=record,
            executor=args.executor,
        )
    if run.interrupted:
        return 130
    result = study.result
    status = _stop_status(result.stop_reason, result.history[-1].generation, log_path, err)
    if args.json:
        payload = {
            "best": study.design,
            "objective": result.objective,
            "metrics": console.json_numbers(study.metrics),
            "generations": result.history[-1].generation,
            "evaluations": result.evaluations,
            "simulations": result.simulations,
            "wall_s": result.wall_s,
            "stop_reason": result.stop_reason,
            "seed": seed,
            "mode": params.mode,
            "log": None if log_path is None else str(log_path),
        }
        json.dump(payload, out, allow_nan=False)
        out.write("\n")
        return status
    _scenario_header(out, scen)
    out.write(
        f"GA        mode {params.mode}, population {params.population}, seed {seed}: "
        f"stopped ({result.stop_reason}) after {result.history[-1].generation} generations, "
        f"{result.evaluations} evaluations, {result.simulations} simulations, "
        f"{result.wall_s:.1f} s\n"
    )
    if log_path is not None:
        out.write(f"log       {log_path}\n")
    out.write("\nbest design\n")
    console.design_table(out, study.design)
    if study.failure:
        out.write(f"FAILED: {study.failure}\n")
    console.metrics_table(out, study.metrics)
    return status


def _log_path(args: argparse.Namespace, scen: scenario.Scenario, seed: int) -> Path | None:
    """The log file this run writes (checked writable and new), or None for --no-log."""
    if args.no_log:
        return None
    default = (
        args.resume.with_name(args.resume.stem + "-resumed.mcap")
        if args.resume is not None
        else runlog.default_log_path(scen, seed)
    )
    log_path = args.log or default
    if args.log is None:
        log_path.parent.mkdir(exist_ok=True)
    if log_path.exists():
        raise InputError(f"{log_path} exists; choose another --log", file="--log")
    runlog.check_writable(log_path)
    return log_path


def _optimize_pareto(
    args: argparse.Namespace, scen: scenario.Scenario, out: IO[str], err: IO[str]
) -> int:
    """``suspga optimize`` of an ``algorithm: nsga2`` scenario: a Pareto front."""
    if not scen.genes:
        raise InputError(
            "no free gene to optimise (every gene is pinned)", file=scen.source, key="design"
        )
    spec = dataclasses.replace(
        scen.pareto,
        **{
            k: v
            for k, v in (
                ("population", args.population),
                ("generations", args.generations),
                ("seed", args.seed),
            )
            if v is not None
        },
    )
    if spec.population < 4:
        raise InputError("NSGA-II needs a population of at least 4", file="--population")
    log_path = _log_path(args, scen, spec.seed)
    progress = None if args.quiet else console.Progress(err, spec.generations)
    with _supervised(progress, log_path, err) as run:
        study = run_pareto_study(
            scen,
            spec,
            threads=args.threads,
            log_path=log_path,
            argv=["suspga", *(args.argv or [])],
            on_generation=[lambda entry: progress(entry.stats)] if progress else [],
            stop_requested=lambda: run.stop.reason,
            executor=args.executor,
        )
    if run.interrupted:
        return 130
    result = study.result
    status = _stop_status(result.stop_reason, result.history[-1].stats.generation, log_path, err)
    generations = result.history[-1].stats.generation
    if args.json:
        payload = {
            "front": study.front,
            "hypervolume": result.hypervolume,
            "reference": [float(v) for v in result.reference],
            "generations": generations,
            "evaluations": result.evaluations,
            "simulations": result.simulations,
            "wall_s": result.wall_s,
            "stop_reason": result.stop_reason,
            "seed": spec.seed,
            "weighted_optimum": study.weighted,
            "log": None if log_path is None else str(log_path),
        }
        json.dump(payload, out, allow_nan=False)
        out.write("\n")
        return status
    _scenario_header(out, scen)
    out.write(
        f"NSGA-II   population {spec.population}, seed {spec.seed}: stopped "
        f"({result.stop_reason}) after {generations} generations, {result.evaluations} "
        f"evaluations, {result.simulations} simulations, {result.wall_s:.1f} s\n"
        f"front     {len(study.front)} designs, hypervolume {result.hypervolume:.6g} "
        f"(reference {', '.join(f'{v:.4g}' for v in result.reference)})\n"
    )
    if log_path is not None:
        out.write(f"log       {log_path}\n")
    console.front_table(out, study.front, study.weighted)
    return status


@dataclasses.dataclass
class _Run:
    """A supervised run: its stop request, and whether a second Ctrl-C cut it short."""

    stop: StopRequest = dataclasses.field(default_factory=StopRequest)
    interrupted: bool = False


@contextlib.contextmanager
def _supervised(progress: console.Progress | None, log_path: Path | None, err: IO[str]):
    """Runs an optimisation under graceful signals; a second Ctrl-C ends it at once
    (the log is still finished on the way out) and sets ``interrupted``."""
    run = _Run()
    try:
        with _graceful_signals(run.stop):
            yield run
    except KeyboardInterrupt:
        run.interrupted = True
        if progress:
            progress.close()
        where = f"; log finished: {log_path}" if log_path else ""
        err.write(f"suspga: interrupted{where}\n")
        return
    if progress:
        progress.close()


def _stop_status(reason: str, generation: int, log_path: Path | None, err: IO[str]) -> int:
    """Exit status of a finished run: 130/143 if a signal stopped it (said on stderr)."""
    status = {"interrupted": 130, "terminated": 143}.get(reason, 0)
    if status:
        where = f"; log finished: {log_path}" if log_path else ""
        err.write(f"suspga: {reason} after generation {generation}{where}\n")
    return status


@contextlib.contextmanager
def _graceful_signals(stop_request: StopRequest):
    """SIGINT/SIGTERM ask the run to stop after the current generation; a second
    SIGINT interrupts at once (the log is still finished on the way out)."""

    def handler(signum: int, _frame: object) -> None:
        if signum == signal.SIGINT:
            if stop_request.reason is not None:
                raise KeyboardInterrupt
            stop_request.request("interrupted")
        else:
            stop_request.request("terminated")

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def cmd_landscape(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    if args.plot is not None:
        _check_output(args.plot, "--plot")
    scen = scenario.load(args.scenario)
    if len(scen.genes) != 2:
        raise InputError(
            f"a landscape needs exactly two free genes, found {len(scen.genes)}",
            file=scen.source,
            key="design",
        )
    params, seed = _ga_settings(args, scen)
    with Evaluator(scen, threads=args.threads) as evaluator:
        space = DesignSpace.from_genes(scen.genes)
        truth_problem = CachedObjective(evaluator.evaluate, space)
        land = landscape(truth_problem, grid=args.grid)
    ga = None
    if not args.no_ga:
        progress = None if args.quiet else console.Progress(err, params.generations)
        ga = run_study(
            scen,
            params,
            seed,
            stop=scen.ga.stop,
            threads=args.threads,
            on_generation=[progress] if progress else [],
        ).result
        if progress:
            progress.close()
    if args.plot is not None:
        report.landscape_figure(
            land, f"{scen.name}: objective", args.plot, ga_point=None if ga is None else ga.best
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
            "best": space.design(ga.best),
            "objective": ga.objective,
            "gap": (ga.objective - f_star) / abs(f_star),
            "simulations": ga.simulations,
            "seed": seed,
        }
    if args.json:
        json.dump(payload, out, allow_nan=False)
        out.write("\n")
        return 0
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
        rows.append(("GA", ga.best, ga.objective))
    for label, x, f in rows:
        out.write(f"{label:<12}" + "".join(f"{v:>14,.1f}" for v in x) + f"{f:>14.6g}\n")
    if ga is not None:
        out.write(
            f"\nGA gap to the optimum: {100 * payload['ga']['gap']:.3f} % "
            f"({ga.simulations} simulations, seed {seed})\n"
        )
    if args.plot is not None:
        out.write(f"figure    {args.plot}\n")
    return 0


def _summary(record: logreader.RunRecord) -> dict:
    best = record.best
    last = record.generations[-1] if record.generations else None
    return {
        "scenario": record.scenario_name,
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


def _front_summary(record: logreader.RunRecord) -> dict:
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


def _report_figures(record: logreader.RunRecord) -> dict[str, object]:
    """File name -> figure drawer, for what the log holds (GA or NSGA-II, quarter or
    half car)."""
    figures: dict[str, object] = {}
    signals = next(iter(record.responses.values()), {})
    if record.fronts:
        figures["pareto_front.png"] = lambda p: report.pareto_figure(record, console.UNITS, p)
        figures["hypervolume.png"] = lambda p: report.hypervolume_figure(record, p)
    elif "z1" in signals or not signals:
        figures["fig5_population.png"] = lambda p: report.population_figure(record, p)
    if not record.fronts:
        figures["fig6_7_convergence.png"] = lambda p: report.convergence_figure(record, p)
    if "z1" in signals:
        figures["fig8_10_displacement.png"] = lambda p: report.response_figure(
            record, "z1", "body displacement z1 (m)", p
        )
        figures["fig9_11_acceleration.png"] = lambda p: report.response_figure(
            record, "z1_acc", "body acceleration (m/s²)", p
        )
    elif "heave" in signals:
        figures["half_car_responses.png"] = lambda p: report.half_car_response_figure(record, p)
    return figures


def cmd_report(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    record = logreader.read_log(args.log)
    if not record.generations:
        raise InputError("the log holds no complete generation", file=str(args.log))
    folder = args.out or args.log.with_name(args.log.stem + "-report")
    folder.mkdir(parents=True, exist_ok=True)
    _check_output(folder / "x.png", "--out")
    figures = _report_figures(record)
    written = []
    for name, draw in figures.items():
        draw(folder / name)
        written.append(str(folder / name))
    summary = {**_summary(record), "figures": written}
    if args.json:
        json.dump(summary, out)
        out.write("\n")
        return 0
    state = "complete" if record.complete else "cut short (read to its last complete generation)"
    out.write(f"log       {args.log} ({state})\n")
    out.write(
        f"scenario  {summary['scenario']}, seed {summary['seed']}: "
        f"{summary['generations']} generations, {summary['evaluations']} evaluations, "
        f"{summary['simulations']} simulations\n"
    )
    if "front" in summary:
        out.write(f"hypervolume {summary['hypervolume']:.6g}\n")
        console.front_table(out, summary["front"], summary["weighted_optimum"])
    else:
        out.write("\nbest design\n")
        console.design_table(out, summary["best"])
        console.metrics_table(
            out,
            {k: (v if v is not None else float("nan")) for k, v in summary["metrics"].items()},
        )
    out.write("\nfigures\n" + "".join(f"  {w}\n" for w in written))
    return 0


def cmd_inspect(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    record = logreader.read_log(args.log)
    start, end = record.time_span_ns
    info = {
        "log": str(args.log),
        "scenario": record.scenario_name,
        "complete": record.complete,
        "topics": {
            t: {"messages": n, "schema": record.schemas.get(t, "")}
            for t, n in sorted(record.counts.items())
        },
        "attachments": sorted(record.attachments),
        "time_span_s": (end - start) / 1e9,
        "metadata": record.metadata,
        **{k: v for k, v in _summary(record).items() if k != "scenario"},
    }
    if args.json:
        json.dump(info, out)
        out.write("\n")
        return 0
    out.write(f"log        {args.log} ({'complete' if record.complete else 'cut short'})\n")
    out.write(f"scenario   {record.scenario_name}, seed {info['seed']}\n")
    out.write(f"time span  {info['time_span_s']:.3f} s\n")
    out.write(f"attached   {', '.join(info['attachments'])}\n\n")
    out.write(f"{'topic':<32} {'messages':>9}  schema\n")
    for topic, t in info["topics"].items():
        out.write(f"{topic:<32} {t['messages']:>9}  {t['schema']}\n")
    if info["best"]:
        out.write(
            f"\nbest after {info['generations']} generations: "
            + ", ".join(f"{k}={v:,.1f}" for k, v in info["best"].items())
            + f", objective {info['objective']:.6g}\n"
        )
    return 0


def cmd_layout(args: argparse.Namespace, out: IO[str], err: IO[str]) -> int:
    _check_output(args.out, "--out")
    kind, algorithm = "quarter_car", "ga"
    if args.for_log is not None:
        record = logreader.read_log(args.for_log)
        signals = next(iter(record.responses.values()), {})
        kind = "half_car" if "heave" in signals else "quarter_car"
        algorithm = "nsga2" if record.fronts else "ga"
    text = json.dumps(foxglove_layout.build_layout(kind, algorithm), indent=1) + "\n"
    tmp = args.out.with_name(f".{args.out.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, args.out)
    out.write(f"wrote {args.out}: in Foxglove, Layouts > Import from file, then open a log\n")
    return 0


def main(
    argv: Sequence[str] | None = None, *, out: IO[str] | None = None, err: IO[str] | None = None
) -> int:
    """Runs the CLI; returns the exit status (2 for bad input)."""
    out = out or sys.stdout
    err = err or sys.stderr
    try:
        args = build_parser().parse_args(argv)
        args.argv = list(sys.argv[1:] if argv is None else argv)
        return args.run(args, out, err)
    except InputError as exc:
        err.write(f"suspga: error: {exc.message}\n")
        return 2
    except KeyboardInterrupt:
        err.write("suspga: interrupted\n")
        return 130
    except BrokenPipeError:  # the reader went away (`suspga report ... | head`): stop quietly
        if out is sys.stdout:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
