"""The half car: MuJoCo against the exact linear half car, the decoupled case
against two quarter cars, body modes against MuJoCo's own linearisation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga import config
from suspga.errors import InputError
from suspga.log.reader import read_log
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model
from suspga.vehicles import KINDS
from suspga.vehicles.half_car import body_modes_hz
from tests.conftest import (
    HALF,
    HALF_SPREAD,
    assert_layout_fits,
    assert_png,
    half_mapping,
    linearised_frequencies_hz,
    optimize_and_report,
    replay_factor,
    sine_mapping,
    worst_against_exact,
)

TOL = 0.005  # 0.5 %


def test_scenario_reads_the_half_car_kind():
    scen = config.from_mapping(half_mapping())
    assert scen.kind is KINDS["half_car"]
    assert scen.parameters()["xs"] == 0.4
    assert scen.objective.kind == "metric"
    assert scen.objective.metric == "wk_rms_seat_accel"


def test_sine_road_metrics_match_exact_half_car():
    worst = worst_against_exact(config.from_mapping(half_mapping()), HALF_SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_rough_road_metrics_match_exact_half_car():
    # ISO 8608 class B at 0.1 m spacing (content to 200 Hz at 20 m/s): the tyre loads
    # need 0.25 ms to be inside 0.5 % (1 ms: 1.1 %, 0.5 ms: 0.53 %; first order in dt).
    # The measured Sorel profile is rougher (IRI 3.3 m/km: pitch 0.02 rad, travel 6 cm)
    # and MuJoCo's exact rigid-body geometry then departs from the small-angle
    # reference by up to 0.8 % in peak pitch at any dt (docs/design.md).
    data = half_mapping(
        road={"kind": "iso8608", "class": "B", "length": 200.0, "spacing": 0.1, "seed": 7},
        simulation={"timestep": 0.00025},
    )
    worst = worst_against_exact(config.from_mapping(data), HALF_SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_rk4_on_the_step_mean_of_the_road_is_second_order():
    # the rough road above under RK4, which replays the road's mean over each step
    # (sim.rollout): halving dt quarters the worst error (the held sample halves it),
    # the tyre loads read at the samples included
    worst = {}
    for timestep in (0.002, 0.001):
        data = half_mapping(
            road={"kind": "iso8608", "class": "B", "length": 200.0, "spacing": 0.1, "seed": 7},
            simulation={"timestep": timestep, "integrator": "rk4"},
        )
        errors = worst_against_exact(config.from_mapping(data), HALF_SPREAD)
        worst[timestep] = {k: v for k, v in errors.items() if not k.endswith("_jerk")}
    bad = {k: v for k, v in worst[0.001].items() if v > TOL}
    assert not bad, f"relative errors above 0.5 % at 1 ms: {bad}"
    coarse, fine = max(worst[0.002].values()), max(worst[0.001].values())
    assert coarse / fine > 3.0, (coarse, fine)


def test_rear_wheel_replays_the_front_road_delayed():
    scen = config.from_mapping(half_mapping())
    p = scen.parameters()
    front, rear = scen.road_input(), scen.road_input(p["a"] + p["b"])
    lag = round((p["a"] + p["b"]) / scen.speed_mps / scen.simulation.timestep_s)
    np.testing.assert_allclose(rear.elevation_m[lag:], front.elevation_m[:-lag], atol=1e-12)
    assert np.all(rear.elevation_m[:lag] == 0.0)


def test_symmetric_decoupled_half_car_is_two_quarter_cars():
    # dynamic index iy / (ms a b) = 1: the axles do not feel each other (Olley); each
    # end is a quarter car carrying its share ms b/L or ms a/L of the body
    a, b, ms = 1.35, 1.35, 1200.0
    veh = {
        "model": "half_car",
        "sprung_mass": ms,
        "pitch_inertia": ms * a * b,
        "cg_to_front": a,
        "cg_to_rear": b,
        "front_unsprung_mass": 45.0,
        "rear_unsprung_mass": 45.0,
        "front_tire_stiffness": 200000.0,
        "rear_tire_stiffness": 200000.0,
        "front_tire_damping": 300.0,
        "rear_tire_damping": 300.0,
    }
    design = {"ks_f": 30000.0, "cs_f": 2500.0, "ks_r": 30000.0, "cs_r": 2500.0}
    quarter = config.from_mapping(
        sine_mapping(
            vehicle={
                "model": "quarter_car",
                "sprung_mass": ms * b / (a + b),
                "unsprung_mass": 45.0,
                "tire_stiffness": 200000.0,
                "tire_damping": 300.0,
            },
            road=HALF["road"],
            speed=HALF["speed"],
            simulation={"timestep": 0.0005},
            design={"ks": [10000, 90000], "cs": [500, 9000]},
        )
    )
    with Evaluator(quarter) as ev:
        q = ev.evaluate([{"ks": 30000.0, "cs": 2500.0}]).row(0)
    for seat, end in ((a, "front"), (-b, "rear")):
        half = config.from_mapping(
            half_mapping(vehicle={**veh, "seat_position": seat}, design=HALF["design"])
        )
        with Evaluator(half) as ev:
            h = ev.evaluate([design]).row(0)
        # the rear end runs the same road (a + b)/v s later, so it sees less of it in the
        # same run: its peaks match the quarter car's, its averages cover a shorter road
        pairs = {
            "max_abs_seat_accel": "max_abs_body_accel",
            f"max_abs_{end}_travel": "max_abs_susp_travel",
        }
        if end == "front":
            pairs |= {
                "rms_seat_accel": "rms_body_accel",
                "wk_rms_seat_accel": "wk_rms_body_accel",
                f"rms_{end}_travel": "rms_susp_travel",
                f"rms_{end}_dynamic_tire_load_ratio": "rms_dynamic_tire_load_ratio",
            }
        for hm, qm in pairs.items():
            assert h[hm] == pytest.approx(q[qm], rel=TOL), (end, hm)


def test_body_modes_match_mujoco_linearisation():
    scen = config.from_mapping(half_mapping())
    for design in HALF_SPREAD:
        p = scen.parameters(design)
        undamped = {**p, "cs_f": 0.0, "cs_r": 0.0, "ct_f": 0.0, "ct_r": 0.0}
        bounce, pitch = body_modes_hz([p], "modal")
        np.testing.assert_allclose(
            np.sort([bounce[0], pitch[0]]),
            linearised_frequencies_hz(scen, undamped)[:2],
            rtol=TOL,
        )


def test_uncoupled_springs_give_textbook_frequencies():
    # ks_f a = ks_r b: no stiffness coupling, so bounce and pitch are separate
    p = {"ms": 1200.0, "iy": 1800.0, "a": 1.2, "b": 1.5, "ks_f": 50000.0, "ks_r": 40000.0}
    bounce, pitch = body_modes_hz([p], "spring")
    assert bounce[0] == pytest.approx(np.sqrt(90000.0 / 1200.0) / (2 * np.pi), rel=1e-12)
    expected = np.sqrt((50000.0 * 1.2**2 + 40000.0 * 1.5**2) / 1800.0) / (2 * np.pi)
    assert pitch[0] == pytest.approx(expected, rel=1e-12)


def test_rest_is_level_at_design_ride_height():
    scen = config.from_mapping(half_mapping())
    eq = static_equilibrium(build_model(scen))
    # suspension joints (wheels level with the CG) at zero, whatever the springs
    assert np.max(np.abs(eq.qpos[2:])) < 1e-6  # m; the tyres' unequal sag pitches it a little
    p = scen.parameters()
    g = 9.81
    total = (p["ms"] + p["mus_f"] + p["mus_r"]) * g
    assert eq.actuator_forces_n.sum() == pytest.approx(total, rel=1e-9)
    front = (p["ms"] * p["b"] / (p["a"] + p["b"]) + p["mus_f"]) * g
    assert eq.actuator_forces_n[0] == pytest.approx(front, rel=1e-9)


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"objective": {"kind": "paper"}}, "objective.kind"),
        ({"vehicle": {"model": "half_car", "unsprung_mass": 40.0}}, "vehicle.unsprung_mass"),
        ({"design": {"ks": [1, 2]}}, "design.ks"),
        ({"vehicle": {"model": "half_car", "cg_to_front": -1.0}}, "vehicle.cg_to_front"),
        ({"objective": {"kind": "metric", "metric": "max_abs_body_accel"}}, "objective.metric"),
    ],
)
def test_half_car_bad_input_names_the_key(change, key):
    with pytest.raises(InputError) as info:
        config.from_mapping(half_mapping(**change), file="half.yaml")
    assert info.value.key == key


def test_any_named_parameter_is_a_gene_wheelbase_and_seat_included():
    # a and xs as genes: each design gets its own rear-wheel delay and seat point
    data = half_mapping(
        design={
            "ks_f": [15000, 80000],
            "cs_f": [1000, 8000],
            "ks_r": 30000.0,
            "cs_r": 2500.0,
            "a": [0.9, 1.6],
            "xs": [-1.0, 1.0],
        }
    )
    scen = config.from_mapping(data)
    assert [g.name for g in scen.genes] == ["ks_f", "cs_f", "a", "xs"]
    designs = [
        {"ks_f": 20000.0, "cs_f": 1500.0, "a": 0.9, "xs": -1.0},
        {"ks_f": 70000.0, "cs_f": 6000.0, "a": 1.6, "xs": 1.0},
        {"ks_f": 40000.0, "cs_f": 3000.0, "a": 1.25, "xs": 0.0},
    ]
    worst = worst_against_exact(scen, designs)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_ga_optimises_a_half_car_and_reports_it(tmp_path):
    data = half_mapping(ga={"population": 6, "generations": 2, "seed": 4})
    data["road"]["length"] = 60.0
    payload, log, summary = optimize_and_report(tmp_path, data)
    assert set(payload["best"]) == {"ks_f", "cs_f", "ks_r", "cs_r"}
    assert payload["objective"] == payload["metrics"]["wk_rms_seat_accel"]
    figures = summary["figures"]
    # the GA's convergence, then one figure per entry of the kind's plot table
    plots = {f"{p.key}.png" for p in KINDS["half_car"].plots}
    assert {Path(f).name for f in figures} == {"fig6_7_convergence.png", *plots}
    for figure in figures:
        assert_png(Path(figure))
    layout = assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
    assert {f"Plot!{p.key}" for p in KINDS["half_car"].plots} <= set(layout["configById"])
    # the 3D replay: the body pitches as the logged pitch, the rear wheel a + b behind
    with log.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        messages = list(reader.iter_decoded_messages(topics=["/tf", "/scene/static"]))
    frames = [m for _, ch, _, m in messages if ch.topic == "/tf"]
    factor = replay_factor(next(m for _, ch, _, m in messages if ch.topic == "/scene/static"))
    best = read_log(log).responses["best"]
    p = config.from_mapping(data).parameters(payload["best"])
    assert len(frames) == 50 * 3 + 1  # 3 s at 50 Hz, both ends
    for k in (0, 60, 150):
        tf = {t.child_frame_id: t for t in frames[k].transforms}
        assert set(tf) == {"body", "front_wheel", "rear_wheel", "ground"}
        pitch = np.interp(k / 50.0, best["t"], best["pitch"])  # the log keeps 200 Hz
        assert 2 * np.arcsin(tf["body"].rotation.y) == pytest.approx(factor * pitch, abs=1e-9)
        gap = tf["front_wheel"].translation.x - tf["rear_wheel"].translation.x
        assert gap == pytest.approx(p["a"] + p["b"], rel=1e-12)
