"""The hostile-input corpus, grouped by input surface: scenario keys, tables, road files,
MJCF, command-line arguments, logs and the file system.

Every case is run in-process through the CLI's entry point (``suspga.cli.main``) from a
folder of its own, and must end with exit status 2, one line on stderr naming the file
(or flag) and the key at fault, no traceback, and nothing written anywhere: the case's
folder, the repository's ``logs/`` and the working folder are as they were. A
property-based test then mutates the shipped scenarios at random and holds
``suspga.load`` to the same contract.
"""

from __future__ import annotations

import copy
import errno
import io
import math
import os
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import suspga
from suspga.cli import main
from tests.conftest import DATA, POTHOLE, ROOT, SINE, sine_mapping

SHORT = {**copy.deepcopy(SINE), "road": {**SINE["road"], "length": 24.4}}
NONLINEAR = copy.deepcopy(POTHOLE)


def _snapshot(*folders: Path) -> dict[Path, tuple[int, int]]:
    """Every file under the folders, with its size and modification time."""
    files = {}
    for folder in folders:
        if folder.exists():
            for p in folder.rglob("*"):
                if p.is_file() or p.is_symlink():
                    st_ = p.lstat()
                    files[p] = (st_.st_size, st_.st_mtime_ns)
    return files


def refused(argv: list[str], folder: Path, monkeypatch, *, names: tuple[str, ...] = ()) -> str:
    """Runs ``suspga argv`` in ``folder`` and checks the contract; returns the line."""
    monkeypatch.chdir(folder)
    before = _snapshot(folder, ROOT / "logs")
    out, err = io.StringIO(), io.StringIO()
    status = main(argv, out=out, err=err)
    line = err.getvalue()
    assert status == 2, (argv, line, out.getvalue()[:300])
    assert out.getvalue() == ""
    assert line.startswith("suspga: error: ") and line.count("\n") == 1, line
    assert "Traceback" not in line and "\x1b" not in line
    for name in names:
        assert name in line, (name, line)
    assert _snapshot(folder, ROOT / "logs") == before, line
    return line


# --- scenario keys --------------------------------------------------------------------
# every value a number key must refuse; each (path, value) pair is a case
NOT_NUMBERS = {
    "text": "fast",
    "list": ["fast", "slow"],
    "mapping": {"a": 1.0},
    "bool": True,
    "null": None,
    "nan": math.nan,
    "inf": math.inf,
    "-inf": -math.inf,
}


def _leaves(data: object, path: tuple = ()) -> list[tuple]:
    """Paths to every number in a scenario mapping (list items by index)."""
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in _leaves(v, (*path, k))]
    if isinstance(data, list):
        return [p for i, v in enumerate(data) for p in _leaves(v, (*path, i))]
    if isinstance(data, int | float) and not isinstance(data, bool):
        return [path]
    return []


def _set(data: dict, path: tuple, value: object) -> dict:
    data = copy.deepcopy(data)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


def _dotted(path: tuple) -> str:
    text = ""
    for key in path:
        text += f"[{key}]" if isinstance(key, int) else (f".{key}" if text else key)
    return text


def _key_cases() -> list[tuple[str, dict, str]]:
    cases = []
    for base_name, base in (("sine", SHORT), ("nonlinear", NONLINEAR)):
        for path in _leaves(base):
            key = _dotted(path)
            # a list's item is named by the list's key
            named = key.split("[")[0] if path and isinstance(path[-1], int) else key
            for label, value in NOT_NUMBERS.items():
                cases.append((f"{base_name}:{key}={label}", _set(base, path, value), named))
    return cases


KEY_CASES = _key_cases()


@pytest.mark.parametrize("case", KEY_CASES, ids=[c[0] for c in KEY_CASES])
def test_a_scenario_key_of_the_wrong_type(case, tmp_path, monkeypatch):
    _, data, key = case
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(data))
    refused(["simulate", str(path)], tmp_path, monkeypatch, names=(str(path), key))


def _changed(base: dict, changes: dict[str, object]) -> Callable[[Path], dict]:
    """A builder of ``base`` with dotted keys changed (a callable value gets the folder)."""

    def build(folder: Path) -> dict:
        data = copy.deepcopy(base)
        for dotted, value in changes.items():
            *parents, last = dotted.split(".")
            node = data
            for p in parents:
                node = node.setdefault(p, {})
            node[last] = value(folder) if callable(value) else value
        return data

    return build


def _scenario(**changes: object) -> Callable[[Path], dict]:
    """The short sine scenario with dotted keys changed."""
    return _changed(SHORT, changes)


def _nonlinear(**changes: object) -> Callable[[Path], dict]:
    """The nonlinear quarter car with dotted keys changed."""
    return _changed(NONLINEAR, changes)


