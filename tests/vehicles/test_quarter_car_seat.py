"""The quarter car with a driver seat, the kind added as one module: MuJoCo against
its exact linear reference, its reductions and modes, and the whole tool chain
(simulate, GA and NSGA-II, log, Foxglove replay and layout, report)."""

from __future__ import annotations

import copy
from pathlib import Path

import mujoco
import numpy as np
import pytest
import scipy.linalg
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga import config
from suspga.log.reader import read_log
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, write_parameters
from suspga.vehicles import KINDS
from tests.conftest import (
    ROOT,
    assert_layout_fits,
    assert_png,
    optimize_and_report,
    replay_factor,
    sine_mapping,
    worst_against_exact,
)

TOL = 0.005  # 0.5 %
SHIPPED = ROOT / "scenarios" / "quarter_car_seat.yaml"
VEHICLE = {
    "model": "quarter_car_seat",
    "sprung_mass": 350.0,
    "unsprung_mass": 40.0,
    "tire_stiffness": 200000.0,
    "tire_damping": 150.0,
    "seat_mass": 75.0,
}
DESIGN = {
    "ks": [12000, 60000],
    "cs": [500, 5000],
    "ks_seat": [20000, 150000],
    "cs_seat": [200, 3000],
}
# corners of the 4-D box (soft and hard suspension under soft and hard cushions) and a middle
SPREAD = [
    {"ks": 12000.0, "cs": 500.0, "ks_seat": 20000.0, "cs_seat": 200.0},
    {"ks": 60000.0, "cs": 5000.0, "ks_seat": 150000.0, "cs_seat": 3000.0},
    {"ks": 12000.0, "cs": 5000.0, "ks_seat": 150000.0, "cs_seat": 200.0},
    {"ks": 60000.0, "cs": 500.0, "ks_seat": 20000.0, "cs_seat": 3000.0},
    {"ks": 30000.0, "cs": 2000.0, "ks_seat": 60000.0, "cs_seat": 1200.0},
]


def seat_mapping(**sections: object) -> dict:
    """The seat car on the quarter-car test sine road (1 Hz at 24.4 m/s), smooth start."""
    data = sine_mapping(
        name="test-seat",
        vehicle=copy.deepcopy(VEHICLE),
        design=copy.deepcopy(DESIGN),
        road__start="one_minus_cos",
        road__amplitude=0.02,
        road__length=122.0,
    )
    data.update(sections)
    return data


def test_scenario_reads_the_seat_kind_and_its_genes():
    scen = config.from_mapping(seat_mapping())
    assert scen.kind is KINDS["quarter_car_seat"]
    assert [g.name for g in scen.genes] == ["ks", "cs", "ks_seat", "cs_seat"]
    assert scen.objective.kind == "paper"  # it has every metric the report's objective needs
    assert scen.parameters()["m_seat"] == 75.0


