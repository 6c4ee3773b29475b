"""Batched rollouts against a plain mj_step loop, thread counts, chunks, failures."""

from __future__ import annotations

import copy
import dataclasses

import mujoco
import numpy as np
import pytest

from suspga import config
from suspga.config.scenario import SimulationSpec
from suspga.sim.equilibrium import static_equilibrium
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, build_pack, read_parameters, write_parameters
from suspga.sim.rollout import BatchSimulator
from tests.conftest import ROOT, SPREAD, sine_mapping


def plain_loop(base: mujoco.MjModel, kind, params: dict, ctrl: np.ndarray, nstep: int):
    """One design, one MjData, mj_step by mj_step: the reference for the batch."""
    model = copy.copy(base)
    write_parameters(model, kind, params)
    eq = static_equilibrium(model)
    data = mujoco.MjData(model)
    mujoco.mj_setState(model, data, eq.state, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    sensordata = np.empty((nstep, model.nsensordata))
    for k in range(nstep):
        data.ctrl[:] = ctrl[k]
        mujoco.mj_step(model, data)
        sensordata[k] = data.sensordata  # computed before the step's integration
    return sensordata


@pytest.mark.parametrize("pack", [1, 4], ids=["one model per design", "packed by 4"])
@pytest.mark.parametrize("threads", [1, 2])
def test_batch_equals_plain_mj_step_loop_exactly(threads, pack):
    scen = config.from_mapping(sine_mapping(road__length=48.8))
    base = build_model(scen)
    road = scen.road_input()
    params = [scen.parameters(d) for d in SPREAD]
    with BatchSimulator(
        base,
        scen.kind,
        road,
        nthread=threads,
        packer=lambda size: build_pack(scen, size),
        pack_size=pack,
    ) as sim:
        assert sim.pack_size_for(len(params)) == pack
        sensordata, _, failure = sim.record(params)
    assert failure == (None,) * len(params)
    for i, p in enumerate(params):
        # the tyre replays the road: ctrl = kt*zg + ct*zg' (written out here, not imported)
        ctrl = (p["kt"] * road.elevation_m + p["ct"] * road.velocity_mps)[:, None]
        # one step beyond the road, holding the last control, closes the last velocity change
        ctrl = np.concatenate([ctrl, ctrl[-1:]])
        expected = plain_loop(base, scen.kind, p, ctrl, road.nstep + 1)
        np.testing.assert_array_equal(sensordata[i], expected)


def test_results_do_not_depend_on_thread_count_or_chunking():
    scen = config.from_mapping(sine_mapping(road__length=48.8))
    designs = SPREAD * 2
    with Evaluator(scen, threads=1) as one:
        a = one.evaluate(designs)
    # a budget of about two designs per chunk forces six chunks
    model = build_model(scen)
    nstate = mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    # state, sensors and controls of every step, and one step beyond the road
    per_design = (scen.nstep + 1) * (nstate + model.nsensordata + model.nu) * 8
    with Evaluator(scen, threads=2, max_batch_bytes=2 * per_design) as two:
        assert two.simulator.chunk == 2
        b = two.evaluate(designs)
    for name in a.metrics:
        np.testing.assert_array_equal(a.metrics[name], b.metrics[name])
    # repeated designs give repeated results
    np.testing.assert_array_equal(a.metrics["objective"][:6], a.metrics["objective"][6:])


def test_static_equilibrium_matches_hand_solution():
    scen = config.from_mapping(sine_mapping())
    model = build_model(scen)
    p = scen.parameters({"ks": 71744.0, "cs": 48774.0})
    write_parameters(model, scen.kind, p)
    eq = static_equilibrium(model)
    g = 9.81
    # tyre carries both masses; the spring carries the body
    wheel = -(p["ms"] + p["mus"]) * g / p["kt"]
    spring = -p["ms"] * g / p["ks"]
    np.testing.assert_allclose(eq.qpos, [wheel, spring], rtol=1e-9)
    assert eq.actuator_forces_n.sum() == pytest.approx((p["ms"] + p["mus"]) * g, rel=1e-9)


def test_mass_parameters_are_written_with_derived_quantities():
    scen = config.from_mapping(sine_mapping())
    model = build_model(scen)
    write_parameters(model, scen.kind, {"ms": 1000.0, "mus": 40.0})
    eq = static_equilibrium(model)
    assert eq.actuator_forces_n.sum() == pytest.approx(1040.0 * 9.81, rel=1e-9)
    assert read_parameters(model, scen.kind)["ms"] == 1000.0


def test_diverging_design_is_reported_alone():
    # RK4 at 1 ms diverges with Cs = 140 kN.s/m on a 50 kg wheel (explicit damping)
    scen = config.from_mapping(sine_mapping(road__length=48.8))
    model = build_model(scen)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    road = scen.road_input()
    good, bad = scen.parameters(SPREAD[0]), scen.parameters(SPREAD[1])
    with BatchSimulator(model, scen.kind, road, nthread=2) as sim:
        together = sim.simulate_chunk([good, bad, good])
        alone = sim.simulate_chunk([good])
    assert together.failure[0] is None and together.failure[2] is None
    assert together.failure[1] is not None and "diverged" in together.failure[1]
    np.testing.assert_array_equal(together.body_accel_mps2[0], alone.body_accel_mps2[0])


def test_mujoco_warnings_go_to_the_failure_not_the_terminal(tmp_path, monkeypatch, capfd):
    """A diverging rollout prints nothing and writes no MUJOCO_LOG.TXT: MuJoCo's warning
    is part of the design's failure reason."""
    monkeypatch.chdir(tmp_path)
    scen = config.from_mapping(sine_mapping(road__length=48.8))
    model = build_model(scen)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    with BatchSimulator(model, scen.kind, scen.road_input(), nthread=2) as sim:
        run = sim.simulate_chunk([scen.parameters(SPREAD[1])] * 3)
    assert all("diverged" in f and "MuJoCo:" in f for f in run.failure), run.failure
    out, err = capfd.readouterr()
    assert "WARNING" not in out + err
    assert not any(tmp_path.iterdir())


def test_failed_design_gets_worst_objective():
    checked = config.from_mapping(sine_mapping(road__length=48.8))
    # the loader refuses RK4 at this timestep; build the unstable scenario directly
    scen = dataclasses.replace(
        checked, simulation=SimulationSpec(timestep_s=0.001, integrator="rk4")
    )
    with Evaluator(scen) as ev:
        result = ev.evaluate([SPREAD[0], SPREAD[1]])
    assert result.failure[0] is None
    assert result.failure[1] is not None
    assert np.isfinite(result.metrics["objective"][0])
    assert result.metrics["objective"][1] == np.inf
    assert np.isnan(result.metrics["max_abs_body_accel"][1])


@pytest.mark.parametrize("mapping", [sine_mapping(), None], ids=["quarter car", "half car"])
def test_equilibrium_on_reused_scratch_data_equals_a_fresh_one(mapping):
    scen = (
        config.from_mapping(mapping)
        if mapping
        else config.load(ROOT / "scenarios" / "half_car_iso.yaml")
    )
    model = build_model(scen)
    write_parameters(model, scen.kind, scen.parameters())
    scratch = mujoco.MjData(model)
    scratch.qpos[:] = 0.3
    scratch.qvel[:] = -2.0
    scratch.ctrl[:] = 1e4
    mujoco.mj_step(model, scratch)  # a dirty state, time and warm start
    fresh = static_equilibrium(model)
    reused = static_equilibrium(model, scratch)
    np.testing.assert_array_equal(reused.state, fresh.state)
    np.testing.assert_array_equal(reused.actuator_forces_n, fresh.actuator_forces_n)
