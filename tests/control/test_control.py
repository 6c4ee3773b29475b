"""Controlled quarter cars: the laws as defined, MuJoCo against the exact reference
between controller samples (five designs per law), determinism, and bad input."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

import suspga
from suspga import control
from tests.conftest import ROOT, run_cli, worst_against_controlled

TOL = 0.005  # 0.5 %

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
    "add": ({"c_min": 500.0, "c_max": 4000.0}, {"c_max": [2000, 9000]}),
    "sh_add": (
        {"c_min": 500.0, "c_max": 4000.0, "crossover_hz": 2.0}, {"crossover_hz": [0.5, 6.0]}
    ),
    "skyhook_active": (
        {"c_sky": 3000.0, "force_limit": 1500.0, "bandwidth_hz": 10.0}, {"c_sky": [1000, 6000]}
    ),
    "lqr": (
        {"weights": {"body_accel": 1.0, "travel": 1.0e4, "tire_load": 1.0e-6, "force": 1.0e-6},
         "force_limit": 3000.0, "bandwidth_hz": 10.0},
        {"weight_travel": [1.0e3, 1.0e5]},
    ),
}  # fmt: skip


def scenario(law: str, rate_hz: float = 500.0, **extra) -> dict:
    numbers, genes = LAWS[law]
    data = copy.deepcopy(BASE)
    data["vehicle"]["control"] = {"law": law, "rate_hz": rate_hz, **numbers, **extra}
    data["design"].update(genes)
    return data


def sensed(v_body, v_wheel, a_body=None, travel=None, deflection=None) -> control.Sensed:
    zero = np.zeros(len(v_body))
    return control.Sensed(
        v_body=np.asarray(v_body, dtype=float),
        v_wheel=np.asarray(v_wheel, dtype=float),
        a_body=zero if a_body is None else np.asarray(a_body, dtype=float),
        travel=zero if travel is None else np.asarray(travel, dtype=float),
        tire_deflection=zero if deflection is None else np.asarray(deflection, dtype=float),
        actuator_force=zero,
    )


def test_the_laws_as_their_definitions_say():
    values = {"c_min": np.array([500.0]), "c_max": np.array([5000.0]),
              "c_sky": np.array([2000.0]), "c_ground": np.array([1000.0]),
              "alpha": np.array([0.25]), "force_limit": np.array([300.0]),
              "crossover_hz": np.array([1.0])}  # fmt: skip
    v = {k: np.repeat(x, 4) for k, x in values.items()}
    s = sensed([0.2, 0.2, -0.2, 0.001], [0.1, 0.3, 0.1, 0.0], a_body=[-1.0, 1.0, 1.0, 0.0])
    # v_body v_rel: +, -, +, + -> c_max, c_min, c_max, c_max
    np.testing.assert_array_equal(control.command("on_off_skyhook", v, s), [5000, 500, 5000, 5000])
    # skyhook: c_sky v_body / v_rel clipped, c_min where a damper cannot give it
    np.testing.assert_allclose(control.command("skyhook", v, s), [4000, 500, 1333.33, 2000],
                               rtol=1e-5)  # fmt: skip
    # groundhook: -c_ground v_wheel / v_rel where v_wheel v_rel < 0
    np.testing.assert_allclose(control.command("groundhook", v, s), [500, 3000, 500, 500])
    hybrid = control.command("hybrid", v, s)
    # 0.25 skyhook + 0.75 groundhook: (250 + 0), (0 + 2250), (333 + 250), 0 -> c_min
    np.testing.assert_allclose(hybrid, [1000, 2250, 583.333, 500], rtol=1e-5)
    # add: a_body v_rel = -0.1, -0.1, -0.3, 0 -> all soft
    np.testing.assert_array_equal(control.command("add", v, s), [500, 500, 500, 500])
    # sh_add at 1 Hz: |a| <= 2 pi |v_body| (1.26 m/s^2) everywhere: the skyhook rule
    np.testing.assert_array_equal(control.command("sh_add", v, s), [5000, 500, 5000, 5000])
    fast = sensed([0.2, 0.2], [0.1, 0.1], a_body=[3.0, -3.0])  # above the crossover: add
    two = {k: x[:2] for k, x in v.items()}
    np.testing.assert_array_equal(control.command("sh_add", two, fast), [5000, 500])
    active = control.command("skyhook_active", v, s)
    np.testing.assert_allclose(active, [-300, -300, 300, -2])  # -c_sky v_body within +-300
    lqr = {"force_limit": np.array([1e4, 50.0]), "gain": np.array([[1.0, 2.0, 3.0, 4.0, 0.5]] * 2)}
    state = sensed([0.2, 0.2], [0.4, 0.4], travel=[10.0, 10.0], deflection=[-1.0, -1.0])
    # -K x = -(10 + 0.4 - 3 + 1.6) = -9, then within +-50
    np.testing.assert_allclose(control.command("lqr", lqr, state), [-9.0, -9.0])
    # a semi-active force is dissipative: -c v_rel opposes the extension rate
    v_rel = s.v_body - s.v_wheel
    assert np.all(control.force("skyhook", hybrid, v_rel) * v_rel <= 0)


@pytest.mark.parametrize("bandwidth_hz", [0.0, 10.0])
def test_the_lqr_gain_is_the_riccati_optimum(bandwidth_hz):
    """The gain against a brute-force check: the closed loop is stable and no small
    change of the gain lowers the cost's Lyapunov value (white road velocity), with
    the actuator's lag in the plant or without one."""
    from scipy.linalg import solve_continuous_lyapunov

    from suspga.control import lqr

    params = {"ks": 20000.0, "kt": 200000.0, "ct": 100.0, "ms": 400.0, "mus": 40.0,
              "weight_body_accel": 1.0, "weight_travel": 1e4, "weight_tire_load": 1e-4,
              "weight_force": 1e-7, "bandwidth_hz": bandwidth_hz}  # fmt: skip
    ks, kt, ms, mus = params["ks"], params["kt"], params["ms"], params["mus"]
    full = lqr.gain(params)
    if bandwidth_hz:
        a, b = lqr.lagged_plant(params, 1 / (2 * np.pi * bandwidth_hz))
        k = full
    else:
        a, b = lqr.plant(params)
        k = full[:4]
        assert full[4] == 0.0
    e = np.zeros(len(k))
    e[2], e[3] = -1.0, params["ct"] / mus  # the road's velocity as the input

    def cost(gain):
        closed = a - np.outer(b, gain)
        if np.any(np.linalg.eigvals(closed).real >= 0):
            return np.inf
        x = solve_continuous_lyapunov(closed, -np.outer(e, e))
        acc = np.zeros(len(k))
        acc[0] = -ks / ms
        if bandwidth_hz:
            acc[4] = 1 / ms  # the actuator's force, a state
        else:
            acc = acc - gain / ms  # the commanded force, applied as it is
        q = np.outer(acc, acc)
        q[0, 0] += 1e4
        q[2, 2] += 1e-4 * kt**2
        q += 1e-7 * np.outer(gain, gain)
        return float(np.trace(q @ x))

    best = cost(k)
    assert np.isfinite(best)
    rng = np.random.default_rng(0)
    for _ in range(40):
        assert cost(k * (1 + 0.05 * rng.standard_normal(len(k)))) >= best * (1 - 1e-9)


