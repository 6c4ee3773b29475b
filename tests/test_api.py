"""The Python front door (``suspga.load``, ``edit``, ``simulate``, ``optimize``,
``resume``, ``read_log``): one test per function, and the same answers as the CLI."""

from __future__ import annotations

import dataclasses
import json
import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import suspga
from tests.conftest import DATA, ROOT, SPREAD, run_cli, sine_mapping, write_scenario

SHIPPED = sorted((ROOT / "scenarios").glob("*.yaml"))


def _absolute_paths(data: object, folder: Path) -> object:
    """The mapping with every relative ``path`` (and a linkage's ``hardpoints``) made
    absolute against ``folder``."""
    if isinstance(data, dict):
        return {
            k: (
                str(folder / v)
                if k in ("path", "hardpoints") and isinstance(v, str)
                else _absolute_paths(v, folder)
            )
            for k, v in data.items()
        }
    if isinstance(data, list):
        return [_absolute_paths(v, folder) for v in data]
    return data


def _short(path: Path, tmp_path: Path) -> Path:
    """A shipped scenario cut to 0.25 s of its road, one generation of a small population."""
    data = _absolute_paths(yaml.safe_load(path.read_text()), path.parent)
    data.setdefault("simulation", {})["duration"] = 0.25
    if data.get("algorithm") == "nsga2":
        data["nsga2"] = {**data.get("nsga2", {}), "population": 8, "generations": 1}
    else:
        data["ga"] = {**data.get("ga", {}), "population": 6, "generations": 1}
    return write_scenario(tmp_path, data, path.name)


def test_load_from_a_mapping_equals_the_yaml():
    for path in SHIPPED:
        from_file = suspga.load(path)
        from_dict = suspga.load(yaml.safe_load(path.read_text()), base_dir=path.parent)
        assert dataclasses.replace(from_dict, source=from_file.source) == from_file, path.name
    edited = suspga.edit(suspga.load(SHIPPED[0]), {"speed": 30.0})
    assert edited != suspga.load(SHIPPED[0])  # equality can fail


def test_load_checks_the_mjcf_and_names_the_key():
    with pytest.raises(suspga.InputError, match=r"<memory>: vehicle.sprung_mas: unknown key"):
        suspga.load(sine_mapping(vehicle__sprung_mas=1500.0))
    with pytest.raises(suspga.InputError, match="did you mean 'sprung_mass'"):
        suspga.load(sine_mapping(vehicle__sprung_mas=1500.0))


def test_unknown_keys_list_the_kind_at_hand_only():
    with pytest.raises(suspga.InputError) as caught:
        suspga.load(sine_mapping(vehicle__front_left_damper={"kind": "table"}))
    message = caught.value.message
    assert "allowed:" in message and "sprung_mass" in message
    assert "front_left" not in message.split("allowed:")[1]  # a full car's keys
    assert "\n" not in message


def test_edit_changes_a_field_and_checks_again():
    scen = suspga.load(sine_mapping())
    heavier = suspga.edit(scen, {"vehicle.sprung_mass": 1800.0, "ga.population": 8})
    assert heavier.vehicle["ms"] == 1800.0 and heavier.ga.params.population == 8
    assert scen.vehicle["ms"] == 1500.0  # the original is unchanged
    with pytest.raises(suspga.InputError, match="speed"):
        suspga.edit(scen, {"speed": -1.0})


def test_simulate_returns_one_result_per_design_as_the_cli(tmp_path):
    scen = suspga.load(sine_mapping())
    results = suspga.simulate(scen, SPREAD)
    assert [r.design for r in results] == SPREAD
    assert all(r.failure is None and r.objective == r.metrics["objective"] for r in results)
    path = write_scenario(tmp_path, sine_mapping())
    status, out, err = run_cli(
        ["simulate", str(path), "--design", "ks=40000", "cs=10000", "--json"]
    )
    assert status == 0, err
    assert json.loads(out)["metrics"] == results[0].metrics
    assert suspga.simulate(scen, [{"ks": 40000.0}])[0].design["cs"] == 75000.0  # midpoint
    with pytest.raises(suspga.InputError, match="designs: kz: not a design gene"):
        suspga.simulate(scen, [{"kz": 1.0}])
    with pytest.raises(suspga.InputError, match="outside the bounds"):
        suspga.simulate(scen, [{"ks": 1.0}])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_optimize_gives_the_cli_answer_for_the_shipped_scenarios(path, tmp_path):
    short = _short(path, tmp_path)
    result = suspga.optimize(suspga.load(short), seed=5)
    status, out, err = run_cli(
        ["optimize", str(short), "--seed", "5", "--json", "--no-log", "--quiet"]
    )
    assert status == 0, err
    cli = json.loads(out)
    assert result.seed == cli["seed"] == 5
    for key in ("generations", "evaluations", "simulations", "stop_reason"):
        assert getattr(result, key) == cli[key], key
    if result.algorithm == "nsga2":
        assert result.front == cli["front"] and result.hypervolume == cli["hypervolume"]
        assert result.weighted_optimum == cli["weighted_optimum"]
        assert result.best == cli["weighted_optimum"]["design"]
    else:
        assert result.best == cli["best"] and result.objective == cli["objective"]
        assert result.rounds == cli["rounds"]