# name: (scenario builder, words the line must hold)
SCENARIO_CASES = {
    "name with a path": (_scenario(name="../../x"), ("name",)),
    "name with a newline and an escape": (_scenario(name="a\nb\x1b[31m"), ("name",)),
    "name of 300 characters": (_scenario(name="n" * 300), ("name",)),
    "name empty": (_scenario(name=""), ("name",)),
    "name a number": (_scenario(name=5), ("name",)),
    "model with a NUL byte": (_scenario(**{"vehicle.model": "quarter\0car"}), ("vehicle.model",)),
    "knee absurd": (_nonlinear(**{"vehicle.damper.knee": 1e6}), ("vehicle.damper.knee",)),
    "bump slope absurd": (
        _nonlinear(**{"vehicle.damper.bump_low": 1e30}),
        ("vehicle.damper.bump_low",),
    ),
    "stop clearance absurd": (
        _nonlinear(**{"vehicle.bump_stop.clearance": 1e9}),
        ("vehicle.bump_stop.clearance",),
    ),
    "stop stiffness absurd": (
        _nonlinear(**{"vehicle.bump_stop.stiffness": 1e300}),
        ("vehicle.bump_stop.stiffness",),
    ),
    "motion ratio absurd": (
        _nonlinear(**{"vehicle.damper.motion_ratio": 1e9}),
        ("vehicle.damper.motion_ratio",),
    ),
    "progressive spring absurd": (
        _scenario(**{"vehicle.spring": {"kind": "progressive", "k2": 1e300}}),
        ("vehicle.spring.k2",),
    ),
    "weight absurd": (
        _scenario(objective={"kind": "weighted", "weights": {"rms_body_accel": -1e300}}),
        ("objective.weights.rms_body_accel",),
    ),
    "alpha absurd": (
        _scenario(**{"objective.alpha": [1e300, 1, 1, 1, 1]}),
        ("objective.alpha",),
    ),
    "iso pair too large": (
        _scenario(
            road={
                "kind": "iso8608",
                "class": "C",
                "length": 1e6,
                "spacing": 0.05,
                "tracks": {"width": 1.5},
            },
        ),
        ("road",),
    ),
    "iso road too long for memory": (
        _scenario(road={"kind": "iso8608", "class": "C", "length": 1e7, "spacing": 0.5}),
        ("road",),
    ),
    "two-track paths of other lengths": (
        _scenario(
            road={
                "kind": "two_track",
                "left": {"kind": "sine", "wavelength": 5, "amplitude": 0.01, "length": 250},
                "right": {"kind": "sine", "wavelength": 5, "amplitude": 0.01, "length": 30},
            }
        ),
        ("road",),
    ),
    "nsga2 reference negative": (
        _scenario(
            algorithm="nsga2",
            objectives=["rms_body_accel", "max_abs_susp_travel"],
            nsga2={"reference": [-1.0, 0.1]},
        ),
        ("nsga2.reference",),
    ),
    "unknown vehicle key near a known one": (
        _scenario(**{"vehicle.sprung_mas": 1500.0}),
        ("vehicle.sprung_mas", "did you mean 'sprung_mass'"),
    ),
    "unknown top key": (_scenario(speeed=20.0), ("speeed", "did you mean 'speed'")),
    "unknown design gene": (
        _scenario(design={"kz": [1, 2], "cs": [1000, 2000]}),
        ("design.kz",),
    ),
}


@pytest.mark.parametrize("name", sorted(SCENARIO_CASES))
def test_a_hostile_scenario(name, tmp_path, monkeypatch):
    build, words = SCENARIO_CASES[name]
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(build(tmp_path)))
    refused(["optimize", str(path), "--quiet"], tmp_path, monkeypatch, names=(str(path), *words))


# --- scenario files: YAML itself, and keys checked with a message of their own ----------
def scenario_text(**overrides) -> str:
    return yaml.safe_dump(sine_mapping(**overrides))


def nested(depth: int) -> str:
    return "name: x\nspeed: " + "[" * depth + "]" * depth + "\n"


BOMB = (
    "\n".join(
        [f"l0: &l0 [{', '.join(['x'] * 9)}]"]
        + [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, 15)]
    )
    + "\n"
)

