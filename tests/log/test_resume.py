"""Kill a run with SIGKILL at a random generation, resume it from its log, and compare
with the uninterrupted run bit for bit."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

from suspga.log.reader import read_log
from tests.conftest import DATA, ROOT, kill_when, logged_generations


def _scenario(tmp_path: Path) -> Path:
    data = yaml.safe_load((DATA / "known_optimum.yaml").read_text())
    data["ga"] = {"generations": 30, "stall_generations": 0}
    path = tmp_path / "resume.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _suspga(*args: str, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "suspga", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        **kwargs,
    )


def _trace(path: Path) -> list[tuple]:
    return [
        (
            g["generation"],
            g["best"],
            g["mean"],
            g["std"],
            g["evaluations"],
            g["simulations"],
            g["best_genes"],
        )
        for g in read_log(path).generations
    ]


def test_kill_and_resume_gives_the_uninterrupted_run_bit_for_bit(tmp_path):
    scen = _scenario(tmp_path)
    whole = _suspga(
        "optimize",
        str(scen),
        "--seed",
        "7",
        "--log",
        str(tmp_path / "whole.mcap"),
        "--json",
        "--quiet",
    )
    assert whole.returncode == 0, whole.stderr
    expected = json.loads(whole.stdout)

    kill_at = int(np.random.default_rng().integers(2, 25))  # a random generation
    cut = tmp_path / "cut.mcap"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "suspga",
            "optimize",
            str(scen),
            "--seed",
            "7",
            "--log",
            str(cut),
            "--quiet",
        ],
        cwd=ROOT,
    )
    kill_when(proc, lambda: logged_generations(cut) >= kill_at)
    reached = len(read_log(cut).generations)
    assert reached >= kill_at

    resumed = _suspga("optimize", "--resume", str(cut), "--json", "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    got = json.loads(resumed.stdout)
    for key in (
        "best",
        "objective",
        "metrics",
        "generations",
        "evaluations",
        "simulations",
        "stop_reason",
    ):
        assert got[key] == expected[key], (key, kill_at, reached)
    assert got["log"] == str(tmp_path / "cut-resumed.mcap")
    assert _trace(tmp_path / "cut-resumed.mcap") == _trace(tmp_path / "whole.mcap")


def test_resume_refuses_a_log_without_a_generation_and_extra_flags(tmp_path):
    scen = _scenario(tmp_path)
    bad = _suspga("optimize", "--resume", str(tmp_path / "none.mcap"))
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1
    log = tmp_path / "one.mcap"
    assert (
        _suspga(
            "optimize", str(scen), "--generations", "1", "--log", str(log), "--quiet"
        ).returncode
        == 0
    )
    both = _suspga("optimize", str(scen), "--resume", str(log))
    assert both.returncode == 2 and "the log holds them" in both.stderr
