"""The full car: MuJoCo against the exact 7-DOF linear car (a two-track ISO road and
one bump under one wheel), its reductions (identical paths -> the half car; a very
stiff anti-roll bar -> the analytic roll stiffness), body modes against MuJoCo's own
linearisation, and a logged, reported NSGA-II run."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga import config
from suspga.errors import InputError
from suspga.log.reader import read_log
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model
from suspga.vehicles import KINDS
from suspga.vehicles.full_car import CORNER_NAMES, body_modes_hz, roll_stiffness
from tests.conftest import (
    ROOT,
    assert_layout_fits,
    assert_png,
    linearised_frequencies_hz,
    optimize_and_report,
    replay_factor,
    worst_against_exact,
)

TOL = 0.005  # 0.5 %
SHIPPED = yaml.safe_load((ROOT / "scenarios" / "full_car_iso.yaml").read_text())

# over the shipped bounds: soft/hard, under/over-damped, front/rear unlike, bars off/on
FULL_SPREAD = [
    {"ks_f": 10000.0, "cs_f": 500.0, "ks_r": 10000.0, "cs_r": 500.0, "karb_f": 0.0, "karb_r": 0.0},
    {"ks_f": 40000.0, "cs_f": 4000.0, "ks_r": 40000.0, "cs_r": 4000.0,
     "karb_f": 40000.0, "karb_r": 20000.0},
    {"ks_f": 10000.0, "cs_f": 4000.0, "ks_r": 40000.0, "cs_r": 500.0,
     "karb_f": 40000.0, "karb_r": 0.0},
    {"ks_f": 40000.0, "cs_f": 500.0, "ks_r": 10000.0, "cs_r": 4000.0,
     "karb_f": 0.0, "karb_r": 20000.0},
    {"ks_f": 22000.0, "cs_f": 1800.0, "ks_r": 20000.0, "cs_r": 1600.0,
     "karb_f": 15000.0, "karb_r": 6000.0},
]  # fmt: skip


def full_mapping(**sections: object) -> dict:
    """The shipped full-car study, short and single-objective, sections replaced."""
    data = copy.deepcopy(SHIPPED)
    for key in ("objectives", "constraints", "nsga2"):
        data.pop(key)
    data["algorithm"] = "ga"
    data["objective"] = {"kind": "metric", "metric": "wk_rms_seat_accel"}
    data["road"] = {**data["road"], "length": 60.0}
    data.update(sections)
    return data


ONE_BUMP = {
    "kind": "two_track",
    "left": {
        "kind": "event",
        "length": 30.0,
        "events": [{"shape": "half_sine", "start": 5.0, "length": 0.6, "height": 0.03}],
    },
    "right": "flat",
}


def test_per_axle_parameters_set_both_wheels_and_the_track_both_sides():
    scen = config.from_mapping(full_mapping())
    model = build_model(scen, {"ks_f": 31000.0, "karb_r": 7000.0})
    for side in ("left", "right"):
        assert model.jnt_stiffness[model.joint(f"front_{side}_suspension").id] == 31000.0
    assert model.tendon_stiffness[model.tendon("rear_anti_roll_bar").id] == 7000.0
    p = scen.parameters()
    y = {c: model.body_pos[model.body(f"{c}_unsprung").id][1] for c in CORNER_NAMES}
    assert y["front_left"] == pytest.approx(p["tf"] / 2) and y["front_right"] == -y["front_left"]


def test_two_track_iso_road_metrics_match_exact_full_car():
    worst = worst_against_exact(config.from_mapping(full_mapping()), FULL_SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_one_bump_under_one_wheel_matches_exact_full_car():
    scen = config.from_mapping(full_mapping(road=ONE_BUMP, speed=10.0))
    worst = worst_against_exact(scen, FULL_SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"
    with Evaluator(scen) as ev:
        m = ev.evaluate(FULL_SPREAD[-1:]).row(0)
    # the bump lifts the left side: the body rolls and the load moves across both axles
    assert m["max_abs_roll"] > 1e-3
    assert m["max_abs_front_left_travel"] > 2 * m["max_abs_front_right_travel"]


def test_left_and_right_tyres_run_their_own_paths_rear_delayed():
    scen = config.from_mapping(full_mapping(road=ONE_BUMP, speed=10.0))
    p = scen.parameters()
    left, right = scen.road_input(track="left"), scen.road_input(track="right")
    rear_left = scen.road_input(p["a"] + p["b"], "left")
    assert np.max(left.elevation_m) == pytest.approx(0.03, rel=1e-3)
    assert np.all(right.elevation_m == 0.0)
    lag = round((p["a"] + p["b"]) / scen.speed_mps / scen.simulation.timestep_s)
    np.testing.assert_allclose(rear_left.elevation_m[lag:], left.elevation_m[:-lag], atol=1e-12)


def half_twin(full: dict, p: dict) -> dict:
    """The half-car scenario whose axles lump the full car's two wheels."""
    vehicle = {
        "model": "half_car",
        "sprung_mass": p["ms"],
        "pitch_inertia": p["iy"],
        "cg_to_front": p["a"],
        "cg_to_rear": p["b"],
        "seat_position": p["xs"],
        **{
            f"{axle}_{name}": 2 * p[f"{short}_{axle[0]}"]
            for axle in ("front", "rear")
            for name, short in (
                ("unsprung_mass", "mus"), ("tire_stiffness", "kt"), ("tire_damping", "ct")
            )
        },
    }  # fmt: skip
    design = {g: [1000.0, 200000.0] for g in ("ks_f", "cs_f", "ks_r", "cs_r")}
    return {**full, "vehicle": vehicle, "design": design}