# name: (scenario file content or a builder taking the folder, words in the message)
FILE_CASES = {
    "yaml unclosed bracket": ("name: x\nroad: {kind: sine\n", "YAML"),
    "yaml bad indentation": ("name: x\n road: 1\n  speed: 2\n", "YAML"),
    "yaml tab indentation": ("name: x\nroad:\n\tkind: sine\n", "YAML"),
    "yaml duplicate key": (scenario_text() + "speed: 30\n", "duplicate key 'speed'"),
    "yaml alias bomb": (BOMB, "aliases"),
    "yaml python object tag": ("name: !!python/object/apply:os.system ['true']\n", "YAML"),
    "yaml python name tag": ("name: !!python/name:os.system\n", "YAML"),
    "yaml deep nesting": (nested(5000), "nested too deeply"),
    "yaml binary garbage": (bytes(range(256)) * 8, "UTF-8"),
    "yaml empty file": ("", "must be a mapping"),
    "yaml top-level list": ("- a\n- b\n", "must be a mapping"),
    "yaml scalar": ("42\n", "must be a mapping"),
    "speed is text": (scenario_text(speed="fast"), "speed: must be a number"),
    "speed is NaN": (scenario_text().replace("speed: 24.4", "speed: .nan"), "finite"),
    "speed is infinite": (scenario_text().replace("speed: 24.4", "speed: .inf"), "finite"),
    "speed beyond vehicles": (scenario_text(speed=3e8), "beyond any road vehicle"),
    "mass gigantic": (scenario_text(vehicle__sprung_mass=1e300), "beyond any vehicle"),
    "bound gigantic": (scenario_text(design={"ks": [1, 1e30], "cs": [1, 2]}), "beyond any vehicle"),
    "population huge": (scenario_text(ga={"population": 10**9}), "ga.population"),
    "generations huge": (scenario_text(ga={"generations": 10**12}), "ga.generations"),
    "population fractional": (scenario_text(ga={"population": 12.5}), "whole number"),
    "elite not below population": (scenario_text(ga={"population": 4, "elite": 4}), "ga.elite"),
    "q above one": (scenario_text(ga={"q": 2.0}), "probability"),
    "unknown ga key": (scenario_text(ga={"pop": 3}), "ga.pop"),
    "run too long": (scenario_text(road__length=1e9), "exceed the limit"),
    "timestep tiny": (scenario_text(simulation={"timestep": 1e-9}), "exceed the limit"),
    "iso road gigantic": (
        scenario_text(road={"kind": "iso8608", "class": "C", "length": 1e12}),
        "exceed",
    ),
    "road path escapes to a system file": (
        scenario_text(road={"kind": "file", "path": "../" * 30 + "etc/passwd"}),
        "passwd",
    ),
    "road path is a device": (
        scenario_text(road={"kind": "file", "path": "/dev/zero"}),
        "not a regular file",
    ),
    "road path is empty": (scenario_text(road={"kind": "file", "path": ""}), "road.path"),
    "road path loops": (
        lambda d: (
            os.symlink(d / "loop", d / "loop"),
            scenario_text(road={"kind": "file", "path": "loop"}),
        )[1],
        "loop",
    ),
    "model path is not xml": (
        lambda d: (
            (d / "car.xml").write_text("<mujoco><worldbody>"),
            scenario_text(vehicle__model="car.xml"),
        )[1],
        "MJCF car.xml",
    ),
    "model lacks the tyre": (
        lambda d: (
            (d / "car.xml").write_text(
                "<mujoco><worldbody><body name='sprung'><joint name='suspension' type='slide'/>"
                "<geom size='0.1'/></body></worldbody></mujoco>"
            ),
            scenario_text(vehicle__model="car.xml"),
        )[1],
        "lacks the named element",
    ),
    "model path is a folder": (scenario_text(vehicle__model="/tmp/"), "vehicle.model"),
    "scenario is a device": (None, "not a regular file"),
    "weights name unknown metric": (
        scenario_text(objective={"kind": "weighted", "weights": {"comfort": 1}}),
        "objective.weights.comfort",
    ),
    "bounds are text": (scenario_text(design={"ks": ["soft", "hard"], "cs": [1, 2]}), "design.ks"),
}


def _write(folder: Path, name: str) -> Path:
    content, _ = FILE_CASES[name]
    if name == "scenario is a device":
        return Path("/dev/null")
    if callable(content):
        content = content(folder)
    path = folder / "hostile.yaml"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


@pytest.mark.parametrize("name", sorted(FILE_CASES))
def test_a_hostile_scenario_file(name, tmp_path, monkeypatch):
    path = _write(tmp_path, name)
    line = refused(["optimize", str(path), "--quiet"], tmp_path, monkeypatch)
    assert FILE_CASES[name][1] in line, line


MORE_ARGUMENTS = {
    "threads negative": (["--threads", "-2"], "at least 1"),
    "population text": (["--population", "many"], "integer"),
    "generations zero": (["--generations", "0"], "at least 1"),
    "seed text": (["--seed", "x"], "integer"),
    "unknown flag": (["--turbo"], "unrecognized"),
}


@pytest.mark.parametrize("name", sorted(MORE_ARGUMENTS))
def test_more_hostile_arguments(name, tmp_path, monkeypatch):
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    flags, words = MORE_ARGUMENTS[name]
    line = refused(["optimize", str(path), "--quiet", *flags], tmp_path, monkeypatch)
    assert words in line, line


# --- tables ---------------------------------------------------------------------------
def _table(text: str | bytes, key: str = "vehicle.damper", kind: str = "table"):
    """A scenario whose damper (or a stop's) table is the given file."""

    def build(folder: Path) -> dict:
        table = folder / "table.csv"
        if isinstance(text, bytes):
            table.write_bytes(text)
        else:
            table.write_text(text)
        data = copy.deepcopy(NONLINEAR)
        if key == "vehicle.damper":
            data["vehicle"]["damper"] = {"kind": kind, "path": "table.csv"}
        elif key == "vehicle.spring":
            data["vehicle"]["spring"] = {"kind": "table", "path": "table.csv"}
        else:
            data["vehicle"]["bump_stop"] = {"clearance": 0.04, "table": "table.csv"}
        return data

    return build


