"""Every malformed scenario, road file or argument: one line naming the file, the
key and the problem; exit status 2; no traceback; nothing written."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from suspga.cli import main
from tests.conftest import ROOT, pothole_mapping, sine_mapping, write_scenario

GOOD_ROAD = "0 0\n1 0.001\n2 0.002\n3 0.0\n4 -0.001\n" + "".join(
    f"{x} 0.0\n" for x in range(5, 400)
)


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    status = main(argv, out=out, err=err)
    return status, out.getvalue(), err.getvalue()


def damper_table(tmp_path: Path, text: str) -> dict:
    (tmp_path / "dyno.csv").write_text(text)
    return pothole_mapping(damper={"kind": "table", "path": "dyno.csv"})


def file_road(tmp_path: Path, text: str, name: str = "road.txt") -> dict:
    (tmp_path / name).write_text(text)
    return sine_mapping(road={"kind": "file", "path": name})


SCENARIO_CASES = {
    # name: (mapping, words expected in the message)
    "damper table unsorted": (
        lambda p: damper_table(p, "-1,-900\n0.5,500\n0,0\n1,900\n"),
        ["vehicle.damper.path", "dyno.csv", "not sorted"],
    ),
    "damper table repeated velocity": (
        lambda p: damper_table(p, "-1,-900\n0,0\n0.5,500\n0.5,600\n"),
        ["vehicle.damper.path", "0.5 is repeated"],
    ),
    "damper table non-finite": (
        lambda p: damper_table(p, "-1,-900\n0,0\n1,nan\n"),
        ["vehicle.damper.path", "non-finite"],
    ),
    "damper table one point": (
        lambda p: damper_table(p, "velocity,force\n0,0\n"),
        ["vehicle.damper.path", "at least 2"],
    ),
    "damper table wrong sign": (
        lambda p: damper_table(p, "-1,900\n0,0\n1,900\n"),
        ["vehicle.damper.path", "pushes along the motion"],
    ),
    "damper table falling": (
        lambda p: damper_table(p, "-1,-900\n0,0\n0.5,1000\n1,900\n"),
        ["vehicle.damper.path", "falls"],
    ),
    "damper table one-sided": (
        lambda p: damper_table(p, "0,0\n0.5,500\n1,900\n"),
        ["vehicle.damper.path", "span compression"],
    ),
    "damper table missing file": (
        lambda p: pothole_mapping(damper={"kind": "table", "path": "none.csv"}),
        ["vehicle.damper.path", "no such file"],
    ),
    "stop table not from contact": (
        lambda p: (
            p.joinpath("rubber.csv").write_text("0.01,100\n0.02,900\n"),
            pothole_mapping(bump_stop={"clearance": 0.04, "table": "rubber.csv"}),
        )[1],
        ["vehicle.bump_stop.table", "rubber.csv", "must start at (0 m, 0 N)"],
    ),
    "stop table falling": (
        lambda p: (
            p.joinpath("rubber.csv").write_text("0,0\n0.01,900\n0.02,800\n"),
            pothole_mapping(bump_stop={"clearance": 0.04, "table": "rubber.csv"}),
        )[1],
        ["vehicle.bump_stop.table", "force falls"],
    ),
    "stop with table and stiffness": (
        lambda p: (
            p.joinpath("rubber.csv").write_text("0,0\n0.01,900\n"),
            pothole_mapping(bump_stop={"clearance": 0.04, "table": "rubber.csv", "stiffness": 1e5}),
        )[1],
        ["vehicle.bump_stop.table", "not both"],
    ),
    "spring table flat": (
        lambda p: (
            p.joinpath("coil.csv").write_text("0,0\n0.05,1500\n0.1,1500\n"),
            pothole_mapping(spring={"kind": "table", "path": "coil.csv"}),
        )[1],
        ["vehicle.spring.path", "coil.csv", "must rise"],
    ),
    "spring table beside a ks gene": (
        lambda p: (
            p.joinpath("coil.csv").write_text("0,0\n0.05,1500\n0.2,9000\n"),
            pothole_mapping(spring={"kind": "table", "path": "coil.csv"}),
        )[1],
        ["design.ks", "replaces the linear spring"],
    ),
    "negative stop clearance": (
        lambda p: pothole_mapping(bump_stop={"clearance": -0.01, "stiffness": 1e5}),
        ["vehicle.bump_stop.clearance", "at least 0"],
    ),
    "negative clearance bound": (
        lambda p: {
            **pothole_mapping(),
            "design": {"ks": [15000, 60000], "rebound_stop_clearance": [-0.01, 0.05]},
        },
        ["design.rebound_stop_clearance", "at least 0"],
    ),
    "linear damping with a bilinear damper": (
        lambda p: {**pothole_mapping(), "design": {"ks": [15000, 60000], "cs": [1000, 5000]}},
        ["design.cs", "replaces the linear damping"],
    ),
    "bilinear damper slope missing": (
        lambda p: pothole_mapping(
            damper={
                "kind": "bilinear",
                "bump_low": 1,
                "bump_high": 1,
                "rebound_low": 1,
                "rebound_high": 1,
            }
        ),
        ["vehicle.damper.knee", "missing"],
    ),
    "component gene without the component": (
        lambda p: sine_mapping(design={"ks": [4e4, 1.7e5], "cs": [1e4, 1.4e5], "bump_low": [1, 2]}),
        ["design.bump_low", "unknown key"],
    ),
    "events overlap": (
        lambda p: {
            **pothole_mapping(),
            "road": {
                "kind": "event",
                "length": 30.0,
                "events": [
                    {"shape": "hump", "start": 5.0, "length": 3.0, "height": 0.07},
                    {"shape": "cosine_dip", "start": 7.0, "length": 0.8, "depth": 0.05},
                ],
            },
        },
        ["road.events", "overlap"],
    ),
    "event past the road": (
        lambda p: {
            **pothole_mapping(),
            "road": {
                "kind": "event",
                "length": 10.0,
                "events": [{"shape": "hump", "start": 9.0, "length": 3.0, "height": 0.07}],
            },
        },
        ["road.events[0].start", "past the road"],
    ),
    "step without envelope": (
        lambda p: {
            **pothole_mapping(),
            "road": {
                "kind": "event",
                "length": 10.0,
                "events": [{"shape": "step", "start": 5.0, "height": 0.1}],
            },
        },
        ["road.envelope", "vertical edge"],
    ),
    "event unknown shape": (
        lambda p: {
            **pothole_mapping(),
            "road": {
                "kind": "event",
                "length": 10.0,
                "events": [{"shape": "crater", "start": 5.0, "length": 1.0}],
            },
        },
        ["road.events[0].shape", "must be one of"],
    ),
    "unknown top key": (lambda p: {**sine_mapping(), "sped": 3}, ["sped", "unknown key"]),
    "unknown nested key": (
        lambda p: sine_mapping(vehicle__spring_rate=1),
        ["vehicle.spring_rate", "unknown key"],
    ),
    "wrong type": (lambda p: sine_mapping(speed="fast"), ["speed", "must be a number"]),
    "wrong type list": (
        lambda p: sine_mapping(vehicle__sprung_mass=[1, 2]),
        ["vehicle.sprung_mass", "number"],
    ),
    "bool is not a number": (lambda p: sine_mapping(speed=True), ["speed", "number"]),
    "missing speed": (
        lambda p: {k: v for k, v in sine_mapping().items() if k != "speed"},
        ["speed", "missing"],
    ),
    "missing wavelength": (
        lambda p: sine_mapping(road={"kind": "sine", "amplitude": 0.05, "length": 100}),
        ["road.wavelength", "missing"],
    ),
    "negative tyre envelope": (
        lambda p: sine_mapping(road__envelope=-0.1),
        ["road.envelope", "at least 0"],
    ),
    "tyre envelope beyond a tyre": (
        lambda p: sine_mapping(road__envelope=25.0),
        ["road.envelope", "contact length"],
    ),
    "quadratic is not a flag": (
        lambda p: sine_mapping(ga={"quadratic": "yes"}),
        ["ga.quadratic", "true or false"],
    ),
    "one child per generation": (
        lambda p: sine_mapping(ga={"offspring": 1}),
        ["ga.offspring", "0 (generational) or a whole number"],
    ),
    "fractional children": (
        lambda p: sine_mapping(ga={"offspring": 2.5}),
        ["ga.offspring", "got 2.5"],
    ),
    "missing design": (
        lambda p: {k: v for k, v in sine_mapping().items() if k != "design"},
        ["design", "missing"],
    ),
    "zero mass": (
        lambda p: sine_mapping(vehicle__sprung_mass=0),
        ["vehicle.sprung_mass", "positive"],
    ),
    "negative stiffness": (
        lambda p: sine_mapping(vehicle__tire_stiffness=-2e5),
        ["vehicle.tire_stiffness", "positive"],
    ),
    "zero speed": (lambda p: sine_mapping(speed=0), ["speed", "positive"]),
    "zero timestep": (
        lambda p: sine_mapping(simulation={"timestep": 0}),
        ["simulation.timestep", "positive"],
    ),
    "negative bound": (
        lambda p: sine_mapping(design={"ks": [-1, 5], "cs": [1, 2]}),
        ["design.ks", "positive"],
    ),
    "inverted bounds": (
        lambda p: sine_mapping(design={"ks": [170000, 40000], "cs": [1e4, 1e5]}),
        ["design.ks", "inverted"],
    ),
    "three bounds": (
        lambda p: sine_mapping(design={"ks": [1, 2, 3], "cs": [1e4, 1e5]}),
        ["design.ks", "[min, max]"],
    ),
    "unknown gene": (
        lambda p: sine_mapping(design={"ks": [1, 2], "cs": [1, 2], "spring": [1, 2]}),
        ["design.spring", "unknown key"],
    ),
    "unknown road kind": (lambda p: sine_mapping(road={"kind": "bumpy"}), ["road.kind", "one of"]),
    "unknown integrator": (
        lambda p: sine_mapping(simulation={"integrator": "leapfrog"}),
        ["simulation.integrator"],
    ),
    "timestep too large": (
        lambda p: sine_mapping(simulation={"timestep": 0.05}),
        ["simulation.timestep", "too large to be stable"],
    ),
    "rk4 too large": (
        lambda p: sine_mapping(simulation={"timestep": 0.001, "integrator": "rk4"}),
        ["simulation.timestep", "stable"],
    ),
    "road shorter than run": (
        lambda p: sine_mapping(simulation={"duration": 60.0}),
        ["simulation.duration", "longer than the road"],
    ),
    "missing road file": (
        lambda p: sine_mapping(road={"kind": "file", "path": "nowhere.txt"}),
        ["road.path", "no road file"],
    ),
    "unreadable road file": (
        lambda p: (p.joinpath("adir").mkdir(), sine_mapping(road={"kind": "file", "path": "adir"}))[
            1
        ],
        ["adir", "not a regular file"],
    ),
    "non-numeric row": (
        lambda p: file_road(p, GOOD_ROAD + "401 abc\n"),
        ["road.txt", "line 401", "non-numeric"],
    ),
    "NaN row": (
        lambda p: file_road(p, GOOD_ROAD + "401 nan\n"),
        ["road.txt", "line 401", "non-finite"],
    ),
    "decreasing distance": (
        lambda p: file_road(p, GOOD_ROAD + "398 0.0\n"),
        ["road.txt", "line 401", "does not increase"],
    ),
    "one column": (lambda p: file_road(p, GOOD_ROAD + "401\n"), ["line 401", "two columns"]),
    "empty road file": (lambda p: file_road(p, ""), ["road.txt", "at least two samples"]),
    "binary road file": (
        lambda p: (
            p.joinpath("road.bin").write_bytes(b"\x00\x01\xff" * 50),
            sine_mapping(road={"kind": "file", "path": "road.bin"}),
        )[1],
        ["road.bin", "binary"],
    ),
    "bad alpha": (lambda p: sine_mapping(objective={"alpha": [1, 2]}), ["objective.alpha", "five"]),
    "bad limit key": (
        lambda p: sine_mapping(objective={"limits": {"jerk": 3}}),
        ["objective.limits.jerk", "unknown key"],
    ),
    "bad body freq method": (
        lambda p: sine_mapping(metrics={"body_freq": "guess"}),
        ["metrics.body_freq"],
    ),
    "missing model": (
        lambda p: sine_mapping(vehicle__model="no_such_car"),
        ["vehicle.model", "no MJCF"],
    ),
    "not a mapping": (lambda p: ["a", "list"], ["must be a mapping"]),
    "iso class and gd_n0": (
        lambda p: sine_mapping(
            road={"kind": "iso8608", "class": "C", "gd_n0": 1e-4, "length": 100}
        ),
        ["road.class", "exactly one"],
    ),
    "iso unknown class": (
        lambda p: sine_mapping(road={"kind": "iso8608", "class": "Z", "length": 100}),
        ["road.class", "one of"],
    ),
    "iso inverted band": (
        lambda p: sine_mapping(
            road={"kind": "iso8608", "class": "C", "length": 100, "band": [2, 0.1]}
        ),
        ["road.band", "inverted"],
    ),
    "iso huge road": (
        lambda p: sine_mapping(
            road={"kind": "iso8608", "class": "C", "length": 1e9, "spacing": 0.01}
        ),
        ["road.length", "exceed"],
    ),
    "iso gd in wrong units": (
        lambda p: sine_mapping(road={"kind": "iso8608", "gd_n0": 256, "length": 100}),
        ["road.gd_n0", "m^3"],
    ),
    "iso fractional seed": (
        lambda p: sine_mapping(road={"kind": "iso8608", "class": "C", "length": 100, "seed": 1.5}),
        ["road.seed", "whole"],
    ),
    "erd channel missing": (
        lambda p: (
            p.joinpath("r.erd").write_text(
                "ERDFILEV2.00\n1, 400, -1, 1, 5, 1.0, -1\nEND\n" + "0.0\n" * 400
            ),
            sine_mapping(road={"kind": "file", "path": "r.erd", "channel": 2}),
        )[1],
        ["channel 2 does not exist"],
    ),
}


@pytest.mark.parametrize("case", sorted(SCENARIO_CASES))
def test_bad_scenario(case, tmp_path):
    build, words = SCENARIO_CASES[case]
    path = write_scenario(tmp_path, build(tmp_path))
    before = sorted(tmp_path.rglob("*"))
    status, out, err = run_cli(["simulate", str(path), "--json"])
    assert status == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("suspga: error: ")
    for word in words:
        assert word in err, err
    assert "Traceback" not in err
    assert sorted(tmp_path.rglob("*")) == before  # nothing written


def test_yaml_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("name: x\nroad: {kind: sine\nspeed: 3\n")
    status, out, err = run_cli(["simulate", str(path)])
    assert status == 2 and out == ""
    assert "broken.yaml" in err and "line" in err and "YAML" in err


CLI_CASES = {
    "design outside bounds": (["--design", "ks=1"], ["--design", "ks", "outside the bounds"]),
    "design not a number": (["--design", "ks=soft"], ["ks", "not a number"]),
    "design without value": (["--design", "ks"], ["name=value"]),
    "design unknown gene": (["--design", "kz=5"], ["kz", "not a design gene"]),
    "threads zero": (["--threads", "0"], ["--threads", "at least 1"]),
    "threads text": (["--threads", "many"], ["--threads", "integer"]),
    "unknown flag": (["--fast"], ["unrecognized arguments"]),
}


@pytest.mark.parametrize("case", sorted(CLI_CASES))
def test_bad_arguments(case, tmp_path):
    extra, words = CLI_CASES[case]
    path = write_scenario(tmp_path, sine_mapping())
    status, out, err = run_cli(["simulate", str(path), *extra])
    assert status == 2 and out == ""
    assert err.count("\n") == 1
    for word in words:
        assert word in err, err


def test_bad_input_through_the_installed_command(tmp_path):
    """The real process: status 2, one line on stderr, no traceback."""
    path = write_scenario(tmp_path, sine_mapping(speed=-1))
    proc = subprocess.run(
        [sys.executable, "-m", "suspga", "simulate", str(path)],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.strip().count("\n") == 0
    assert "speed" in proc.stderr and "Traceback" not in proc.stderr


def test_yaml_tags_cannot_run_code(tmp_path):
    path = tmp_path / "evil.yaml"
    marker = tmp_path / "pwned"
    path.write_text(
        yaml.safe_dump(sine_mapping())
        + f"extra: !!python/object/apply:os.system ['touch {marker}']\n"
    )
    status, _, err = run_cli(["simulate", str(path)])
    assert status == 2 and "YAML" in err
    assert not marker.exists()
