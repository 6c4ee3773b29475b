"""Controlled half cars: a controller per axle, MuJoCo against the exact linear
reference between controller samples (five designs per pair of laws), and bad input.

The reference is the small-angle half car; MuJoCo's is a rigid body whose wheels ride
with its pitch, 0.1-0.3 % apart in the passive case. Continuous laws keep that gap; a
switching law (on-off skyhook, ADD) turns it into different decisions near its
switching condition, so the half car's reference test holds the continuous ones (the
quarter car's holds every law to its linear reference, which MuJoCo matches)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import suspga
from tests.conftest import ROOT, half_mapping, run_cli, worst_against_controlled, write_scenario
from tests.control.test_control import BILINEAR_DAMPER

TOL = 0.005
NUMBERS = {
    "skyhook": {"c_min": 300.0, "c_max": 6000.0, "c_sky": 4000.0},
    "groundhook": {"c_min": 300.0, "c_max": 6000.0, "c_ground": 3000.0},
    "hybrid": {"c_min": 300.0, "c_max": 6000.0, "c_sky": 4000.0, "c_ground": 3000.0, "alpha": 0.5},
    "skyhook_active": {"c_sky": 3000.0, "force_limit": 1500.0, "bandwidth_hz": 10.0},
    "lqr": {"weights": {"body_accel": 1.0, "travel": 1.0e4, "tire_load": 1.0e-6, "force": 1.0e-6},
            "force_limit": 3000.0, "bandwidth_hz": 10.0},
}  # fmt: skip
UNSOLVABLE_LQR = {
    "law": "lqr", "rate_hz": 500.0, "force_limit": 3000.0,
    "weights": {"body_accel": 0.0, "travel": 1.0e4, "tire_load": 0.0, "force": 0.0},
}  # fmt: skip
UNSOLVABLE_LQR = {
    "law": "lqr", "rate_hz": 500.0, "force_limit": 3000.0,
    "weights": {"body_accel": 0.0, "travel": 1.0e4, "tire_load": 0.0, "force": 0.0},
}  # fmt: skip
GENE = {"c_sky": "c_sky", "weights": "weight_travel"}  # the front law's gene, by its numbers
BOUNDS = {"c_sky": [1000, 6000], "c_max": [1000, 6000], "weight_travel": [1.0e3, 1.0e5]}


def scenario(front: str, rear: str) -> dict:
    data = half_mapping()
    data["road"] = {"kind": "iso8608", "class": "C", "length": 30.0, "spacing": 0.05, "seed": 3}
    data["simulation"] = {"timestep": 0.0002, "integrator": "rk4"}
    data["vehicle"]["front_control"] = {"law": front, "rate_hz": 500.0, **NUMBERS[front]}
    data["vehicle"]["rear_control"] = {"law": rear, "rate_hz": 500.0, **NUMBERS[rear]}
    gene = next((g for k, g in GENE.items() if k in NUMBERS[front]), "c_max")
    data["design"] = {"ks_f": [15000, 80000], "ks_r": [15000, 80000], f"front_{gene}": BOUNDS[gene]}
    return data


@pytest.mark.parametrize(
    ("front", "rear"), [("skyhook", "groundhook"), ("hybrid", "skyhook_active"), ("lqr", "lqr")]
)
def test_each_axle_law_matches_the_exact_reference_for_five_designs(front, rear):
    scen = suspga.load(scenario(front, rear))
    assert [p for p, _ in scen.kind.controls] == ["front_", "rear_"]
    worst = worst_against_controlled(scen)
    assert {"front_rms_control_force", "rear_rms_control_force"} <= set(worst)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, bad


def test_the_logged_axle_forces_follow_their_laws(tmp_path):
    data = scenario("skyhook", "skyhook_active")
    data["road"]["length"] = 10.0
    data["ga"] = {"population": 6, "generations": 1, "seed": 2}
    path = write_scenario(tmp_path, data)
    log = tmp_path / "run.mcap"
    status, _, err = run_cli(["optimize", str(path), "--log", str(log), "--quiet"])
    assert status == 0, err
    best = {k: np.asarray(v) for k, v in suspga.read_log(log).responses["best"].items()}
    force, command = best["front_control_force"], best["front_control_command"]
    np.testing.assert_allclose(force, -command * best["front_control_velocity"], atol=1e-6)
    limit = NUMBERS["skyhook_active"]["force_limit"]
    assert np.abs(best["rear_control_force"]).max() <= limit * (1 + 1e-9)
    # the logged rate is the extension's: it rises where the logged travel does
    travel, rate = best["front_travel"], best["front_control_velocity"]
    assert np.corrcoef(np.diff(travel), rate[1:] + rate[:-1])[0, 1] > 0.99


BAD = {
    "a nonlinear damper on a controlled axle": (
        lambda d: d["vehicle"].update(front_damper=dict(BILINEAR_DAMPER)),
        "vehicle.front_damper",
    ),
    "a cs gene beside an axle controller": (
        lambda d: d["design"].update(cs_f=[500, 900]),
        "design.cs_f",
    ),
    "c_min above c_max on the rear": (
        lambda d: d["vehicle"]["rear_control"].update(c_min=7000.0),
        "rear_control.c_min",
    ),
    "rear lqr weights without a solution": (
        lambda d: d["vehicle"].update(rear_control=UNSOLVABLE_LQR),
        "rear_control.weights",
    ),
    "the half car's axle keys on the full car": (
        lambda d: d["vehicle"].update(model="full_car"),
        "vehicle.",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_axle_control_input_is_one_line_and_exit_2(case, tmp_path):
    change, key = BAD[case]
    data = copy.deepcopy(scenario("skyhook", "groundhook"))
    change(data)
    path = write_scenario(tmp_path, data, "s.yaml")
    status, out, err = run_cli(["simulate", str(path)])
    assert status == 2, (case, out, err)
    assert err.startswith("suspga: error: ") and err.count("\n") == 1, err
    assert str(path) in err and key in err, (case, err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_the_shipped_semi_active_half_car_holds_its_reference_at_its_timestep():
    scen = suspga.load(ROOT / "scenarios" / "half_car_semi_active.yaml")
    assert [p for p, _ in scen.kind.controls] == ["front_", "rear_"]
    scen = suspga.edit(scen, {"road.length": 40.0})  # its car, law and timestep
    bad = {k: v for k, v in worst_against_controlled(scen).items() if v > TOL}
    assert not bad, bad