def _table_path(path: str, key: str = "vehicle.damper"):
    def build(folder: Path) -> dict:
        data = copy.deepcopy(NONLINEAR)
        if key == "vehicle.damper":
            data["vehicle"]["damper"] = {"kind": "table", "path": path}
        else:
            data["vehicle"]["bump_stop"] = {"clearance": 0.04, "table": path}
        return data

    return build


def _loop(folder: Path) -> dict:
    os.symlink(folder / "loop.csv", folder / "loop.csv")
    return _table_path("loop.csv")(folder)


DAMPER = "-1,-3000\n-0.1,-800\n0,0\n0.1,1500\n1,5000\n"
TABLE_CASES = {
    "stop force beyond any vehicle": (
        _table("0,0\n0.001,1e308\n", "vehicle.bump_stop"),
        "vehicle.bump_stop.table",
    ),
    "stop table of one row": (_table("0,0\n", "vehicle.bump_stop"), "vehicle.bump_stop.table"),
    "stop force falls": (
        _table("0,0\n0.01,500\n0.02,100\n", "vehicle.bump_stop"),
        "vehicle.bump_stop.table",
    ),
    "damper table of one row after a BOM": (_table("\ufeff0.1,1\n"), "vehicle.damper.path"),
    "damper velocity beyond any vehicle": (
        _table("-1e6,-3000\n0,0\n1,5000\n"),
        "vehicle.damper.path",
    ),
    "damper force beyond any vehicle": (_table("-1,-1e300\n0,0\n1,5000\n"), "vehicle.damper.path"),
    "damper pushes along its motion": (_table("-1,3000\n0,0\n1,5000\n"), "vehicle.damper.path"),
    "damper without compression": (_table("0,0\n1,5000\n2,8000\n"), "vehicle.damper.path"),
    "damper not at rest at zero": (_table("-1,-3000\n0,10\n1,5000\n"), "vehicle.damper.path"),
    "damper rows unsorted": (_table("1,5000\n0,0\n-1,-3000\n"), "vehicle.damper.path"),
    "damper row repeated": (_table("-1,-3000\n0,0\n0,0\n1,5000\n"), "vehicle.damper.path"),
    "damper three columns": (_table("-1,-3000,1\n0,0,1\n1,5000,1\n"), "vehicle.damper.path"),
    "damper text in a row": (_table("-1,-3000\n0,zero\n1,5000\n"), "vehicle.damper.path"),
    "damper nan": (_table("-1,-3000\n0,nan\n1,5000\n"), "vehicle.damper.path"),
    "damper binary": (_table(bytes(range(256)) * 4), "vehicle.damper.path"),
    "damper latin-1": (
        _table("# caf\xe9\n".encode("latin-1") + DAMPER.encode()),
        "vehicle.damper.path",
    ),
    "damper empty": (_table(""), "vehicle.damper.path"),
    "damper too large": (_table("0,0\n" * 400_000), "vehicle.damper.path"),
    "damper path missing": (_table_path("nothing.csv"), "vehicle.damper.path"),
    "damper path with a NUL byte": (_table_path("tab\0le.csv"), "vehicle.damper.path"),
    "damper path a symlink loop": (_loop, "vehicle.damper.path"),
    "damper path a folder": (_table_path("."), "vehicle.damper.path"),
    "damper path a device": (_table_path("/dev/zero"), "vehicle.damper.path"),
    "stop table path with a NUL byte": (
        _table_path("st\0op.csv", "vehicle.bump_stop"),
        "vehicle.bump_stop.table",
    ),
    "spring table that does not rise": (
        _table("0,0\n0.01,100\n0.02,100\n", "vehicle.spring"),
        "vehicle.spring.path",
    ),
}


@pytest.mark.parametrize("name", sorted(TABLE_CASES))
def test_a_hostile_table(name, tmp_path, monkeypatch):
    build, key = TABLE_CASES[name]
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(build(tmp_path)))
    refused(["simulate", str(path)], tmp_path, monkeypatch, names=(str(path), key))


def test_a_bom_on_a_headerless_table_keeps_its_first_row(tmp_path):
    """A UTF-8 BOM is read as the encoding's mark, not as part of the first row."""
    for name, text in (("plain.csv", DAMPER), ("bom.csv", "\ufeff" + DAMPER)):
        (tmp_path / name).write_text(text, encoding="utf-8")
    scenarios = []
    for name in ("plain.csv", "bom.csv"):
        data = copy.deepcopy(NONLINEAR)
        data["vehicle"]["damper"] = {"kind": "table", "path": name}
        scenarios.append(suspga.load(data, base_dir=tmp_path))
    tables = [dict(s.components)[""].table for s in scenarios]
    assert tables[0] == tables[1] and len(tables[0][0]) == 5
    [a], [b] = (suspga.simulate(s, [{}]) for s in scenarios)
    assert a.metrics == b.metrics


