"""Nonlinear suspension components: the force laws against their definitions, the
MuJoCo build against the force laws, and MuJoCo rollouts against the independent
scipy reference (``reference.nonlinear``)."""

from __future__ import annotations

import copy
import dataclasses

import mujoco
import numpy as np
import pytest
import yaml

import suspga
from suspga import config
from suspga.config.components import read_damper_table
from suspga.errors import InputError
from suspga.reference import nonlinear as nonlinear_reference
from suspga.reference.nonlinear import TOLERANCE
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, model_xml
from suspga.sim.rollout import BatchSimulator
from suspga.vehicles import KINDS
from suspga.vehicles.components import (
    CornerSpec,
    DamperCurve,
    Fitted,
    bilinear,
    compose,
    corner_values,
)
from tests.conftest import (
    DATA,
    HALF_POTHOLE,
    ROOT,
    pothole_mapping,
    sine_mapping,
    worst_against_reference,
)

BILINEAR = {"bump_low": 2500.0, "bump_high": 900.0, "rebound_low": 6000.0, "rebound_high": 2000.0}


def summed(terms, v):
    """The sum of clamped affine actuator forces at velocities v (the MuJoCo law)."""
    return sum(np.clip(b0 + b2 * v, lo, hi) for b0, b2, lo, hi in terms)