def test_sine_road_metrics_match_the_exact_seat_car():
    worst = worst_against_exact(config.from_mapping(seat_mapping()), SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_shipped_scenario_matches_the_exact_seat_car_on_its_iso_road():
    worst = worst_against_exact(config.load(SHIPPED), SPREAD)
    bad = {k: v for k, v in worst.items() if v > TOL}
    assert not bad, f"relative errors above 0.5 %: {bad}"


def test_rest_matches_the_hand_solution():
    scen = config.from_mapping(seat_mapping())
    p = scen.parameters(SPREAD[4])
    eq = static_equilibrium(build_model(scen, SPREAD[4]))
    g = 9.81
    # the tyre carries everything, the suspension the body and the seat, the cushion the seat
    wheel = -(p["ms"] + p["mus"] + p["m_seat"]) * g / p["kt"]
    suspension = -(p["ms"] + p["m_seat"]) * g / p["ks"]
    cushion = -p["m_seat"] * g / p["ks_seat"]
    np.testing.assert_allclose(eq.qpos, [wheel, suspension, cushion], rtol=1e-9)
    assert eq.actuator_forces_n.sum() == pytest.approx(
        (p["ms"] + p["mus"] + p["m_seat"]) * g, rel=1e-9
    )


def test_modes_equal_the_linearised_mujoco_model():
    """The undamped model's three eigenfrequencies from MuJoCo's own linearisation equal
    those of the reference's (M, K); the seat frequency metric is the cushion's own."""
    scen = config.from_mapping(seat_mapping(simulation={"timestep": 1e-5}))
    for design in SPREAD:
        p = scen.parameters({**design, "cs": 0.0, "cs_seat": 0.0, "ct": 0.0})
        model = build_model(scen)
        write_parameters(model, scen.kind, p)
        data = mujoco.MjData(model)
        data.qpos[:] = static_equilibrium(model).qpos
        mujoco.mj_forward(model, data)
        a_d = np.zeros((2 * model.nv, 2 * model.nv))
        mujoco.mjd_transitionFD(model, data, 1e-8, True, a_d, None, None, None)
        rates = np.linalg.eigvals(scipy.linalg.logm(a_d).real / model.opt.timestep)
        f_mujoco = np.sort(np.abs(rates.imag[rates.imag > 0])) / (2 * np.pi)
        a, _ = scen.kind.matrices(p)
        f_reference = np.sort(np.abs(np.linalg.eigvals(a).imag))[::2] / (2 * np.pi)
        np.testing.assert_allclose(f_mujoco, f_reference, rtol=TOL)


def test_a_rigid_cushion_is_the_quarter_car_with_the_occupant_in_its_body():
    stiff = {"ks": 30000.0, "cs": 2000.0, "ks_seat": 2e7, "cs_seat": 0.0}
    seat = config.from_mapping(
        seat_mapping(design={**DESIGN, "ks_seat": [1e4, 3e7]}, simulation={"timestep": 0.0005})
    )
    quarter_vehicle = {k: v for k, v in VEHICLE.items() if k != "seat_mass"}
    quarter = config.from_mapping(
        seat_mapping(
            vehicle={**quarter_vehicle, "model": "quarter_car", "sprung_mass": 425.0},
            design={"ks": DESIGN["ks"], "cs": DESIGN["cs"]},
            simulation={"timestep": 0.0005},
        )
    )
    with Evaluator(seat) as ev:
        s = ev.evaluate([stiff]).row(0)
    with Evaluator(quarter) as ev:
        q = ev.evaluate([{"ks": 30000.0, "cs": 2000.0}]).row(0)
    for name in ("max_abs_body_accel", "mean_abs_body_disp", "rms_susp_travel", "body_freq_hz"):
        assert s[name] == pytest.approx(q[name], rel=TOL), name
    assert s["wk_rms_seat_accel"] == pytest.approx(q["wk_rms_body_accel"], rel=TOL)
    assert s["rms_dynamic_tire_load_ratio"] == pytest.approx(
        q["rms_dynamic_tire_load_ratio"], rel=TOL
    )


def _short(**sections: object) -> dict:
    data = seat_mapping(**sections)
    data["road"]["length"] = 48.8
    return data


def test_ga_optimises_logs_replays_and_reports_the_seat_car(tmp_path):
    data = _short(
        objective={
            "kind": "weighted",
            "weights": {"wk_rms_seat_accel": 1.0, "rms_seat_travel": 50},
        },
        ga={"population": 6, "generations": 3, "seed": 1},
    )
    payload, log, summary = optimize_and_report(tmp_path, data)
    assert set(payload["best"]) == {"ks", "cs", "ks_seat", "cs_seat"}
    kind = KINDS["quarter_car_seat"]
    assert set(payload["metrics"]) == {*kind.metrics, "objective"}
    names = {Path(f).name for f in summary["figures"]}
    plots = {f"{p.key}.png" for p in kind.plots}
    assert names == {"fig5_population.png", "fig6_7_convergence.png", *plots}
    for figure in summary["figures"]:
        assert_png(Path(figure))
    record = read_log(log)
    assert record.kind is kind
    assert {s.name for s in kind.signals} <= set(record.responses["best"])
    # the harder and softer designs of the report change ks and cs only
    assert record.response_genes["harder"]["ks_seat"] == payload["best"]["ks_seat"]
    layout = assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
    assert {f"Plot!{p.key}" for p in kind.plots} <= set(layout["configById"])
    # the 3D replay: the seat rides on its cushion above the body
    with log.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        messages = list(reader.iter_decoded_messages(topics=["/tf", "/scene/static"]))
    frames = [m for _, ch, _, m in messages if ch.topic == "/tf"]
    factor = replay_factor(next(m for _, ch, _, m in messages if ch.topic == "/scene/static"))
    best = record.responses["best"]
    for k in (0, 50, 100):
        tf = {t.child_frame_id: t for t in frames[k].transforms}
        assert set(tf) == {"body", "seat", "wheel", "ground"}
        rise = tf["seat"].translation.z - tf["body"].translation.z
        relative = np.interp(k / 50.0, best["t"], best["seat"] - best["z1"])
        assert rise == pytest.approx(0.45 + factor * relative, abs=1e-9)


def test_nsga2_front_of_the_seat_car_and_its_report(tmp_path):
    data = _short(
        algorithm="nsga2",
        objectives=["wk_rms_seat_accel", "max_abs_susp_travel"],
        constraints={"max_abs_seat_travel": {"max": 0.05}},
        nsga2={"population": 8, "generations": 2, "seed": 3},
    )
    payload, log, summary = optimize_and_report(tmp_path, data)
    assert payload["front"]
    for point in payload["front"]:
        assert set(point["objectives"]) == {"wk_rms_seat_accel", "max_abs_susp_travel"}
    names = {Path(f).name for f in summary["figures"]}
    assert {"pareto_front.png", "hypervolume.png"} <= names
    assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