@pytest.mark.parametrize("law", sorted(LAWS))
def test_every_law_matches_the_exact_reference_for_five_designs(law):
    scen = suspga.load(scenario(law))
    worst = worst_against_controlled(scen)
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


LQR_WEIGHTS = LAWS["lqr"][0]["weights"]
BILINEAR_DAMPER = {
    "kind": "bilinear", "bump_low": 1000.0, "bump_high": 500.0, "rebound_low": 2000.0,
    "rebound_high": 900.0, "knee": 0.1,
}  # fmt: skip


def other_law(data: dict, law: str, **change) -> None:
    """The scenario with ``law`` and its numbers in place of its own; a list value in
    ``change`` is a gene, any other a number of the law."""
    numbers, _ = LAWS[law]
    genes = {k: v for k, v in change.items() if isinstance(v, list)}
    data["vehicle"]["control"] = {
        "law": law, "rate_hz": 500.0, **copy.deepcopy(numbers),
        **{k: v for k, v in change.items() if k not in genes},
    }  # fmt: skip
    data["design"] = {"ks": data["design"]["ks"], **genes}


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
        lambda d: d["vehicle"].update(damper=dict(BILINEAR_DAMPER)),
        "vehicle.damper",
    ),
    "a number the law does not use": (
        lambda d: d["vehicle"]["control"].update(c_sky=100.0),
        "control.c_sky",
    ),
    "a missing number": (lambda d: d["vehicle"]["control"].pop("c_min"), "control.c_min"),
    "a controller on the half car": (lambda d: d["vehicle"].update(model="half_car"), "vehicle"),
    "lqr weights without a solution": (
        lambda d: other_law(d, "lqr", weights=dict(LQR_WEIGHTS, body_accel=0.0, force=0.0)),
        "control.weights",
    ),
    "an lqr weight that is not one": (
        lambda d: other_law(d, "lqr", weights=dict(LQR_WEIGHTS, comfort=2.0)),
        "control.weights.comfort",
    ),
    "an actuator lag as a gene": (
        lambda d: other_law(d, "skyhook_active", bandwidth_hz=[5.0, 20.0]),
        "design.bandwidth_hz",
    ),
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