# --- road files -----------------------------------------------------------------------
def _road_file(text: str | bytes, **keys: object):
    def build(folder: Path) -> dict:
        road = folder / "road.txt"
        if isinstance(text, bytes):
            road.write_bytes(text)
        else:
            road.write_text(text)
        return {**copy.deepcopy(SHORT), "road": {"kind": "file", "path": "road.txt", **keys}}

    return build


ROAD_CASES = {
    "one row": _road_file("0 0\n"),
    "distance falls": _road_file("0 0\n1 0.01\n0.5 0\n2 0\n"),
    "distance repeated": _road_file("0 0\n1 0.01\n1 0\n2 0\n"),
    "nan elevation": _road_file("0 0\n1 nan\n2 0\n"),
    "inf distance": _road_file("0 0\ninf 0\n"),
    "text": _road_file("a b\nc d\n"),
    "three columns for one path": _road_file("0 0 0\n1 0 0\n", right_channel=5),
    "binary": _road_file(bytes(range(256)) * 8),
    "empty": _road_file(""),
    "elevation beyond any road": _road_file("0 0\n1 1e300\n2 0\n"),
    "units unknown": _road_file("0 0\n1 0\n2 0\n", units="furlong"),
    "channel zero": _road_file("0 0\n1 0\n2 0\n", channel=0),
    "path with a NUL byte": lambda folder: {
        **copy.deepcopy(SHORT),
        "road": {"kind": "file", "path": "ro\0ad.txt"},
    },
    "format unknown": _road_file("0 0\n1 0\n2 0\n", format="excel"),
    "too short for the speed": _road_file("0 0\n0.001 0\n0.002 0\n"),
}


@pytest.mark.parametrize("name", sorted(ROAD_CASES))
def test_a_hostile_road_file(name, tmp_path, monkeypatch):
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(ROAD_CASES[name](tmp_path)))
    refused(["simulate", str(path)], tmp_path, monkeypatch, names=(str(path), "road"))


IRI_CASES = {
    "one row": "0 0\n",
    "explodes when resampled": "0 0\n1e-9 1\n1000 0\n",
    "nan": "0 0\n1 nan\n2 0\n",
    "text": "road\nprofile\n",
    "empty": "",
}


@pytest.mark.parametrize("name", sorted(IRI_CASES))
def test_a_hostile_profile_for_iri(name, tmp_path, monkeypatch):
    profile = tmp_path / "profile.txt"
    profile.write_text(IRI_CASES[name])
    refused(["iri", str(profile)], tmp_path, monkeypatch, names=(str(profile),))


# --- MJCF -----------------------------------------------------------------------------
def _mjcf(text: str | bytes):
    def build(folder: Path) -> dict:
        model = folder / "car.xml"
        if isinstance(text, bytes):
            model.write_bytes(text)
        else:
            model.write_text(text)
        return {**copy.deepcopy(SHORT), "vehicle": {**SHORT["vehicle"], "model": "car.xml"}}

    return build


MJCF_CASES = {
    "not xml": _mjcf("<mujoco><worldbody>"),
    "binary": _mjcf(bytes(range(256)) * 4),
    "unknown kind": _mjcf(
        '<mujoco><custom><text name="suspga_kind" data="tank"/></custom></mujoco>'
    ),
    "lacks the tyre": _mjcf(
        "<mujoco><worldbody><body name='sprung'><joint name='suspension' type='slide'/>"
        "<geom size='0.1'/></body></worldbody></mujoco>"
    ),
    "empty model": _mjcf("<mujoco/>"),
    "a missing mesh": _mjcf(
        "<mujoco><asset><mesh name='m' file='nowhere.stl'/></asset><worldbody/></mujoco>"
    ),
    "an entity bomb": _mjcf(
        '<?xml version="1.0"?><!DOCTYPE m [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;">]>'
        "<mujoco model='&b;'/>"
    ),
    "a folder": lambda folder: {
        **copy.deepcopy(SHORT),
        "vehicle": {**SHORT["vehicle"], "model": str(folder) + "/"},
    },
    "missing": lambda folder: {
        **copy.deepcopy(SHORT),
        "vehicle": {**SHORT["vehicle"], "model": "nowhere.xml"},
    },
}


@pytest.mark.parametrize("name", sorted(MJCF_CASES))
def test_a_hostile_mjcf(name, tmp_path, monkeypatch):
    path = tmp_path / "hostile.yaml"
    path.write_text(yaml.safe_dump(MJCF_CASES[name](tmp_path)))
    refused(["simulate", str(path)], tmp_path, monkeypatch, names=(str(path), "vehicle.model"))


def test_mjcf_assets_resolve_against_the_mjcf_folder(tmp_path, monkeypatch):
    """A mesh named relative to the MJCF loads from its folder, whatever the working one."""
    folder = tmp_path / "car"
    folder.mkdir()
    shipped = (ROOT / "mjcf" / "quarter_car" / "quarter_car.xml").read_text()
    (folder / "box.obj").write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
    )
    model = shipped.replace(
        "<worldbody>", "<asset><mesh name='box' file='box.obj'/></asset><worldbody>", 1
    )
    (folder / "car.xml").write_text(model)
    data = {**copy.deepcopy(SHORT), "vehicle": {**SHORT["vehicle"], "model": "car/car.xml"}}
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert suspga.load(data, base_dir=tmp_path).kind.name == "quarter_car"


