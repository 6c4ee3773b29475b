"""The one model builder: its options and values, and the MJCF a log attaches, which
reproduces the run to the bit."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from suspga import config
from suspga.log.reader import read_log
from suspga.roads.files import read_profile
from suspga.roads.profile import ProfileRoad, road_input
from suspga.sim.model import INTEGRATORS, build_model, model_xml, read_parameters
from suspga.sim.rollout import BatchSimulator
from tests.conftest import ROOT, half_mapping, run_cli


def test_builder_sets_the_scenarios_timestep_integrator_and_values():
    scen = config.load(ROOT / "scenarios" / "paper_pa42.yaml")
    model = build_model(scen, {"ks": 81234.5678})
    assert model.opt.timestep == scen.simulation.timestep_s == 0.0015  # the MJCF says 0.001
    assert model.opt.integrator == INTEGRATORS[scen.simulation.integrator]
    values = read_parameters(model, scen.kind)
    assert values == {**scen.parameters(), "ks": 81234.5678}


def test_attached_xml_compiles_to_the_simulated_model_bit_for_bit():
    # a half car with structural values: masses, inertia, positions, the spring preloads
    design = {"ks_f": 31234.567890123, "cs_f": 2345.6789012345, "ks_r": 45678.901234567}
    design |= {"cs_r": 3456.78901234}
    values = {**design, "ms": 1234.56789012345, "iy": 1811.123456789123, "a": 1.234567890123}
    scen = config.from_mapping(
        half_mapping(
            vehicle={
                "model": "half_car",
                "sprung_mass": values["ms"],
                "pitch_inertia": values["iy"],
                "cg_to_front": values["a"],
                "seat_position": 0.4123456789,
            }
        )
    )
    simulated = build_model(scen, design)
    attached = mujoco.MjModel.from_xml_string(model_xml(scen, design).decode())
    assert read_parameters(attached, scen.kind) == read_parameters(simulated, scen.kind)
    for name in ("qpos_spring", "body_mass", "body_inertia", "body_pos", "actuator_biasprm"):
        np.testing.assert_array_equal(getattr(attached, name), getattr(simulated, name), name)
    assert attached.opt.timestep == simulated.opt.timestep
    assert attached.opt.integrator == simulated.opt.integrator


@pytest.fixture(scope="module")
def default_study_log(tmp_path_factory):
    log = tmp_path_factory.mktemp("default") / "run.mcap"
    status, out, err = run_cli(["optimize", "--generations", "3", "--log", str(log), "--json"])
    assert status == 0, err
    return log, json.loads(out)


@pytest.mark.parametrize("attachment", ["model.xml", "best.xml"])
def test_attached_model_rolled_over_the_attached_road_reproduces_the_best_exactly(
    default_study_log, tmp_path, attachment
):
    """model.xml holds the scenario's values (the best design's genes are written into
    it by name, as suspga does); best.xml holds the best design already."""
    log, payload = default_study_log
    record = read_log(log)
    scen = config.load(record.metadata["scenario_file"])
    model = mujoco.MjModel.from_xml_string(record.attachments[attachment].decode())
    assert model.opt.timestep == scen.simulation.timestep_s
    (tmp_path / "road.csv").write_bytes(record.attachments["road.csv"])
    road = ProfileRoad(profile=read_profile(tmp_path / "road.csv"), source="road.csv")
    replayed = road_input(
        road,
        speed_mps=scen.speed_mps,
        timestep_s=model.opt.timestep,
        nstep=scen.nstep,
        envelope_m=scen.road_envelope_m,
    )
    best = record.best
    design = best["genes"] if attachment == "model.xml" else {}
    with BatchSimulator(model, record.kind, replayed) as sim:
        responses = sim.simulate_chunk([design])
    params = [scen.parameters(best["genes"])]
    metrics = record.kind.ride_metrics(responses, params, body_freq=scen.body_freq)
    assert {k: float(v[0]) for k, v in metrics.items()} == {
        k: v for k, v in best["metrics"].items() if k != "objective"
    }
    assert best["metrics"] == payload["metrics"]