@pytest.mark.parametrize(
    "road",
    [
        {"kind": "iso8608", "class": "C", "length": 60.0, "spacing": 0.25, "seed": 3},
        {"kind": "iso8608", "class": "B", "length": 60.0, "spacing": 0.25, "seed": 5,
         "tracks": {"width": 1.56, "coherence": "identical"}},
    ],
    ids=["one-track road", "identical two-track pair"],
)  # fmt: skip
def test_identical_paths_give_the_half_car(road):
    data = full_mapping(road=road)
    data["vehicle"]["seat_lateral_position"] = 0.0
    full = config.from_mapping(data)
    designs = FULL_SPREAD[:3]
    with Evaluator(full) as ev:
        f = ev.evaluate(designs)
    half = config.from_mapping(half_twin(data, full.parameters()))
    twins = [{k: 2 * d[k] for k in ("ks_f", "cs_f", "ks_r", "cs_r")} for d in designs]
    with Evaluator(half) as ev:
        h = ev.evaluate(twins)
    pairs = {
        "wk_rms_seat_accel": "wk_rms_seat_accel",
        "max_abs_seat_accel": "max_abs_seat_accel",
        "rms_heave_accel": "rms_heave_accel",
        "max_abs_pitch": "max_abs_pitch",
        "rms_pitch_accel": "rms_pitch_accel",
        "max_abs_front_left_travel": "max_abs_front_travel",
        "rms_rear_right_travel": "rms_rear_travel",
        "rms_front_right_dynamic_tire_load_ratio": "rms_front_dynamic_tire_load_ratio",
        "rms_rear_left_dynamic_tire_load_ratio": "rms_rear_dynamic_tire_load_ratio",
        "body_freq_hz": "body_freq_hz",
        "pitch_freq_hz": "pitch_freq_hz",
    }
    for fm_, hm in pairs.items():
        np.testing.assert_allclose(f.metrics[fm_], h.metrics[hm], rtol=TOL, err_msg=fm_)
    # no roll and no load transfer, to round-off
    assert np.max(f.metrics["max_abs_roll"]) < 1e-12
    assert np.max(f.metrics["max_abs_front_load_transfer"]) < 1e-9