# --- command-line arguments -----------------------------------------------------------
ARGUMENT_CASES = {
    "executor without a port": (["--executor", "dask://"], "--executor"),
    "executor with a bad port": (["--executor", "dask://no such host:xx"], "--executor"),
    "executor port out of range": (["--executor", "dask://127.0.0.1:99999"], "--executor"),
    "executor unknown": (["--executor", "ray://x"], "--executor"),
    "executor local cluster of none": (["--executor", "dask-local:0"], "--executor"),
    "batch beyond the limit": (["--batch", "100001"], "--batch"),
    "batch zero": (["--batch", "0"], "--batch"),
    "population beyond the limit": (["--population", "100001"], "--population"),
    "population one": (["--population", "1"], "--population"),
    "generations beyond the limit": (["--generations", "100001"], "--generations"),
    "log and no log": (["--log", "x.mcap", "--no-log"], "--log"),
    "seed negative": (["--seed", "-1"], "--seed"),
    "seed beyond 63 bits": (["--seed", str(2**64)], "--seed"),
    "threads zero": (["--threads", "0"], "--threads"),
    "threads absurd": (["--threads", "1000000000"], "--threads"),
    "resume with a scenario": (["--resume", "x.mcap"], "--resume"),
    "log in a missing folder": (["--log", "/nonexistent/x.mcap"], "--log"),
    "log is a folder": (["--log", "/tmp"], "--log"),
    "log exists": (["--log", "ok.yaml"], "--log"),
    "log in /proc": (["--log", "/proc/x.mcap"], "--log"),
}


@pytest.mark.parametrize("name", sorted(ARGUMENT_CASES))
def test_hostile_optimize_arguments(name, tmp_path, monkeypatch):
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    flags, flag = ARGUMENT_CASES[name]
    refused(["optimize", str(path), "--quiet", *flags], tmp_path, monkeypatch, names=(flag,))


SIMULATE_CASES = {
    "design repeated": (["--design", "ks=60000", "ks=70000"], "ks"),
    "design outside its bounds": (["--design", "ks=1"], "ks"),
    "design unknown gene": (["--design", "kz=1"], "kz"),
    "design not a number": (["--design", "ks=soft"], "ks"),
    "design without a value": (["--design", "ks"], "--design"),
    "design nan": (["--design", "ks=nan"], "ks"),
}


@pytest.mark.parametrize("name", sorted(SIMULATE_CASES))
def test_hostile_simulate_arguments(name, tmp_path, monkeypatch):
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(SHORT))
    flags, word = SIMULATE_CASES[name]
    refused(["simulate", str(path), *flags], tmp_path, monkeypatch, names=("--design", word))


OTHER_COMMAND_CASES = {
    "no command": [],
    "unknown command": ["fly"],
    "simulate without a scenario": ["simulate"],
    "report without a log": ["report"],
    "iri of a missing file": ["iri", "nothing.txt"],
    "iri segment negative": ["iri", str(DATA / "sorel_profile_1.txt"), "--segment", "-1"],
    "road of a missing scenario": ["road", "nothing.yaml"],
    "landscape of a missing scenario": ["landscape", "nothing.yaml"],
    "landscape grid absurd": ["landscape", "ok.yaml", "--grid", "100000"],
    "layout into a missing folder": ["layout", "--out", "/nonexistent/l.json"],
    "scenario is a device": ["simulate", "/dev/zero"],
    "scenario is a folder": ["simulate", "."],
}


@pytest.mark.parametrize("name", sorted(OTHER_COMMAND_CASES))
def test_hostile_command_lines(name, tmp_path, monkeypatch):
    (tmp_path / "ok.yaml").write_text(yaml.safe_dump(SHORT))
    refused(OTHER_COMMAND_CASES[name], tmp_path, monkeypatch)


# --- logs -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def a_log(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("log")
    scen = folder / "run.yaml"
    scen.write_text(yaml.safe_dump({**SHORT, "ga": {"population": 4, "generations": 2}}))
    log = folder / "run.mcap"
    suspga.optimize(suspga.load(scen), log=log)
    return log


def _flipped(log: Path, folder: Path) -> Path:
    data = bytearray(log.read_bytes())
    middle = len(data) // 2
    for i in range(64):
        data[middle + i] ^= 0xFF
    out = folder / "flipped.mcap"
    out.write_bytes(bytes(data))
    return out


def _cut(log: Path, folder: Path) -> Path:
    out = folder / "cut.mcap"
    out.write_bytes(log.read_bytes()[:2000])
    return out


def _text(log: Path, folder: Path) -> Path:
    out = folder / "text.mcap"
    out.write_text("not a log\n")
    return out


def _empty(log: Path, folder: Path) -> Path:
    out = folder / "empty.mcap"
    out.write_bytes(b"")
    return out