def test_the_replay_colours_the_damper_by_its_setting():
    from suspga.log import scene
    from suspga.sim.evaluation import Evaluator
    from tests.log.test_scene import decoded

    scen = suspga.load(scenario("on_off_skyhook", rate_hz=100.0))
    params = scen.parameters()
    with Evaluator(scen, threads=1) as ev:
        responses = ev.responses([{}])
    road = scen.road_input()
    drawn = scen.kind.rig(responses, 0, params, road.distance_m)
    [spring] = drawn.springs
    hard = responses.control_command[0] == params["c_max"]
    np.testing.assert_array_equal(spring.setting, hard.astype(float))  # 0 soft, 1 hard
    colours = {}
    for topic, t_ns, message in scene.frames(drawn, road, 0):
        if topic != scene.MOVING:
            continue
        [bar] = [e for e in decoded(message).entities if e.id == "damper_0"]
        k = round(t_ns / 1e9 / road.timestep_s)
        c = bar.lines[0].color
        colours[bool(hard[k])] = (c.r, c.g, c.b)
    assert colours[False] == pytest.approx(scene.SOFT_RGB)
    assert colours[True] == pytest.approx(scene.HARD_RGB)


@pytest.mark.parametrize("law", ["skyhook", "skyhook_active"])
def test_a_controlled_run_logs_its_force_command_and_power_by_their_laws(law, tmp_path):
    from tests.conftest import assert_layout_fits, assert_png, optimize_and_report

    data = scenario(law)
    data["ga"] = {"population": 6, "generations": 1, "seed": 2}
    _, log, _ = optimize_and_report(tmp_path, data)
    record = suspga.read_log(log)
    best = {k: np.asarray(v) for k, v in record.responses["best"].items()}
    genes = record.response_genes["best"]
    force, command = best["control_force"], best["control_command"]
    velocity, power = best["control_velocity"], best["control_power"]
    np.testing.assert_allclose(power, force * velocity, rtol=1e-12, atol=1e-9)
    if law == "skyhook_active":  # the force follows the command through the lag
        limit = data["vehicle"]["control"]["force_limit"]
        assert np.all(np.abs(command) <= limit) and np.abs(force).max() <= limit * (1 + 1e-9)
    else:  # a damper: F = -c v_rel with c within its bounds, the force never delivering
        params = {**data["vehicle"]["control"], **genes}
        assert np.all((command >= params["c_min"]) & (command <= params["c_max"]))
        np.testing.assert_allclose(force, -command * velocity, rtol=1e-9, atol=1e-6)
        assert np.all(power <= 1e-9)
    assert_png(tmp_path / "report" / "control_power.png")
    assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])


TRADEOFF = ("passive", "on_off", "lqr")


def test_the_tradeoff_studies_draw_their_fronts_on_one_figure(tmp_path):
    """The three shipped trade-off studies, cut short, each logged; the report of one
    against the others draws them all on tradeoff.png, each law named."""
    from suspga import report
    from tests.conftest import assert_png, write_scenario

    logs = []
    for name in TRADEOFF:
        data = yaml.safe_load(
            (ROOT / "scenarios" / f"quarter_car_tradeoff_{name}.yaml").read_text()
        )
        data["road"]["length"] = 12.0
        data["nsga2"].update(population=8, generations=1)
        path = write_scenario(tmp_path, data, f"{name}.yaml")
        logs.append(tmp_path / f"{name}.mcap")
        status, _, err = run_cli(["optimize", str(path), "--log", str(logs[-1]), "--quiet"])
        assert status == 0, err
    status, out, err = run_cli(
        ["report", str(logs[0]), "--against", *map(str, logs[1:]), "--out",
         str(tmp_path / "rep"), "--json"]
    )  # fmt: skip
    assert status == 0, err
    assert str(tmp_path / "rep" / "tradeoff.png") in json.loads(out)["figures"]
    assert_png(tmp_path / "rep" / "tradeoff.png")
    labels = [report.suspension_label(suspga.read_log(log)) for log in logs]
    assert [label.split()[0] for label in labels] == ["passive", "on_off_skyhook", "lqr"]
    # the front of a log: no feasible design of it beats a front point in both
    record = suspga.read_log(logs[1])
    designs = report.feasible_designs(record)
    pts = np.array([[d["metrics"]["rms_susp_travel"], d["metrics"]["wk_rms_body_accel"]]
                    for d in designs])  # fmt: skip
    for i in report.non_dominated(pts):
        assert not np.any(np.all(pts < pts[i], axis=1))
    # bad input: a log that is not there, the log itself
    for against, key in ((tmp_path / "gone.mcap", "gone.mcap"), (logs[0], "--against")):
        status, _, err = run_cli(["report", str(logs[0]), "--against", str(against)])
        assert status == 2 and err.count("\n") == 1 and key in err, err