def test_bilinear_curve_is_the_two_slope_definition():
    c = bilinear(2500.0, 900.0, 6000.0, 2000.0, 0.1)
    v = np.linspace(-2.0, 2.0, 4001)
    low = np.where(v < 0, 2500.0, 6000.0)
    high = np.where(v < 0, 900.0, 2000.0)
    magnitude = np.where(np.abs(v) <= 0.1, low * np.abs(v), low * 0.1 + high * (np.abs(v) - 0.1))
    np.testing.assert_allclose(c.force(v), np.sign(v) * magnitude, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize(
    "curve",
    [
        bilinear(2500.0, 900.0, 6000.0, 2000.0, 0.1),
        bilinear(800.0, 3000.0, 1200.0, 5000.0, 0.3),  # progressive: stiffer beyond the knee
        read_damper_table(DATA / "damper_dyno.csv", file="t", key="k"),
        read_damper_table(DATA / "damper_dyno.csv", file="t", key="k").at_wheel(0.7),
    ],
)
def test_actuator_terms_sum_to_minus_the_curve(curve):
    v = np.concatenate([np.linspace(-4.0, 4.0, 8001), curve.velocity_mps])
    terms = curve.terms()
    assert all(b2 <= 0 for _, b2, _, _ in terms)  # never the compiler's damping-ratio trap
    np.testing.assert_allclose(summed(terms, v), -curve.force(v), rtol=1e-12, atol=1e-9)


def test_motion_ratio_scales_velocity_and_force():
    curve = read_damper_table(DATA / "damper_dyno.csv", file="t", key="k")
    wheel = curve.at_wheel(0.7)
    v = np.linspace(-1.0, 1.0, 41)
    np.testing.assert_allclose(wheel.force(v), 0.7 * curve.force(0.7 * v), rtol=1e-12)


def pothole(**vehicle):
    return config.from_mapping(pothole_mapping(**vehicle))


def test_mujoco_forces_are_the_component_laws():
    scen = pothole()
    model = build_model(scen)
    data = mujoco.MjData(model)
    p = scen.parameters()
    fitted = Fitted(dict(scen.kind.components)[""], p)
    eq = static_equilibrium(model, data)
    susp = model.joint("suspension")
    dampers = [a for a in range(model.nu) if model.actuator(a).name.startswith("damper_")]
    assert len(dampers) == 4
    ride = eq.qpos[susp.qposadr[0]]
    # the spring carries the body at rest: the stops sit clear of it
    assert ride == pytest.approx(-fitted.static_compression(p["ms"] * 9.81), rel=1e-9)
    for v in (-1.3, -0.1, -0.04, 0.0, 0.07, 0.1, 0.9):
        data.qpos[:] = eq.qpos
        data.qvel[:] = 0.0
        data.qvel[susp.dofadr[0]] = v
        mujoco.mj_forward(model, data)
        got = data.actuator_force[dampers].sum()
        assert got == pytest.approx(-fitted.damper_force(np.array(v)), rel=1e-12, abs=1e-9)
    for travel in (-0.07, -0.04, 0.0, 0.06, 0.08):
        data.qpos[:] = eq.qpos
        data.qpos[susp.qposadr[0]] = ride + travel
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        bump, rebound = fitted.stop_force(np.array(travel))
        stops = data.qfrc_passive[susp.dofadr[0]] + p["ks"] * (ride + travel)
        assert stops == pytest.approx(float(bump - rebound), abs=1e-6)
    # the tyre cannot pull: the wheel lifted 5 cm clear of the road
    data.qpos[:] = eq.qpos
    data.qpos[model.joint("wheel_hop").qposadr[0]] += 0.05
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    assert data.actuator_force[model.actuator("tire").id] == 0.0


def test_progressive_spring_force_is_its_polynomial():
    data = pothole_mapping(
        spring={"kind": "progressive", "k2": 4.0e5, "k3": 6.0e6},
        damper=None,
        bump_stop=None,
        rebound_stop=None,
    )
    data["vehicle"]["suspension_damping"] = 2000.0
    scen = config.from_mapping(data)
    model = build_model(scen)
    data = mujoco.MjData(model)
    susp = model.joint("suspension")
    p = scen.parameters()
    for d in (0.01, 0.05, 0.12):
        data.qpos[:] = 0.0
        data.qpos[susp.qposadr[0]] = -d  # compressed by d from the unloaded length
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        expected = p["ks"] * d + 4.0e5 * d**2 + 6.0e6 * d**3
        assert data.qfrc_passive[susp.dofadr[0]] == pytest.approx(expected, rel=1e-12)


def test_a_coefficient_the_compiler_rewrites_is_caught():
    # the trap itself: zero gain, no position bias, a positive velocity bias
    spec = mujoco.MjSpec.from_string(build_model_xml())
    act = spec.add_actuator(name="trap", target="suspension", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.gainprm[0] = 0.0
    act.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    act.biasprm[:3] = [0.0, 0.0, 500.0]
    compiled = spec.compile()
    assert compiled.actuator_biasprm[compiled.actuator("trap").id, 2] != 500.0
    # a falling damper table (the loader refuses one) would need such a term: the
    # builder compares what it wrote with what compiled and stops
    falling = ((-1.0, -0.5, 0.0, 0.5, 1.0), (-900.0, -1000.0, 0.0, 1000.0, 900.0))
    chosen = ((("", CornerSpec(damper="table", table=falling))),)
    scen = dataclasses.replace(pothole(), components=chosen)
    with pytest.raises(InputError, match="compiler rewrote damper actuator"):
        build_model(scen)


def build_model_xml() -> str:
    return config.from_mapping(sine_mapping()).mjcf_xml


def test_linear_settings_build_todays_model():
    plain = config.from_mapping(sine_mapping())
    linear = config.from_mapping(
        sine_mapping(
            vehicle__damper={"kind": "linear"},
            vehicle__spring={"kind": "linear"},
            vehicle__tire={"lift_off": False},
        )
    )
    assert linear.kind is KINDS["quarter_car"]
    assert model_xml(linear) == model_xml(plain)
    designs = [{"ks": 60000.0, "cs": 20000.0}, {"ks": 150000.0, "cs": 90000.0}]
    with Evaluator(plain) as a, Evaluator(linear) as b:
        x, y = a.evaluate(designs), b.evaluate(designs)
    for name in x.metrics:
        np.testing.assert_array_equal(x.metrics[name], y.metrics[name])


def test_bilinear_with_one_slope_is_the_linear_damper():
    cs = 3000.0
    same = {k: cs for k in BILINEAR} | {"kind": "bilinear", "knee": 0.1}
    nonlinear = pothole(damper=same, bump_stop=None, rebound_stop=None, tire=None)
    data = pothole_mapping(damper=None, bump_stop=None, rebound_stop=None, tire=None)
    data["vehicle"]["suspension_damping"] = cs
    linear = config.from_mapping(data)
    designs = [{"ks": 20000.0}, {"ks": 55000.0}]
    with Evaluator(nonlinear) as a, Evaluator(linear) as b:
        x, y = a.evaluate(designs), b.evaluate(designs)
    for name in y.metrics:
        np.testing.assert_allclose(x.metrics[name], y.metrics[name], rtol=1e-9, err_msg=name)


def reference_responses(scen, design):
    spec = dict(scen.kind.components)[""]
    return nonlinear_reference.quarter_car(
        scen.parameters(design), spec, scen.road, scen.speed_mps, scen.road_input().time_s
    )


def assert_matches_reference(scen, designs):
    """Every metric within its tolerance of the reference
    (``reference.nonlinear.agreement``: 0.5 %, times within samples)."""
    worst = worst_against_reference(scen, designs)
    failing = {k: round(v / TOLERANCE, 3) for k, v in worst.items() if v > TOLERANCE}
    assert not failing, failing
    assert len(worst) > 15  # every metric but jerk was compared


DAMPER_DESIGNS = [
    {"bump_low": 1500.0, "bump_high": 500.0, "rebound_low": 3000.0, "rebound_high": 1000.0},
    {"bump_low": 4000.0, "bump_high": 1500.0, "rebound_low": 9000.0, "rebound_high": 3000.0},
    {"bump_low": 2500.0, "bump_high": 2500.0, "rebound_low": 6000.0, "rebound_high": 500.0},
    {"bump_low": 800.0, "bump_high": 2000.0, "rebound_low": 1500.0, "rebound_high": 4000.0},
    {"bump_low": 3000.0, "bump_high": 900.0, "rebound_low": 3000.0, "rebound_high": 900.0},
]


def test_bilinear_damper_matches_the_reference():
    data = pothole_mapping(bump_stop=None, rebound_stop=None, tire=None)
    data["design"] = {k: [500.0, 10000.0] for k in BILINEAR} | {"ks": [15000, 60000]}
    designs = [
        {**d, "ks": ks}
        for d, ks in zip(DAMPER_DESIGNS, (15000, 30000, 45000, 60000, 25000), strict=True)
    ]
    assert_matches_reference(config.from_mapping(data), designs)


def test_table_damper_matches_the_reference(tmp_path):
    data = pothole_mapping(
        damper={"kind": "table", "path": str(DATA / "damper_dyno.csv")},
        bump_stop=None,
        rebound_stop=None,
        tire=None,
    )
    data["design"] = {"ks": [15000, 60000], "motion_ratio": [0.5, 1.5]}
    designs = [
        {"ks": 15000.0, "motion_ratio": 0.5},
        {"ks": 60000.0, "motion_ratio": 1.5},
        {"ks": 30000.0, "motion_ratio": 1.0},
        {"ks": 45000.0, "motion_ratio": 0.7},
        {"ks": 20000.0, "motion_ratio": 1.3},
    ]
    assert_matches_reference(config.from_mapping(data), designs)


def test_progressive_spring_matches_the_reference():
    data = pothole_mapping(
        damper=None, bump_stop=None, rebound_stop=None, tire=None, spring={"kind": "progressive"}
    )
    data["vehicle"]["suspension_damping"] = 2500.0
    # the linear tyre pulls at the bump's end, where its force jumps with the road's
    # slope: its peak pull holds 0.5 % from 0.125 ms (1.7 % at 0.5 ms; the road held
    # over each step is first order)
    data["simulation"]["timestep"] = 0.000125
    data["design"] = {"ks": [15000, 60000], "spring_k2": [0.0, 1e6], "spring_k3": [0.0, 5e7]}
    designs = [
        {"ks": 15000.0, "spring_k2": 1e6, "spring_k3": 0.0},
        {"ks": 60000.0, "spring_k2": 0.0, "spring_k3": 5e7},
        {"ks": 30000.0, "spring_k2": 5e5, "spring_k3": 2e7},
        {"ks": 20000.0, "spring_k2": 2e5, "spring_k3": 5e7},
        {"ks": 45000.0, "spring_k2": 1e6, "spring_k3": 1e7},
    ]
    assert_matches_reference(config.from_mapping(data), designs)


def test_stops_match_the_reference():
    data = pothole_mapping(damper=None, tire=None)
    data["vehicle"]["suspension_damping"] = 2000.0
    data["simulation"]["timestep"] = 0.0000625  # as for the progressive spring (0.53 % at 0.125)
    data["design"] = {
        "ks": [15000, 60000],
        "bump_stop_clearance": [0.0, 0.06],
        "bump_stop_stiffness": [5e4, 1e6],
        "rebound_stop_clearance": [0.0, 0.06],
    }
    designs = [
        {"ks": 15000.0, "bump_stop_clearance": 0.02, "bump_stop_stiffness": 1e6,
         "rebound_stop_clearance": 0.03},
        {"ks": 60000.0, "bump_stop_clearance": 0.005, "bump_stop_stiffness": 5e4,
         "rebound_stop_clearance": 0.005},
        {"ks": 30000.0, "bump_stop_clearance": 0.04, "bump_stop_stiffness": 3e5,
         "rebound_stop_clearance": 0.06},
        {"ks": 20000.0, "bump_stop_clearance": 0.01, "bump_stop_stiffness": 5e5,
         "rebound_stop_clearance": 0.02},
        {"ks": 45000.0, "bump_stop_clearance": 0.03, "bump_stop_stiffness": 1e5,
         "rebound_stop_clearance": 0.01},
    ]  # fmt: skip
    assert_matches_reference(config.from_mapping(data), designs)


LIFT_DESIGNS = [
    {"ks": 15000.0, "cs": 500.0},
    {"ks": 60000.0, "cs": 6000.0},
    {"ks": 30000.0, "cs": 1500.0},
    {"ks": 45000.0, "cs": 3000.0},
    {"ks": 20000.0, "cs": 800.0},
]


def lift_off_scenario():
    data = pothole_mapping(damper=None, bump_stop=None, rebound_stop=None)
    data["design"] = {"ks": [15000, 60000], "cs": [500, 6000]}
    return config.from_mapping(data)


def test_lift_off_tyre_matches_the_reference():
    assert_matches_reference(lift_off_scenario(), LIFT_DESIGNS)


def airborne_edges(responses, time_s):
    """(start, end) sample times of each interval with the tyre off the road."""
    off = responses.tire_load_n[0] <= 1e-6 * responses.static_tire_force_n[0]
    edges = np.diff(np.concatenate(([0], off.astype(int), [0])))
    return time_s[np.flatnonzero(edges == 1)], time_s[np.flatnonzero(edges == -1) - 1]


def test_lift_off_and_touchdown_within_one_timestep():
    scen = lift_off_scenario()
    dt = scen.simulation.timestep_s
    t = scen.road_input().time_s
    lifted = 0
    with Evaluator(scen) as ev:
        for design in LIFT_DESIGNS:
            sim = ev.responses([design])
            ref = reference_responses(scen, design)
            (s0, s1), (r0, r1) = airborne_edges(sim, t), airborne_edges(ref, t)
            assert len(s0) == len(r0)
            np.testing.assert_allclose(s0, r0, atol=dt + 1e-12)
            np.testing.assert_allclose(s1, r1, atol=dt + 1e-12)
            lifted += len(r0) > 0
    assert lifted >= 3  # the test means something: most designs leave the road


def test_every_component_at_once_matches_the_reference():
    scen = pothole()
    assert_matches_reference(scen, [{"ks": 15000.0}, {"ks": 37500.0}, {"ks": 60000.0}])


@pytest.mark.parametrize("threads", [1, 2])
def test_packed_rollouts_are_bit_identical(threads):
    scen = pothole()
    designs = [scen.parameters({"ks": ks}) for ks in np.linspace(15000, 60000, 5)]
    designs[2] = {**designs[2], "ks": 5e9}  # diverges (RK4 at 0.5 ms): its pack reruns
    with Evaluator(scen) as ev:
        model, road = ev.model, ev.road
        packer = ev.simulator._packer
    results = []
    for pack in (1, 3):
        with BatchSimulator(
            model, scen.kind, road, nthread=threads, packer=packer, pack_size=pack
        ) as sim:
            results.append(sim.record(designs))
    (a, fa, sa), (b, fb, sb) = results
    assert sa == sb
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(fa, fb)


def test_composed_kind_is_shared_and_adds_its_metrics():
    scen = pothole()
    assert scen.kind is compose(KINDS["quarter_car"], scen.components)  # one per choice
    for name in ("min_tire_load_ratio", "airborne_time_s", "max_abs_damper_force"):
        assert name in scen.kind.metrics
    assert "bump_low" in scen.kind.parameters
    assert "min_tire_load_ratio" not in KINDS["quarter_car"].metrics


def test_damper_curve_extends_its_end_slopes():
    curve = DamperCurve(np.array([-1.0, 0.0, 2.0]), np.array([-10.0, 0.0, 4.0]))
    assert curve.force(np.array(-3.0)) == pytest.approx(-30.0)
    assert curve.force(np.array(5.0)) == pytest.approx(10.0)


def test_shipped_pothole_scenario_matches_the_reference_at_each_speed():
    shipped = config.load(ROOT / "scenarios" / "quarter_car_pothole.yaml")
    designs = [
        {"ks": 15000.0, "bump_low": 500.0, "rebound_low": 12000.0, "bump_stop_clearance": 0.01},
        {"ks": 60000.0, "bump_low": 6000.0, "rebound_low": 1000.0, "bump_stop_clearance": 0.08},
    ]
    assert_matches_reference(shipped, designs)  # at each of its speeds


@pytest.mark.parametrize("combine", ["max", "mean"])
def test_several_speeds_combine_by_definition(combine):
    data = pothole_mapping()
    data["speed"], data["speed_combine"] = [10.0, 15.0, 20.0], combine
    scen = config.from_mapping(data)
    designs = [{"ks": 15000.0}, {"ks": 40000.0}]
    with Evaluator(scen) as ev:
        together = ev.evaluate(designs)
    apart = []
    for speed in (10.0, 15.0, 20.0):
        with Evaluator(scen.at_speed(speed)) as ev:
            apart.append(ev.evaluate(designs).metrics)
    for name, values in together.metrics.items():
        stack = np.array([m[name] for m in apart])
        if combine == "mean":
            expected = stack.mean(axis=0)
        else:  # the worst: the lowest minimum tyre load, the highest of anything else
            expected = stack.min(axis=0) if name.startswith("min_") else stack.max(axis=0)
        np.testing.assert_allclose(values, expected, rtol=1e-12, err_msg=name)
    # the speeds differ: the combination is no copy of one of them
    assert not np.array_equal(apart[0]["airborne_time_s"], apart[2]["airborne_time_s"])


def half_pothole(**design):
    data = copy.deepcopy(HALF_POTHOLE)
    data["design"] = design or {"ks_f": [15000, 80000], "ks_r": [15000, 80000]}
    return config.from_mapping(data)


def test_half_car_axles_match_the_reference():
    scen = half_pothole(
        ks_f=[15000, 80000],
        ks_r=[15000, 80000],
        front_rebound_low=[2000, 9000],
        rear_motion_ratio=[0.6, 1.2],
        front_bump_stop_clearance=[0.0, 0.04],
    )
    designs = [
        {"ks_f": 15000.0, "ks_r": 80000.0, "front_rebound_low": 2000.0,
         "rear_motion_ratio": 0.6, "front_bump_stop_clearance": 0.01},
        {"ks_f": 80000.0, "ks_r": 15000.0, "front_rebound_low": 9000.0,
         "rear_motion_ratio": 1.2, "front_bump_stop_clearance": 0.04},
        {"ks_f": 40000.0, "ks_r": 40000.0, "front_rebound_low": 5000.0,
         "rear_motion_ratio": 0.8, "front_bump_stop_clearance": 0.02},
        {"ks_f": 25000.0, "ks_r": 60000.0, "front_rebound_low": 3000.0,
         "rear_motion_ratio": 1.0, "front_bump_stop_clearance": 0.005},
        {"ks_f": 60000.0, "ks_r": 25000.0, "front_rebound_low": 7000.0,
         "rear_motion_ratio": 0.7, "front_bump_stop_clearance": 0.03},
    ]  # fmt: skip
    assert_matches_reference(scen, designs)


def test_half_car_axle_forces_are_the_component_laws():
    scen = half_pothole()
    model = build_model(scen)
    data = mujoco.MjData(model)
    eq = static_equilibrium(model, data)
    p = scen.parameters()
    front = model.joint("front_suspension")
    rear = model.joint("rear_suspension")
    # the preloaded springs, progressive at the rear, rest at joint coordinate 0 (to a
    # micrometre: the body's static pitch tilts the axes; a linear preload on the
    # progressive spring would leave it millimetres off)
    assert abs(eq.qpos[rear.qposadr[0]]) < 1e-6 and abs(eq.qpos[front.qposadr[0]]) < 1e-6
    chosen = dict(scen.kind.components)
    corner = scen.kind.corners[0]
    fitted = Fitted(chosen["front_"], corner_values(corner, p))
    dampers = [a for a in range(model.nu) if model.actuator(a).name.startswith("front_damper_")]
    for w in (-0.8, -0.05, 0.03, 0.3):  # the joint velocity: a compression rate
        data.qpos[:] = eq.qpos
        data.qvel[:] = 0.0
        data.qvel[front.dofadr[0]] = w
        mujoco.mj_forward(model, data)
        # the damper resists the extension rate -w: a joint force F(-w)
        expected = float(fitted.damper_force(np.array(-w)))
        assert data.actuator_force[dampers].sum() == pytest.approx(expected, rel=1e-12)
    # the rear spring's force at compression d from its unloaded length
    k2 = 3.0e5
    load = p["ms"] * 9.81 * p["a"] / (p["a"] + p["b"])
    rear_fit = Fitted(chosen["rear_"], corner_values(scen.kind.corners[1], p))
    d_s = rear_fit.static_compression(load)
    assert p["ks_r"] * d_s + k2 * d_s**2 == pytest.approx(load, rel=1e-12)


def test_tabulated_stops_match_the_reference():
    table = str(DATA / "elastomer_stop.csv")
    data = pothole_mapping(
        damper=None,
        tire=None,
        bump_stop={"clearance": 0.02, "table": table},
        rebound_stop={"clearance": 0.03, "table": table},
    )
    data["vehicle"]["suspension_damping"] = 2000.0
    data["simulation"]["timestep"] = 0.0000625  # as for the linear stops
    data["design"] = {
        "ks": [15000, 60000],
        "bump_stop_clearance": [0.0, 0.06],
        "rebound_stop_clearance": [0.0, 0.06],
    }
    designs = [
        {"ks": 15000.0, "bump_stop_clearance": 0.01, "rebound_stop_clearance": 0.02},
        {"ks": 60000.0, "bump_stop_clearance": 0.005, "rebound_stop_clearance": 0.005},
        {"ks": 30000.0, "bump_stop_clearance": 0.04, "rebound_stop_clearance": 0.06},
        {"ks": 20000.0, "bump_stop_clearance": 0.02, "rebound_stop_clearance": 0.01},
        {"ks": 45000.0, "bump_stop_clearance": 0.03, "rebound_stop_clearance": 0.03},
    ]
    scen = config.from_mapping(data)
    assert "bump_stop_stiffness" not in scen.kind.parameters
    assert_matches_reference(scen, designs)


def corner_model(axle: str, section: str, spec: dict, design: dict):
    """A quarter car (axle "") or half car with one component section replaced: (the
    scenario, its model, data, equilibrium, the corner and its joint)."""
    data = copy.deepcopy(HALF_POTHOLE) if axle else pothole_mapping()
    data["vehicle"][axle + section] = spec
    data["design"] = design
    scen = config.from_mapping(data)
    model = build_model(scen)
    d = mujoco.MjData(model)
    eq = static_equilibrium(model, d)
    corner = next(c for c in scen.kind.corners if c.prefix == axle)
    return scen, model, d, eq, corner, model.joint(corner.joint)


@pytest.mark.parametrize("axle", ["", "front_"])
def test_tabulated_stop_force_is_its_table(axle):
    table = str(DATA / "elastomer_stop.csv")
    design = {"ks_f": [15000, 80000], "ks_r": [15000, 80000]} if axle else {"ks": [15000, 60000]}
    _, model, d, eq, corner, joint = corner_model(
        axle, "bump_stop", {"clearance": 0.02, "table": table}, design
    )
    stops = [a for a in range(model.nu) if model.actuator(a).name.startswith(f"{axle}bump_stop_")]
    assert stops
    for deflection in (0.0, 0.004, 0.012, 0.03, 0.04):  # beyond contact
        d.qpos[:] = eq.qpos
        # compression from ride height (a preloaded corner's is joint coordinate 0; at
        # rest the half car's body pitch leaves it a few 1e-7 m off): clearance +
        # deflection, along the joint's sign
        ride = 0.0 if corner.preloaded else eq.qpos[joint.qposadr[0]]
        d.qpos[joint.qposadr[0]] = ride - corner.sign * (0.02 + deflection)
        d.qvel[:] = 0.0
        mujoco.mj_forward(model, d)
        along_extension = corner.sign * d.actuator_force[stops].sum()
        x = [0.0, 0.005, 0.010, 0.015, 0.020, 0.025, 0.030]
        f = [0, 300, 900, 2000, 4000, 7500, 13000]
        expected = np.interp(deflection, x, f) + max(deflection - 0.03, 0.0) * 5500 / 0.005
        assert along_extension == pytest.approx(expected, abs=1e-6)


def test_components_round_trip_through_a_log_s_json():
    from suspga.vehicles.components import from_json, to_json

    data = pothole_mapping(
        damper={"kind": "table", "path": str(DATA / "damper_dyno.csv")},
        bump_stop={"clearance": 0.02, "table": str(DATA / "elastomer_stop.csv")},
    )
    scen = config.from_mapping(data)
    back = from_json(to_json(scen.components))
    assert back == scen.components
    assert compose(KINDS["quarter_car"], back) is scen.kind  # hashable: the same kind


def test_comparison_designs_stay_within_the_bounds():
    scen = pothole()  # ks in [15000, 60000]; the report's harder design has ks 120,000
    low = {g.name: g.low for g in scen.genes}
    high = {g.name: g.high for g in scen.genes}
    others = scen.kind.comparison_designs({"ks": 30000.0}, low, high)
    assert others["harder"]["ks"] == 60000.0  # clipped to the bound
    assert others["softer"]["ks"] == 15000.0  # 30000^2 / 60000


def test_the_reference_refuses_an_enveloped_road():
    data = pothole_mapping()
    data["road"]["envelope"] = 0.2
    with pytest.raises(ValueError, match="no envelope"):
        nonlinear_reference.scenario_metrics(config.from_mapping(data), {})


def test_tabulated_spring_matches_the_reference():
    data = pothole_mapping(
        damper=None,
        bump_stop=None,
        rebound_stop=None,
        tire=None,
        spring={"kind": "table", "path": str(DATA / "spring_table.csv")},
    )
    data["simulation"]["timestep"] = 0.000125  # as for the progressive spring
    data["design"] = {"cs": [800, 6000]}
    scen = config.from_mapping(data)
    # ks stands for the table's rate at ride height (its static compression under
    # 400 kg is on the 0.10-0.15 m segment: 50,000 N/m)
    assert scen.parameters()["ks"] == pytest.approx(50000.0)
    designs = [{"cs": c} for c in (800.0, 1500.0, 2500.0, 4000.0, 6000.0)]
    assert_matches_reference(scen, designs)


@pytest.mark.parametrize("axle", ["", "rear_"])
def test_tabulated_spring_force_is_its_table(axle):
    table = str(DATA / "spring_table.csv")
    design = {"ks_f": [15000, 80000]} if axle else {"knee": [0.05, 0.15]}  # no ks: the table
    scen, model, d, eq, corner, joint = corner_model(
        axle, "spring", {"kind": "table", "path": table}, design
    )
    p = scen.parameters()
    load = corner.static_load(p)
    fitted = Fitted(dict(scen.kind.components)[axle], corner_values(corner, p))
    d_s = fitted.static_compression(load)
    assert float(np.interp(d_s, [0, 0.05, 0.1, 0.15, 0.2], [0, 1500, 3000, 5500, 10000])) == (
        pytest.approx(load, rel=1e-12)
    )
    springs = [a for a in range(model.nu) if model.actuator(a).name.startswith(f"{axle}spring_")]
    assert springs and model.jnt_stiffness[joint.id] == 0.0
    # free length: where the compression is 0 (a preloaded corner rests at q = 0)
    free = corner.sign * d_s if corner.preloaded else 0.0
    for compression in (-0.02, 0.0, 0.03, 0.12, 0.25):
        d.qpos[:] = eq.qpos
        d.qpos[joint.qposadr[0]] = free - corner.sign * compression
        d.qvel[:] = 0.0
        mujoco.mj_forward(model, d)
        along_extension = corner.sign * d.actuator_force[springs].sum()
        x, f = [0, 0.05, 0.1, 0.15, 0.2], [0, 1500, 3000, 5500, 10000]
        expected = 0.0 if compression <= 0 else float(np.interp(compression, x, f))
        expected += max(compression - 0.2, 0.0) * 4500 / 0.05
        assert along_extension == pytest.approx(expected, abs=1e-6)


def _full_car_with_every_part() -> dict:
    """The shipped full car with a table damper, both stops (one a table) and a lift-off
    tyre at every corner, over a bump under the left wheels."""
    data = yaml.safe_load((ROOT / "scenarios" / "full_car_iso.yaml").read_text())
    damper = str(DATA / "damper_dyno.csv")
    stop = str(DATA / "elastomer_stop.csv")
    for corner in ("front_left", "front_right", "rear_left", "rear_right"):
        data["vehicle"] |= {
            f"{corner}_damper": {"kind": "table", "path": damper},
            f"{corner}_bump_stop": {"clearance": 0.02, "table": stop},
            f"{corner}_rebound_stop": {"clearance": 0.03, "stiffness": 200000.0},
            f"{corner}_tire": {"lift_off": True},
        }
    data["road"] = {
        "kind": "two_track",
        "left": {"kind": "event", "length": 12.0,
                 "events": [{"shape": "half_sine", "start": 2.0, "length": 0.5, "height": 0.07}]},
        "right": "flat",
    }  # fmt: skip
    data["speed"] = 10.0
    data["simulation"]["duration"] = 0.6  # past the bump
    data["design"] = {k: v for k, v in data["design"].items() if not k.startswith("cs")}
    for key in ("algorithm", "objectives", "constraints", "nsga2"):  # a GA run: short
        data.pop(key)
    return data


@pytest.mark.parametrize(
    "source", ["quarter_car_pothole.yaml", "half_car_dampers.yaml", "full car, every part"]
)
def test_every_logged_damper_force_is_its_law_on_the_logged_velocity(source, tmp_path):
    """The log's damper force of every corner, what MuJoCo applied (read on the
    damper's own tendon: on the joint it would add the stops, the spring and, where the
    wheel hangs from the body, the tyre), equals the damper's law evaluated on the
    logged suspension velocity."""
    if source.endswith(".yaml"):
        data = yaml.safe_load((ROOT / "scenarios" / source).read_text())
        base = ROOT / "scenarios"
    else:
        data, base = _full_car_with_every_part(), ROOT
    if source == "half_car_dampers.yaml":  # its ISO road works the dampers at once
        data["simulation"]["duration"] = 1.2
    if isinstance(data["speed"], list):
        data["speed"], data["speed_combine"] = data["speed"][0], None
        data = {k: v for k, v in data.items() if v is not None}
    scen = suspga.load(data, base_dir=base)
    log = tmp_path / "run.mcap"
    result = suspga.optimize(scen, generations=1, population=4, log=log)
    record = suspga.read_log(log)
    best = record.responses["best"]
    params = scen.parameters(result.best)
    checked = 0
    for corner, chosen in scen.kind.fitted():
        fitted = Fitted(chosen, corner_values(corner, params))
        p = corner.prefix
        velocity = best[f"{p}susp_vel"]
        if chosen.damper != "linear":
            law = fitted.damper_force(velocity)
            np.testing.assert_allclose(best[f"{p}damper_force"], law, rtol=1e-9, atol=1e-6)
            assert np.max(np.abs(law)) > 100.0  # the damper worked
            checked += 1
    assert checked == len(scen.kind.fitted()) >= 1
