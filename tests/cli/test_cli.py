"""The simulate command end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest

from suspga import __version__, config
from suspga.cli import main
from suspga.vehicles.quarter_car import METRICS
from tests.conftest import ROOT, exact_metrics, run_cli

PAPER_SINE = ROOT / "scenarios" / "paper_sine.yaml"


run = run_cli


def test_simulate_json_prints_the_table4_quantities():
    status, out, err = run(
        ["simulate", str(PAPER_SINE), "--design", "ks=71744", "cs=48774", "--json"]
    )
    assert status == 0 and err == ""
    payload = json.loads(out)  # one object and nothing else
    assert payload["design"] == {"ks": 71744.0, "cs": 48774.0}
    assert set(payload["metrics"]) == {*METRICS, "objective"}
    # against the exact linear solution of the same scenario (REFERENCE: about 4.3 m/s^2,
    # 0.048 m from rest; the report's 3.65 / 0.049 is discussed in docs/REPRODUCTION.md)
    exact = exact_metrics(config.load(PAPER_SINE), [{"ks": 71744.0, "cs": 48774.0}])
    for name in ("max_abs_body_accel", "mean_abs_body_disp", "max_abs_susp_travel", "objective"):
        assert payload["metrics"][name] == pytest.approx(exact[name][0], rel=5e-3)
    assert payload["metrics"]["body_freq_hz"] == pytest.approx(1.10, abs=0.005)


def test_simulate_defaults_to_midpoints_and_prints_a_table():
    status, out, _ = run(["simulate", str(PAPER_SINE), "--threads", "1"])
    assert status == 0
    assert "105,000.0 N/m" in out and "75,000.0 N.s/m" in out
    for name, unit in METRICS.items():
        line = next(row for row in out.splitlines() if row.startswith(name + " "))
        assert line.split()[-1] == unit
        assert np.isfinite(float(line.split()[1]))


def test_threads_do_not_change_the_answer():
    args = ["simulate", str(PAPER_SINE), "--design", "ks=120000", "cs=80000", "--json"]
    one = json.loads(run([*args, "--threads", "1"])[1])
    two = json.loads(run([*args, "--threads", "2"])[1])
    assert one == two


def test_help_and_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"suspga {__version__}"
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    assert "simulate" in capsys.readouterr().out
