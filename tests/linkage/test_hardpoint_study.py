"""``suspga hardpoints``: hardpoint coordinates as genes. Each design's metrics are its
MuJoCo sweep's at design (checked against the geometric reference for a moved
corner), the objective the targets' squared deviations under the windows, a short GA
run improves on the file's points, and bad input is one line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from suspga.linkage import study
from suspga.reference import linkage
from tests.conftest import ROOT, run_cli

SHIPPED = ROOT / "scenarios" / "hardpoints" / "hmmwv_front_bump_steer.yaml"
AT_FILE = {"tierod_chassis.z": 0.054, "tierod_upright.z": -0.016,
           "upper_arm_front.z": 0.245, "upper_arm_back.z": 0.196}  # fmt: skip


def test_a_designs_metrics_are_its_sweep_at_design_against_the_reference():
    s = study.load(SHIPPED)
    moved = {**AT_FILE, "tierod_chassis.z": 0.07, "upper_arm_back.z": 0.21}
    got = study.Evaluator(s).evaluate([moved])
    reference = linkage.sweep(s.corner.moved(moved), -0.01, 0.01, 3, tyre_radius_m=0.47)
    m = {k: float(v[0]) for k, v in got.metrics.items()}
    assert got.failure == (None,)
    assert m["bump_steer_deg_per_m"] == pytest.approx(reference.bump_steer_deg_per_m, abs=0.2)
    assert m["camber_gain_deg_per_m"] == pytest.approx(reference.camber_gain_deg_per_m, abs=0.2)
    assert m["motion_ratio_design"] == pytest.approx(reference.motion_ratio_design, abs=1e-4)
    assert m["roll_centre_height_design_m"] == pytest.approx(
        reference.roll_centre_height_design_m, abs=5e-4
    )
    expected = ((m["bump_steer_deg_per_m"] - 0.0) / 0.5) ** 2 + (
        (m["camber_gain_deg_per_m"] + 15.0) / 0.5
    ) ** 2
    assert m["objective"] == pytest.approx(expected, rel=1e-12)  # both windows met here


def short(tmp_path: Path, **changes) -> Path:
    data = yaml.safe_load(SHIPPED.read_text())
    data["hardpoints"] = str(SHIPPED.parent / data["hardpoints"])
    data["ga"] = {"seed": 1, "population": 4, "generations": 3}
    data.update(changes)
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_a_short_run_improves_on_the_files_points(tmp_path):
    status, out, err = run_cli(["hardpoints", str(short(tmp_path)), "--json"])
    assert status == 0, err
    got = json.loads(out)
    s = study.load(SHIPPED)
    at_file = float(study.Evaluator(s).evaluate([AT_FILE]).metrics["objective"][0])
    assert got["objective"] < at_file
    assert set(got["best"]) == set(AT_FILE)
    assert got["simulations"] <= got["evaluations"]
    for name, value in got["best"].items():
        i = s.space.names.index(name)
        assert s.space.low[i] <= value <= s.space.high[i]


@pytest.mark.parametrize(
    ("changes", "key"),
    [
        ({"design": {"tierod_chassis.w": [0.0, 0.1]}}, "design.tierod_chassis.w"),
        ({"design": {"tierod_chassis.z": [0.08, 0.03]}}, "design.tierod_chassis.z"),
        ({"design": {"tierod_chassis.z": [0.0, 0.5]}}, "design.tierod_chassis.z"),
        ({"objective": {"targets": {}}}, "objective.targets"),
        ({"objective": {"targets": {"toe_gain": {"value": 0}}}}, "objective.targets.toe_gain"),
        ({"objective": {"targets": {"bump_steer_deg_per_m": {"value": 0, "scale": 0}}}},
         "objective.targets.bump_steer_deg_per_m.scale"),
        ({"objective": {"targets": {"bump_steer_deg_per_m": {"value": 0}},
                        "constraints": {"motion_ratio_design": {}}}},
         "objective.constraints.motion_ratio_design.max"),
        ({"algorithm": "nsga2", "objectives": ["bump_steer_deg_per_m", "nope"]}, "objectives[1]"),
        ({"algorithm": "nsga2", "objectives": ["bump_steer_deg_per_m"]}, "objectives"),
        ({"hardpoints": "missing.json"}, None),
    ],
)  # fmt: skip
def test_bad_input_is_one_line_and_exit_2(tmp_path, changes, key):
    path = short(tmp_path, **changes)
    status, out, err = run_cli(["hardpoints", str(path)])
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert (key or "missing.json") in err


FRONT = ROOT / "scenarios" / "hardpoints" / "hmmwv_front_roll_centre.yaml"


def test_nsga2_gives_a_front_of_designs_no_other_dominates(tmp_path):
    data = yaml.safe_load(FRONT.read_text())
    data["hardpoints"] = str(FRONT.parent / data["hardpoints"])
    data["nsga2"] = {"population": 6, "generations": 2, "seed": 3}
    path = tmp_path / "front.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    status, out, err = run_cli(["hardpoints", str(path), "--json"])
    assert status == 0, err
    got = json.loads(out)
    names = data["objectives"]
    points = [[p["objectives"][n] for n in names] for p in got["front"]]
    assert len(points) >= 1 and got["simulations"] <= 6 * 3
    for i, a in enumerate(points):
        for j, b in enumerate(points):
            b_a = np.array(b) - np.array(a)
            dominated = bool(np.all(b_a <= 0) and np.any(b_a < 0))
            assert i == j or not dominated
    # each point is what a fresh evaluation of its design gives, and feasible
    s = study.load(path)
    again = study.Evaluator(s).evaluate([p["design"] for p in got["front"]])
    for k, n in enumerate(names):
        assert again.metrics[n].tolist() == [p[k] for p in points]
    assert all(v <= -10.0 for v in again.metrics["camber_gain_deg_per_m"])
