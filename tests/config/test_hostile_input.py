"""A corpus of hostile and malformed input: one line naming the problem, exit status 2,
no traceback, nothing written to logs/ (the run's working folder is the test's own)."""

from __future__ import annotations

import io
import os
from pathlib import Path

import pytest
import yaml

from suspga.cli import main
from tests.conftest import sine_mapping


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
SCENARIOS = {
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
    content, _ = SCENARIOS[name]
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


def run_in(folder: Path, argv: list[str], monkeypatch) -> tuple[int, str, str]:
    monkeypatch.chdir(folder)
    out, err = io.StringIO(), io.StringIO()
    status = main(argv, out=out, err=err)
    return status, out.getvalue(), err.getvalue()


def test_the_corpus_is_large_enough():
    assert len(SCENARIOS) + len(ARGUMENTS) >= 30


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_hostile_scenario(name, tmp_path, monkeypatch):
    path = _write(tmp_path, name)
    status, out, err = run_in(tmp_path, ["optimize", str(path)], monkeypatch)
    assert status == 2, err
    assert out == ""
    assert err.startswith("suspga: error: ") and err.count("\n") == 1, err
    assert SCENARIOS[name][1] in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "logs").exists()


ARGUMENTS = {
    "threads absurd": (["--threads", "1000000000"], "at most"),
    "threads negative": (["--threads", "-2"], "at least 1"),
    "population text": (["--population", "many"], "integer"),
    "generations zero": (["--generations", "0"], "at least 1"),
    "seed text": (["--seed", "x"], "integer"),
    "log in a missing folder": (["--log", "/nonexistent/x.mcap"], "does not exist"),
    "log in an unwritable folder": (["--log", "/proc/x.mcap"], "cannot write"),
    "log is a folder": (["--log", "/tmp"], "exists"),
    "unknown flag": (["--turbo"], "unrecognized"),
}


@pytest.mark.parametrize("name", sorted(ARGUMENTS))
def test_hostile_arguments(name, tmp_path, monkeypatch):
    path = tmp_path / "ok.yaml"
    path.write_text(scenario_text())
    flags, words = ARGUMENTS[name]
    status, out, err = run_in(tmp_path, ["optimize", str(path), *flags], monkeypatch)
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and words in err, err
    assert not (tmp_path / "logs").exists()


def test_unknown_command_and_missing_arguments(tmp_path, monkeypatch):
    for argv in (["fly"], ["simulate"], ["report"], []):
        status, out, err = run_in(tmp_path, argv, monkeypatch)
        assert status == 2 and out == "" and err.count("\n") == 1