@pytest.mark.parametrize("bar", [2.0e4, 1.0e8], ids=["moderate bar", "very stiff bar"])
def test_one_raised_wheel_rolls_the_body_by_the_analytic_roll_stiffness(bar):
    # the front-left wheel on a plate h high (a quasi-static one-sided bump): the front
    # axle takes a road roll h/t; the body rolls K_f/(K_f + K_r) of it, K the axles'
    # roll stiffnesses (springs and bar in series with the tyres); the front tyres carry
    # the roll moment K_r phi as a load difference 2 K_r phi / t
    scen = config.from_mapping(full_mapping())
    design = {"ks_f": 25000.0, "cs_f": 2000.0, "ks_r": 22000.0, "cs_r": 1800.0,
              "karb_f": bar, "karb_r": 8000.0}  # fmt: skip
    p = scen.parameters(design)
    model = build_model(scen, design)
    h = 0.01
    ctrl = np.zeros(model.nu)
    ctrl[model.actuator("tire_front_left").id] = p["kt_f"] * h
    rest = static_equilibrium(model)
    raised = static_equilibrium(model, ctrl=ctrl)
    roll = raised.qpos[model.joint("roll").qposadr[0]]
    k_f, k_r = (roll_stiffness(p, axle, tyres=True) for axle in ("front", "rear"))
    assert roll == pytest.approx(k_f / (k_f + k_r) * h / p["tf"], rel=TOL)
    if bar > 1e7:  # the bar locks the axle: its roll stiffness is the tyres' alone
        assert k_f == pytest.approx(p["kt_f"] * p["tf"] ** 2 / 2, rel=TOL)
    change = raised.actuator_forces_n - rest.actuator_forces_n
    tyre = {c: change[model.actuator(f"tire_{c}").id] for c in CORNER_NAMES}
    # the rear axle resists the body's roll, the front tyres carry that moment back
    moment = k_r * roll
    assert tyre["rear_left"] - tyre["rear_right"] == pytest.approx(-2 * moment / p["tr"], rel=TOL)
    assert tyre["front_left"] - tyre["front_right"] == pytest.approx(2 * moment / p["tf"], rel=TOL)


def test_roll_gradient_is_the_cornering_roll_per_g():
    # by hand: per axle springs ks t^2/2 + bar karb t^2 in series with tyres kt t^2/2;
    # phi per g = ms g hr / (K_f + K_r - ms g hr)
    scen = config.from_mapping(full_mapping())
    design = {"ks_f": 25000.0, "cs_f": 2000.0, "ks_r": 20000.0, "cs_r": 1800.0,
              "karb_f": 10000.0, "karb_r": 0.0}  # fmt: skip
    t2 = 1.56**2
    front = 1 / (1 / (25000 * t2 / 2 + 10000 * t2) + 1 / (200000 * t2 / 2))
    rear = 1 / (1 / (20000 * t2 / 2) + 1 / (200000 * t2 / 2))
    moment = 1400 * 9.81 * 0.5
    with Evaluator(scen) as ev:
        m = ev.evaluate([design, {**design, "karb_f": 30000.0}])
    gradient = m.metrics["roll_gradient_rad_per_g"]
    assert gradient[0] == pytest.approx(moment / (front + rear - moment), rel=1e-12)
    assert gradient[1] < gradient[0]  # a stiffer bar holds the body flatter


def test_body_modes_match_mujoco_linearisation():
    scen = config.from_mapping(full_mapping())
    undamped = {f"{n}_{s}": 0.0 for n in ("cs", "ct") for s in "fr"}
    for design in FULL_SPREAD:
        p = {**scen.parameters(design), **undamped}
        heave, pitch, roll = body_modes_hz([p], "modal")
        np.testing.assert_allclose(
            np.sort([heave[0], pitch[0], roll[0]]),
            linearised_frequencies_hz(scen, p)[:3],
            rtol=TOL,
        )
        # the roll mode is the body on its axles' roll stiffness, wheels nearly still
        assert body_modes_hz([p], "ride_rate")[2][0] == pytest.approx(roll[0], rel=0.05)


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"design": {"karb_f": [-1.0, 100.0]}}, "design.karb_f"),
        ({"design": {"ks": [1, 2]}}, "design.ks"),
        ({"road": {**ONE_BUMP, "right": 3}}, "road.right"),
        ({"road": {**ONE_BUMP, "left": "flat"}}, "road.left"),
        ({"road": {"kind": "iso8608", "class": "B", "length": 50.0,
                   "tracks": {"width": 1.5, "coherence": "random"}}}, "road.tracks.coherence"),
        ({"road": {"kind": "iso8608", "class": "B", "length": 50.0,
                   "tracks": {"width": 15.0}}}, "road.tracks.width"),
    ],
)  # fmt: skip
def test_full_car_bad_input_names_the_key(change, key):
    data = full_mapping()
    data.update(change)
    with pytest.raises(InputError) as info:
        config.from_mapping(data, file="full.yaml")
    assert info.value.key == key


