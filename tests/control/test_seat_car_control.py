"""Controlled quarter cars with a seat: the controller on the suspension between body
and wheel (it senses the body, not the seat), MuJoCo against the exact controlled
reference (the three-mass car written out by hand) for five designs per law, comfort
at the seat, and what the seat car's corner refuses."""

from __future__ import annotations

import copy

import pytest
import yaml

import suspga
from tests.conftest import ROOT, run_cli, worst_against_controlled
from tests.control.test_control import LAWS

TOL = 0.005


def scenario(law: str, timestep_s: float = 0.0002) -> dict:
    data = yaml.safe_load((ROOT / "scenarios" / "quarter_car_seat.yaml").read_text())
    data["road"] = {"kind": "iso8608", "class": "C", "length": 30.0, "spacing": 0.05, "seed": 5}
    data["simulation"] = {"timestep": timestep_s, "integrator": "rk4"}
    numbers, genes = LAWS[law]
    data["vehicle"]["control"] = {"law": law, "rate_hz": 500.0, **copy.deepcopy(numbers)}
    data["design"] = {"ks": [15000, 40000], "ks_seat": [30000, 120000], **genes}
    return data


# RK4 at 0.2 ms holds every law but on-off skyhook, whose switching shifts the seat's
# metrics 0.58 % there (0.17 % at 0.1 ms): the largest timestep that holds each law
@pytest.mark.parametrize(
    ("law", "timestep_s"),
    [("on_off_skyhook", 0.0001), ("skyhook", 0.0002), ("groundhook", 0.0002),
     ("hybrid", 0.0002), ("sh_add", 0.0002), ("skyhook_active", 0.0002), ("lqr", 0.0002)],
)  # fmt: skip
def test_each_law_on_the_seat_car_matches_the_exact_reference_for_five_designs(law, timestep_s):
    scen = suspga.load(scenario(law, timestep_s))
    assert scen.kind.controls[0][0] == ""
    worst = worst_against_controlled(scen)
    assert {"wk_rms_seat_accel", "rms_control_force", "mean_dissipated_power"} <= set(worst)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, bad


def test_the_seat_car_logs_and_replays_its_controlled_damper(tmp_path):
    data = scenario("skyhook")
    data["road"]["length"] = 10.0
    data["ga"] = {"population": 6, "generations": 1, "seed": 2}
    path = tmp_path / "seat.yaml"
    path.write_text(yaml.safe_dump(data))
    log = tmp_path / "run.mcap"
    status, _, err = run_cli(["optimize", str(path), "--log", str(log), "--quiet"])
    assert status == 0, err
    best = suspga.read_log(log).responses["best"]
    assert {"seat_acc", "control_force", "control_command", "control_power"} <= set(best)


@pytest.mark.parametrize(
    ("change", "key"),
    [
        (lambda c: c["weights"].update(body_accel=0.0, tire_load=0.0, force=0.0),
         "control.weights"),
        (lambda c: c.update(c_min=-5.0), "control.c_min"),
    ],
)  # fmt: skip
def test_bad_seat_car_control_is_one_line_and_exit_2(change, key, tmp_path):
    data = scenario("lqr" if key == "control.weights" else "skyhook")
    change(data["vehicle"]["control"])
    path = tmp_path / "seat.yaml"
    path.write_text(yaml.safe_dump(data))
    status, out, err = run_cli(["simulate", str(path)])
    assert status == 2 and not out
    assert len(err.strip().splitlines()) == 1 and key in err, err


def test_a_nonlinear_damper_on_the_seat_car_is_refused(tmp_path):
    data = scenario("skyhook")
    del data["vehicle"]["control"]
    data["design"] = {"ks": [15000, 40000], "cs": [500, 3000]}
    data["vehicle"]["damper"] = {"kind": "table", "path": "d.csv"}
    path = tmp_path / "seat.yaml"
    path.write_text(yaml.safe_dump(data))
    status, _, err = run_cli(["simulate", str(path)])
    assert status == 2 and "vehicle.damper" in err and len(err.strip().splitlines()) == 1, err