LOG_CASES = {
    "flipped bytes, inspect": (_flipped, ["inspect"]),
    "flipped bytes, resume": (_flipped, ["optimize", "--resume"]),
    "flipped bytes, report": (_flipped, ["report"]),
    "flipped bytes, layout": (_flipped, ["layout", "--out", "l.json", "--for"]),
    "cut before a generation, resume": (_cut, ["optimize", "--resume"]),
    "cut before a generation, report": (_cut, ["report"]),
    "text, inspect": (_text, ["inspect"]),
    "empty, inspect": (_empty, ["inspect"]),
    "empty, resume": (_empty, ["optimize", "--resume"]),
}


@pytest.mark.parametrize("name", sorted(LOG_CASES))
def test_a_hostile_log(name, a_log, tmp_path, monkeypatch):
    make, command = LOG_CASES[name]
    log = make(a_log, tmp_path)
    refused([*command, str(log)], tmp_path, monkeypatch, names=(str(log),))


# --- the file system ------------------------------------------------------------------
def test_report_into_an_existing_file(a_log, tmp_path, monkeypatch):
    (tmp_path / "taken").write_text("mine\n")
    refused(["report", str(a_log), "--out", "taken"], tmp_path, monkeypatch, names=("--out",))
    assert (tmp_path / "taken").read_text() == "mine\n"


def test_a_resume_refused_writes_no_new_log(a_log, tmp_path, monkeypatch):
    cut = _cut(a_log, tmp_path)
    refused(["optimize", "--resume", str(cut)], tmp_path, monkeypatch)
    assert not (tmp_path / "cut-resumed.mcap").exists()


def test_a_scenario_edited_after_the_run_is_not_resumed(tmp_path, monkeypatch):
    data = {**copy.deepcopy(SHORT), "ga": {"population": 4, "generations": 2}}
    scen = tmp_path / "run.yaml"
    scen.write_text(yaml.safe_dump(data))
    log = tmp_path / "run.mcap"
    suspga.optimize(suspga.load(scen), log=log)
    data["road"]["amplitude"] = 0.02
    scen.write_text(yaml.safe_dump(data))
    refused(
        ["optimize", "--resume", str(log)], tmp_path, monkeypatch, names=("changed since the run",)
    )


# --- the corpus's size, and a fuzz of the shipped scenarios ---------------------------
def test_the_corpus_holds_at_least_250_cases():
    sizes = [
        len(KEY_CASES),
        len(SCENARIO_CASES),
        len(FILE_CASES),
        len(MORE_ARGUMENTS),
        len(TABLE_CASES),
        len(ROAD_CASES),
        len(IRI_CASES),
        len(MJCF_CASES),
        len(ARGUMENT_CASES),
        len(SIMULATE_CASES),
        len(OTHER_COMMAND_CASES),
        len(LOG_CASES),
    ]
    assert sum(sizes) >= 250, sizes


SHIPPED = {
    p.name: yaml.safe_load(p.read_text()) for p in sorted((ROOT / "scenarios").glob("*.yaml"))
}
HOSTILE_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.lists(st.floats(allow_nan=True), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
)


def _paths(data: object, path: tuple = ()) -> list[tuple]:
    """Every key and list item of a mapping, leaves and sections alike."""
    out = [path] if path else []
    if isinstance(data, dict):
        out += [p for k, v in data.items() for p in _paths(v, (*path, k))]
    elif isinstance(data, list):
        out += [p for i, v in enumerate(data) for p in _paths(v, (*path, i))]
    return out


