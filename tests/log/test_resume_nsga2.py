"""Kill an NSGA-II run with SIGKILL early, in the middle and during its final
weighted-sum polish, resume it from its log, and compare with the uninterrupted run
bit for bit: the front, the hypervolume trace, the weighted optimum and the counts."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from suspga.log.reader import read_log
from tests.conftest import ROOT, kill_when, run_cli, wait_for_generations

GENERATIONS = 4


def _scenario(tmp_path: Path, name: str) -> Path:
    """A shipped NSGA-II study on a short road with a small population."""
    data = yaml.safe_load((ROOT / "scenarios" / name).read_text())
    data["road"]["length"] = 12.0
    data["nsga2"] = {**data["nsga2"], "population": 8, "generations": GENERATIONS}
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _fronts(path: Path) -> list[tuple]:
    """Every generation's logged front and statistics, the final front last."""
    record = read_log(path)
    per_generation = [
        (f["generation"], f["hypervolume"], f["evaluations"], f["simulations"], f["points"])
        for f in record.fronts
    ]
    final = record.final_front
    return [*per_generation, (final["points"], final["hypervolume"], final["weighted_optimum"])]


def _polishing(path: Path) -> bool:
    """The run has logged its last generation: from there to the final front only the
    weighted-sum polish runs (its designs reach the file with the final front)."""
    try:
        record = read_log(path)
    except Exception:  # a chunk being written
        return False
    return any(g["generation"] == GENERATIONS for g in record.generations)


@pytest.mark.parametrize("name", ["half_car_iso.yaml", "full_car_iso.yaml"])
def test_nsga2_kill_and_resume_gives_the_uninterrupted_run_bit_for_bit(tmp_path, name):
    scen = _scenario(tmp_path, name)
    status, stdout, stderr = run_cli(
        ["optimize", str(scen), "--log", str(tmp_path / "whole.mcap"), "--json", "--quiet"]
    )
    assert status == 0, stderr
    expected = json.loads(stdout)
    assert expected["weighted_optimum"] is not None

    points = {
        "early": lambda log, proc: wait_for_generations(log, proc, 1, poll=0.005),
        "middle": lambda log, proc: wait_for_generations(log, proc, GENERATIONS // 2 + 1),
        "polish": None,
    }
    for label, wait in points.items():
        cut = tmp_path / f"{label}.mcap"
        proc = subprocess.Popen(
            [sys.executable, "-m", "suspga", "optimize", str(scen), "--log", str(cut), "--quiet"],
            cwd=ROOT,
        )
        if wait is None:
            kill_when(proc, lambda cut=cut: _polishing(cut), poll=0.002)
        else:
            kill_when(proc, lambda cut=cut, wait=wait, proc=proc: wait(cut, proc) > 0)
        record = read_log(cut)
        assert record.final_front is None, label  # killed before the end
        status, stdout, stderr = run_cli(["optimize", "--resume", str(cut), "--json", "--quiet"])
        assert status == 0, (label, stderr)
        got = json.loads(stdout)
        for key in ("front", "hypervolume", "reference", "weighted_optimum", "generations",
                    "evaluations", "simulations", "rounds", "stop_reason", "seed"):  # fmt: skip
            assert got[key] == expected[key], (label, key)
        assert _fronts(tmp_path / f"{label}-resumed.mcap") == _fronts(tmp_path / "whole.mcap")
