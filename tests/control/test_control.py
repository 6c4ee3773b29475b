"""Controlled quarter cars: the laws as defined, MuJoCo against the exact reference
between controller samples (five designs per law), determinism, and bad input."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

import suspga
from suspga import control
from suspga.reference.controlled import scenario_metrics
from tests.conftest import ROOT, run_cli

TOL = 0.005  # 0.5 %
SHARES = ("time_at_c_min", "time_at_c_max", "time_at_force_limit")  # fractions of the run

BASE = {
    "name": "controlled",
    "vehicle": {
        "model": "quarter_car",
        "sprung_mass": 400.0,
        "unsprung_mass": 40.0,
        "tire_stiffness": 200000.0,
        "tire_damping": 100.0,
    },
    "road": {"kind": "iso8608", "class": "C", "length": 30.0, "spacing": 0.05, "seed": 3},
    "speed": 20.0,
    # RK4 at 0.2 ms: the largest step that holds every metric of every law within 0.5 %
    # (implicitfast at 0.25 ms: switching laws' peaks and shares 1-4 % off)
    "simulation": {"timestep": 0.0002, "integrator": "rk4"},
    "design": {"ks": [15000, 40000]},
}
# per law: its numbers, and the genes its five designs span
LAWS = {
    "on_off_skyhook": ({"c_min": 600.0, "c_max": 5200.0}, {"c_max": [2000, 9000]}),
    "skyhook": (
        {"c_min": 300.0, "c_max": 6000.0, "c_sky": 4000.0}, {"c_sky": [1000, 8000]}
    ),
    "groundhook": (
        {"c_min": 300.0, "c_max": 6000.0, "c_ground": 3000.0}, {"c_ground": [1000, 6000]}
    ),
    "hybrid": (
        {"c_min": 300.0, "c_max": 6000.0, "c_sky": 4000.0, "c_ground": 3000.0, "alpha": 0.5},
        {"alpha": [0.0, 1.0]},
    ),
    "skyhook_active": (
        {"c_sky": 3000.0, "force_limit": 1500.0, "bandwidth_hz": 10.0}, {"c_sky": [1000, 6000]}
    ),
}  # fmt: skip


def scenario(law: str, rate_hz: float = 500.0, **extra) -> dict:
    numbers, genes = LAWS[law]
    data = copy.deepcopy(BASE)
    data["vehicle"]["control"] = {"law": law, "rate_hz": rate_hz, **numbers, **extra}
    data["design"].update(genes)
    return data


def test_the_laws_as_their_definitions_say():
    values = {"c_min": np.array([500.0]), "c_max": np.array([5000.0]),
              "c_sky": np.array([2000.0]), "c_ground": np.array([1000.0]),
              "alpha": np.array([0.25]), "force_limit": np.array([300.0])}  # fmt: skip
    vb, vw = np.array([0.2, 0.2, -0.2, 0.001]), np.array([0.1, 0.3, 0.1, 0.0])
    v = {k: np.repeat(x, 4) for k, x in values.items()}
    # v_body v_rel: +, -, +, + -> c_max, c_min, c_max, c_max
    np.testing.assert_array_equal(
        control.command("on_off_skyhook", v, vb, vw), [5000, 500, 5000, 5000]
    )
    # skyhook: c_sky v_body / v_rel clipped, c_min where a damper cannot give it
    np.testing.assert_allclose(control.command("skyhook", v, vb, vw), [4000, 500, 1333.33, 2000],
                               rtol=1e-5)  # fmt: skip
    # groundhook: -c_ground v_wheel / v_rel where v_wheel v_rel < 0
    np.testing.assert_allclose(control.command("groundhook", v, vb, vw), [500, 3000, 500, 500])
    hybrid = control.command("hybrid", v, vb, vw)
    # 0.25 skyhook + 0.75 groundhook: (250 + 0), (0 + 2250), (333 + 250), 0 -> c_min
    np.testing.assert_allclose(hybrid, [1000, 2250, 583.333, 500], rtol=1e-5)
    active = control.command("skyhook_active", v, vb, vw)
    np.testing.assert_allclose(active, [-300, -300, 300, -2])  # -c_sky v_body within +-300
    # a semi-active force is dissipative: -c v_rel opposes the extension rate
    assert np.all(control.force("skyhook", hybrid, vb - vw) * (vb - vw) <= 0)


@pytest.mark.parametrize("law", sorted(LAWS))
def test_every_law_matches_the_exact_reference_for_five_designs(law):
    scen = suspga.load(scenario(law))
    genes = scen.genes
    rng = np.random.default_rng(8)
    designs = [
        {g.name: float(g.low + (g.high - g.low) * u) for g, u in zip(genes, row, strict=True)}
        for row in rng.random((5, len(genes)))
    ]
    simulated = suspga.simulate(scen, designs)
    worst = {}
    for design, sim in zip(designs, simulated, strict=True):
        assert sim.failure is None
        reference = scenario_metrics(scen, design)
        for name, ref in reference.items():
            got = sim.metrics[name]
            if name in SHARES:  # a fraction of the run: 0.5 % of it
                error = abs(got - ref)
            elif name == "mean_actuator_power" and control.ACTIVE.count(law) == 0:
                error = abs(got - ref)  # a damper delivers none: both 0
            else:
                error = abs(got - ref) / max(abs(ref), 1e-12)
            worst[name] = max(worst.get(name, 0.0), error)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, bad


def test_the_sampled_command_is_held_between_samples():
    scen = suspga.load(scenario("on_off_skyhook", rate_hz=100.0))
    from suspga.sim.evaluation import Evaluator

    with Evaluator(scen, threads=1) as ev:
        [(_, responses)] = list(ev.simulator.simulate([scen.parameters()]))
    cmd = responses.control_command[0]
    p = scen.parameters()
    every = round(1 / (100.0 * scen.simulation.timestep_s))  # 50 steps
    blocks = cmd[: len(cmd) // every * every].reshape(-1, every)
    assert np.all(blocks == blocks[:, :1])  # held
    assert set(np.unique(cmd)) == {p["c_min"], p["c_max"]}  # on or off


def test_the_same_answer_on_one_and_two_threads():
    scen = suspga.load(scenario("skyhook"))
    designs = [{"ks": 20000.0 + 3000 * i, "c_sky": 1500.0 + 900 * i} for i in range(4)]
    one = suspga.simulate(scen, designs, threads=1)
    two = suspga.simulate(scen, designs, threads=2)
    assert [s.metrics for s in one] == [s.metrics for s in two]


def write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


BAD = {
    "an unknown law": (lambda d: d["vehicle"]["control"].update(law="fuzzy"), "control.law"),
    "c_min above c_max": (
        lambda d: (
            d["vehicle"]["control"].update(c_min=9000.0, c_max=3000.0) or d["design"].pop("c_max")
        ),
        "control.c_min",
    ),
    "a negative gain": (lambda d: d["vehicle"]["control"].update(c_min=-5.0), "control.c_min"),
    "a rate not a whole number of timesteps": (
        lambda d: d["vehicle"]["control"].update(rate_hz=300.0),
        "control.rate_hz",
    ),
    "a delay not a whole number of timesteps": (
        lambda d: d["vehicle"]["control"].update(delay_s=0.0001),
        "control.delay_s",
    ),
    "a controller beside a cs gene": (lambda d: d["design"].update(cs=[500, 900]), "design.cs"),
    "a nonlinear damper on the same corner": (
        lambda d: d["vehicle"].update(
            damper={
                "kind": "bilinear",
                "bump_low": 1000.0,
                "bump_high": 500.0,
                "rebound_low": 2000.0,
                "rebound_high": 900.0,
                "knee": 0.1,
            }
        ),
        "vehicle.damper",
    ),
    "a number the law does not use": (
        lambda d: d["vehicle"]["control"].update(c_sky=100.0),
        "control.c_sky",
    ),
    "a missing number": (lambda d: d["vehicle"]["control"].pop("c_min"), "control.c_min"),
    "a controller on the half car": (lambda d: d["vehicle"].update(model="half_car"), "vehicle"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_control_input_is_one_line_and_exit_2(case, tmp_path):
    change, key = BAD[case]
    data = scenario("on_off_skyhook")
    change(data)
    path = write(tmp_path, data)
    status, out, err = run_cli(["simulate", str(path)])
    assert status == 2, (case, out, err)
    assert err.startswith("suspga: error: ") and err.count("\n") == 1, err
    assert str(path) in err and key in err, (case, err)
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]  # nothing written


def test_the_shipped_controlled_scenario_loads_and_runs():
    scen = suspga.load(ROOT / "scenarios" / "quarter_car_semi_active.yaml")
    assert scen.kind.controls
    [sim] = suspga.simulate(scen, [{}])
    assert sim.failure is None and np.isfinite(sim.objective)
