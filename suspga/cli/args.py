"""The command line's grammar: every command, flag and argument type (argparse).

A bad argument raises :class:`~suspga.errors.InputError` (one line, exit 2), never
argparse's usage dump.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from suspga import __version__
from suspga.config.scenario import MAX_POPULATION
from suspga.errors import InputError
from suspga.roads.files import FORMATS
from suspga.roads.profile import UNITS_TO_M
from suspga.sim.executors import parse_executor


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
        type=_count,
        default=None,
        help="generation limit (default: ga.generations)",
    )
    parser.add_argument(
        "--threads", type=_threads, default=None, help="rollout threads (default: all cores)"
    )
    parser.add_argument(
        "--batch",
        type=_count,
        default=None,
        metavar="W",
        help="designs the GA proposes per round (default: ga.batch, else the executor's "
        "width: its threads or Dask worker threads); fix it for the same run anywhere",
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
        return parse_executor(text)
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
    rep.add_argument(
        "--against",
        type=Path,
        nargs="+",
        default=[],
        metavar="LOG",
        help="other run logs of the same car (passive, semi-active, active) drawn with this "
        "one on the comfort-against-travel and tyre-load trade-off figure (tradeoff.png)",
    )
    rep.add_argument("--json", action="store_true", help="print the summary as one JSON object")

    kin = commands.add_parser(
        "kinematics",
        help="a linkage corner's kinematics (K&C) sweep in MuJoCo",
        description="Camber, toe, caster, kingpin inclination, spring length and motion "
        "ratio (and, given the tyre's radius, the roll centre's height, scrub radius and "
        "trail) of a linkage corner (Chrono::Vehicle JSON or YAML hardpoints) over its "
        "wheel travel, the chassis fixed; camber gain and bump steer at design.",
    )
    kin.add_argument("file", type=Path, help="hardpoints: Chrono JSON or YAML")
    kin.add_argument(
        "--travel", type=float, nargs=2, default=(-0.08, 0.08), metavar=("MIN", "MAX"),
        help="wheel-centre travel from design, m, + up (default -0.08 0.08)",
    )  # fmt: skip
    kin.add_argument("--steps", type=int, default=17, help="travels in the sweep (default 17)")
    kin.add_argument(
        "--tyre-radius", type=float, metavar="M",
        help="the tyre's loaded radius, m, for the roll centre, scrub radius and trail "
        "(default: the file's tyre_radius)",
    )  # fmt: skip
    kin.add_argument("--json", action="store_true", help="print one JSON object")
    kin.add_argument("--plot", type=Path, metavar="PNG", help="write the curves")
    kin.add_argument(
        "--log", type=Path, metavar="MCAP",
        help="write the sweep as an MCAP log: the linkage in 3D at each travel and the "
        "curves, for Foxglove (suspga layout --for LOG) and suspga report",
    )  # fmt: skip

    hps = commands.add_parser(
        "hardpoints",
        help="move a linkage corner's hardpoints to meet kinematic targets (GA, MuJoCo)",
        description="A hardpoint study: the hardpoint coordinates named under design: are "
        "genes, each design swept in MuJoCo at its design position, the objective the "
        "targets' squared deviations (camber gain, bump steer, motion ratio, roll centre) "
        "under the windows; the GA with its defaults and stop rules.",
    )
    hps.add_argument("study", type=Path, help="the study (YAML)")
    hps.add_argument("--seed", type=int, help="the GA's seed (default: the study's)")
    hps.add_argument("--json", action="store_true", help="print one JSON object")

    ins = commands.add_parser(
        "inspect",
        help="what is in a run log",
        description="Topics, counts, time span, best design of a log.",
    )
    ins.add_argument("log", type=Path, help="MCAP run log")
    ins.add_argument("--json", action="store_true", help="print one JSON object")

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
        choices=list(UNITS_TO_M),
        default=None,
        help="units of both columns (default: m, or what an ERD file says)",
    )
    iri_cmd.add_argument(
        "--format",
        choices=list(FORMATS),
        default="auto",
        help="file format (default: detect)",
    )
    iri_cmd.add_argument("--channel", type=_positive_int, default=1, help="ERD channel (default 1)")
    iri_cmd.add_argument(
        "--json", action="store_true", help="print one JSON object and nothing else"
    )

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
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"must be in [0, 2^63), got {value}")
    return value


def _count(text: str) -> int:
    """Generations or designs per round: the limits a scenario file has too."""
    value = _positive_int(text)
    if value > MAX_POPULATION:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_POPULATION}, got {value}")
    return value


def _at_least_two(text: str) -> int:
    value = _positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"must be at least 2, got {value}")
    if value > MAX_POPULATION:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_POPULATION}")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value