def test_a_callback_stops_the_run_and_resume_finishes_it_bit_for_bit(tmp_path):
    scen = suspga.load(DATA / "known_optimum.yaml")
    scen = suspga.edit(scen, {"ga.generations": 8, "ga.stall_generations": 0})
    whole = suspga.optimize(scen, seed=2, log=tmp_path / "whole.mcap")
    seen = []
    stopped = suspga.optimize(
        scen,
        seed=2,
        log=tmp_path / "cut.mcap",
        callback=lambda stats: seen.append(stats.generation) or stats.generation < 3,
    )
    assert stopped.stop_reason == "callback" and stopped.generations == 3 and seen == [0, 1, 2, 3]
    record = suspga.read_log(tmp_path / "cut.mcap")
    assert record.complete and len(record.generations) == 4
    resumed = suspga.resume(tmp_path / "cut.mcap", log=tmp_path / "resumed.mcap")
    for key in ("best", "objective", "metrics", "generations", "evaluations", "simulations",
                "rounds", "stop_reason", "seed"):  # fmt: skip
        assert getattr(resumed, key) == getattr(whole, key), key
    assert [g.best for g in resumed.history] == [g.best for g in whole.history]
    trace = [
        [(g["generation"], g["best"], g["evaluations"], g["simulations"]) for g in r.generations]
        for r in (suspga.read_log(tmp_path / n) for n in ("resumed.mcap", "whole.mcap"))
    ]
    assert trace[0] == trace[1]


def test_resume_refuses_an_edited_scenario_and_writes_nothing(tmp_path):
    data = yaml.safe_load((DATA / "known_optimum.yaml").read_text())
    path = write_scenario(tmp_path, data)
    suspga.optimize(suspga.load(path), generations=1, log=tmp_path / "run.mcap")
    data["road"]["class"] = "D"
    write_scenario(tmp_path, data)
    with pytest.raises(suspga.InputError, match="has changed since the run"):
        suspga.resume(tmp_path / "run.mcap", log=tmp_path / "again.mcap")
    assert not (tmp_path / "again.mcap").exists()


def test_read_log_gives_the_run_back(tmp_path):
    scen = suspga.load(sine_mapping(road__length=48.8))
    result = suspga.optimize(scen, seed=1, generations=2, population=6, log=tmp_path / "r.mcap")
    record = suspga.read_log(result.log)
    assert record.complete and record.metadata["seed"] == "1"
    assert [g["generation"] for g in record.generations] == [g.generation for g in result.history]
    assert record.best["genes"] == result.best
    assert np.isclose(record.best["objective"], result.objective, rtol=0, atol=0)


def test_importing_a_scenario_reader_needs_no_optimiser_library():
    code = "import sys, suspga.config; print('pymoo' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_example_runs(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    example = runpy.run_path(str(ROOT / "examples" / "tune_quarter_car.py"))
    result = example["main"](2, tmp_path)
    assert result.generations >= 1 and result.log.is_file()
    assert "objective" in capsys.readouterr().out


def test_the_generation_limit_bounds_the_polish_too(tmp_path):
    """A short run's polish takes at most what the limit allows the GA (a pothole study
    once spent 6 simulations in the GA and 499 in the polish)."""
    scen = suspga.load(sine_mapping(road__length=48.8))
    short = suspga.optimize(scen, generations=2, population=4, seed=1)
    budget = short.history[0].simulations + 2 * 2  # the initial sample and two children a gen
    polish = short.history[-1].simulations - short.history[-2].simulations
    assert short.history[-1].polish and 0 < polish <= budget, (polish, budget)
    whole = suspga.optimize(scen, seed=1)  # a run that stalls within its limit polishes fully
    assert whole.history[-1].polish and whole.stop_reason == "stalled"
    status, out, err = run_cli(
        ["optimize", str(write_scenario(tmp_path, sine_mapping(road__length=48.8))),
         "--generations", "2", "--population", "4", "--seed", "1", "--no-log", "--quiet"]
    )  # fmt: skip
    assert status == 0 and "polish of" in out, err