def test_nsga2_full_car_run_is_logged_replayed_and_reported(tmp_path):
    data = copy.deepcopy(SHIPPED)
    data["road"] = {**data["road"], "length": 40.0}
    data["nsga2"] = {"population": 8, "generations": 2, "seed": 2}
    payload, log, summary = optimize_and_report(tmp_path, data)
    assert payload["front"], "an empty front"
    figures = {Path(f).name for f in summary["figures"]}
    plots = {f"{p.key}.png" for p in KINDS["full_car"].plots}
    assert {"pareto_front.png", *plots} <= figures
    for figure in summary["figures"]:
        assert_png(Path(figure))
    layout = assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
    assert {f"Plot!{p.key}" for p in KINDS["full_car"].plots} <= set(layout["configById"])
    # the 3D replay: the body rolls as the logged roll, four wheels at their corners,
    # one road line per wheel path
    with log.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        messages = list(reader.iter_decoded_messages(topics=["/tf", "/scene/static"]))
    frames = [m for _, ch, _, m in messages if ch.topic == "/tf"]
    static = next(m for _, ch, _, m in messages if ch.topic == "/scene/static")
    assert {"road_left", "road_right"} <= {e.id for e in static.entities}
    factor = replay_factor(static)
    run = read_log(log)
    best = next(iter(run.responses.values()))
    p = config.from_mapping(data).parameters()
    for k in (0, 40, 80):
        tf = {t.child_frame_id: t for t in frames[k].transforms}
        assert {"body", *(f"{c}_wheel" for c in CORNER_NAMES)} <= set(tf)
        roll = factor * np.interp(k / 50.0, best["t"], best["roll"])
        pitch = factor * np.interp(k / 50.0, best["t"], best["pitch"])
        q = tf["body"].rotation
        assert 2 * np.arcsin(q.x / np.cos(pitch / 2)) == pytest.approx(roll, abs=1e-9)
        assert tf["front_left_wheel"].translation.y == pytest.approx(p["tf"] / 2)
        assert tf["rear_right_wheel"].translation.y == pytest.approx(-p["tr"] / 2)


NONLINEAR_CORNER = {
    "damper": {"kind": "bilinear", "bump_low": 2500.0, "bump_high": 900.0,
               "rebound_low": 4000.0, "rebound_high": 1500.0, "knee": 0.1},
    "bump_stop": {"clearance": 0.03, "stiffness": 300000.0},
    "rebound_stop": {"clearance": 0.05, "stiffness": 300000.0},
    "tire": {"lift_off": True},
}  # fmt: skip


def test_nonlinear_corners_match_the_scipy_reference():
    # every corner with a bilinear damper, both stops and a tyre that lifts, over a
    # 7 cm bump under the left wheels only: the left tyres leave the road, the stops hit
    vehicle = dict(SHIPPED["vehicle"])
    for corner in CORNER_NAMES:
        vehicle |= {f"{corner}_{section}": v for section, v in NONLINEAR_CORNER.items()}
    road = {
        "kind": "two_track",
        "left": {"kind": "event", "length": 12.0,
                 "events": [{"shape": "half_sine", "start": 2.0, "length": 0.5, "height": 0.07}]},
        "right": "flat",
    }  # fmt: skip
    data = full_mapping(
        vehicle=vehicle, road=road, speed=10.0,
        simulation={"timestep": 0.00025, "integrator": "euler"},
    )  # fmt: skip
    data["design"] = {k: v for k, v in data["design"].items() if not k.startswith("cs")}
    scen = config.from_mapping(data)
    assert len(scen.kind.components) == 4
    designs = [{k: v for k, v in d.items() if not k.startswith("cs")} for d in FULL_SPREAD]
    worst = worst_against_exact(scen, designs)  # the scipy reference, for components
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"disagreements above the tolerance: {bad}"
    with Evaluator(scen) as ev:
        m = ev.evaluate(designs)
    assert np.all(m.metrics["front_left_airborne_time_s"] > 0.01)
    assert np.all(m.metrics["front_right_airborne_time_s"] == 0.0)
    assert np.all(m.metrics["rear_left_bump_stop_time_s"] > 0.01)


def test_the_nonlinear_reference_with_linear_parts_is_the_exact_solution():
    from suspga.reference import nonlinear as nr

    scen = config.from_mapping(full_mapping(road=ONE_BUMP, speed=10.0))
    design = FULL_SPREAD[4]
    reference = nr.scenario_metrics(scen, design)
    p = [scen.parameters(design)]
    exact = scen.kind.ride_metrics(scen.kind.exact(p, scen.road_input), p)
    for name, value in exact.items():
        assert reference[name] == pytest.approx(value[0], rel=1e-3, abs=1e-12), name
