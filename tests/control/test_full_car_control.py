"""Controlled full cars: a controller per corner on a two-track road, MuJoCo against the
exact linear reference (pitch, roll, anti-roll bars; each side's wheels on their
track) between controller samples, and an axle's shared damping."""

from __future__ import annotations

import copy

import pytest
import yaml

import suspga
from tests.conftest import ROOT, run_cli, worst_against_controlled, write_scenario

TOL = 0.005
CORNERS = ("front_left", "front_right", "rear_left", "rear_right")
SKYHOOK = {"law": "skyhook", "c_min": 300.0, "c_max": 6000.0, "c_sky": 3000.0, "rate_hz": 500.0}
ACTIVE = {"law": "skyhook_active", "c_sky": 2000.0, "force_limit": 1500.0,
          "bandwidth_hz": 10.0, "rate_hz": 500.0}  # fmt: skip
LQR = {
    "law": "lqr", "force_limit": 3000.0, "bandwidth_hz": 10.0, "rate_hz": 500.0,
    "weights": {"body_accel": 1.0, "travel": 1.0e4, "tire_load": 1.0e-6, "force": 1.0e-6},
}  # fmt: skip


def scenario(rear: dict = ACTIVE) -> dict:
    """The shipped full car, its dampers replaced: skyhook dampers at the front, skyhook
    actuators (or ``rear``) at the rear, the front-left gain a gene."""
    data = yaml.safe_load((ROOT / "scenarios" / "full_car_iso.yaml").read_text())
    for key in ("algorithm", "objectives", "constraints", "nsga2"):
        data.pop(key, None)
    data["road"]["length"] = 25.0
    data["simulation"] = {"timestep": 0.0002, "integrator": "rk4"}
    for corner in CORNERS:
        law = SKYHOOK if corner.startswith("front") else rear
        data["vehicle"][f"{corner}_control"] = copy.deepcopy(law)
    data["design"] = {k: v for k, v in data["design"].items() if not k.startswith("cs")}
    data["design"]["front_left_c_sky"] = [1000, 6000]
    data["objective"] = {"kind": "metric", "metric": "wk_rms_seat_accel"}
    return data


@pytest.mark.parametrize("rear", ["skyhook_active", "lqr"])
def test_every_corner_matches_the_exact_reference_for_five_designs(rear):
    scen = suspga.load(scenario({"skyhook_active": ACTIVE, "lqr": LQR}[rear]))
    assert [p for p, _ in scen.kind.controls] == [f"{c}_" for c in CORNERS]
    worst = worst_against_controlled(scen)
    assert {f"{c}_rms_control_force" for c in CORNERS} <= set(worst)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, bad


@pytest.mark.parametrize("alone", ["front_left", "rear_right"])
def test_a_corner_controlled_without_its_axle_partner_is_refused(alone, tmp_path):
    data = scenario()
    partner = {"front_left": "front_right", "rear_right": "rear_left"}[alone]
    del data["vehicle"][f"{partner}_control"]
    path = write_scenario(tmp_path, data, "s.yaml")
    status, _, err = run_cli(["simulate", str(path)])
    assert status == 2 and err.count("\n") == 1, err
    assert str(path) in err and f"vehicle.{partner}_control" in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]