@settings(
    max_examples=60,
    deadline=None,
    database=None,  # nothing written: no example database in the working folder
    derandomize=True,  # the same cases on every run (a failure reproduces)
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(data=st.data())
def test_fuzzed_shipped_scenarios_load_or_fail_in_one_line(data):
    name = data.draw(st.sampled_from(sorted(SHIPPED)))
    scenario = copy.deepcopy(SHIPPED[name])
    for _ in range(data.draw(st.integers(min_value=1, max_value=3))):
        path = data.draw(st.sampled_from(_paths(scenario)))
        scenario = _set(scenario, path, data.draw(HOSTILE_VALUES))
    try:
        suspga.load(scenario, base_dir=ROOT / "scenarios")
    except suspga.InputError as exc:
        assert "\n" not in exc.message and "Traceback" not in exc.message
        assert exc.message.startswith("<memory>")


# --- a full disk and a read-only file system: real mounts in a namespace of their own --
DRIVER = r"""
import json, os, subprocess, sys, time
from pathlib import Path
from suspga.log.reader import read_log

disk, scenario, mode = Path(sys.argv[1]), sys.argv[2], sys.argv[3]
options = "size=24m" if mode == "full" else "ro,size=1m"
subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(disk)], check=True)
argv = [sys.executable, "-m", "suspga", "optimize", scenario, "--quiet"]
if mode == "full":
    argv += ["--log", str(disk / "run.mcap"), "--seed", "3"]
proc = subprocess.Popen(argv, cwd=disk, stderr=subprocess.PIPE, text=True)
if mode == "full":
    def generations() -> int:
        try:
            return len(read_log(disk / "run.mcap").generations)
        except Exception:  # the header or a chunk still being written
            return 0

    while proc.poll() is None and generations() < 3:
        time.sleep(0.01)
    filled = None
    try:
        with open(disk / "fill", "wb") as handle:
            while True:
                handle.write(b"\0" * 65536)
                handle.flush()
    except OSError as exc:
        filled = exc.errno  # ENOSPC: the disk is full
_, err = proc.communicate(timeout=300)
result = {"status": proc.returncode, "stderr": err}
if mode == "full":
    result["filled"] = filled
if mode == "full":
    (Path(sys.argv[4]) / "cut.mcap").write_bytes((disk / "run.mcap").read_bytes())
else:  # a report into the read-only folder, from a log elsewhere
    report = subprocess.run(
        [sys.executable, "-m", "suspga", "report", sys.argv[4], "--out", str(disk / "figures")],
        capture_output=True, text=True,
    )
    result["report"] = {"status": report.returncode, "stderr": report.stderr}
print(json.dumps(result))
"""


def _in_namespace(tmp_path: Path, *args: str) -> dict:
    import json
    import shutil
    import subprocess
    import sys

    if shutil.which("unshare") is None or shutil.which("mount") is None:
        pytest.fail("the file-system cases need util-linux's unshare and mount")
    disk = tmp_path / "disk"
    disk.mkdir()
    run = subprocess.run(
        ["unshare", "-rm", sys.executable, "-c", DRIVER, str(disk), *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_a_full_disk_is_one_line_and_the_log_resumes(tmp_path):
    data = {**copy.deepcopy(SHORT), "ga": {"population": 6, "generations": 12,
                                          "stall_generations": 0}}  # fmt: skip
    scen = tmp_path / "run.yaml"
    scen.write_text(yaml.safe_dump(data))
    got = _in_namespace(tmp_path, str(scen), "full", str(tmp_path))
    assert got["filled"] == errno.ENOSPC, got  # the disk really filled during the run
    assert got["status"] == 2, got
    assert got["stderr"].count("\n") == 1 and "Traceback" not in got["stderr"], got
    assert "--resume" in got["stderr"], got
    cut = tmp_path / "cut.mcap"
    assert len(suspga.read_log(cut).generations) >= 3
    whole = suspga.optimize(suspga.load(scen), seed=3)
    resumed = suspga.resume(cut)
    for key in ("best", "objective", "generations", "evaluations", "simulations"):
        assert getattr(resumed, key) == getattr(whole, key), key


def test_a_read_only_folder_is_one_line(tmp_path, a_log):
    scen = tmp_path / "run.yaml"
    scen.write_text(yaml.safe_dump(SHORT))
    got = _in_namespace(tmp_path, str(scen), "ro", str(a_log))
    assert got["status"] == 2, got
    assert got["stderr"].count("\n") == 1 and "--log" in got["stderr"], got
    report = got["report"]
    assert report["status"] == 2 and report["stderr"].count("\n") == 1, report
    assert "--out" in report["stderr"] and "Traceback" not in report["stderr"], report


def test_a_signal_stops_a_huge_generation_within_seconds(tmp_path):
    """SIGTERM in a generation of thousands of designs on a long road (minutes of work)
    ends the run within seconds, its log finished and readable."""
    import signal
    import subprocess
    import sys
    import time

    data = copy.deepcopy(SHORT)
    data["road"]["length"] = 2440.0  # 100 s of road at 24.4 m/s
    scen = tmp_path / "huge.yaml"
    scen.write_text(yaml.safe_dump(data))
    log = tmp_path / "huge.mcap"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "suspga",
            "optimize",
            str(scen),
            "--batch",
            "2000",
            "--log",
            str(log),
            "--quiet",
        ],
        cwd=tmp_path,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 60
        while not log.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(1.0)  # the first generation is under way
        sent = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    assert took < 15.0, took
    assert err.count("\n") == 1 and "terminated" in err and str(log) in err, err
    assert suspga.read_log(log).complete


def test_a_log_attaches_the_road_the_run_drove_not_the_whole_file(tmp_path):
    """A run over 1 s of a 2 km measured road attaches the 20 m it drove (and resumes)."""
    rows = 20_000
    road = tmp_path / "long.txt"
    road.write_text("".join(f"{0.1 * i:.1f} {0.001 * math.sin(i / 50):.6f}\n" for i in range(rows)))
    data = {
        **copy.deepcopy(SHORT),
        "road": {"kind": "file", "path": str(road)},
        "speed": 20.0,
        "simulation": {"timestep": 0.001, "duration": 1.0},
        "ga": {"population": 4, "generations": 1},
    }
    log = tmp_path / "run.mcap"
    suspga.optimize(suspga.load(data), log=log)
    attached = suspga.read_log(log).attachments["road.csv"].decode().splitlines()
    assert 200 <= len(attached) - 1 <= 203, len(attached)
    assert attached[-1].startswith("20.")
