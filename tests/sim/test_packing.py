"""Packed rollouts (many designs as separate trees of one model) give every design
exactly the result it has alone, for both kinds, any thread count and pack size, with
a diverging design in a pack."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from suspga import config
from suspga.config.scenario import SimulationSpec
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import (
    build_model,
    build_pack,
    copy_prefix,
    geoms_are_visual,
    pack_layout_holds,
)
from suspga.sim.rollout import BatchSimulator
from tests.conftest import HALF_SPREAD, SPREAD, half_mapping, sine_mapping


def _scenarios():
    quarter = config.from_mapping(sine_mapping(road__length=48.8))
    # the half car with its masses, wheelbase and seat as genes too: structural
    # parameters differ from copy to copy of a pack
    data = half_mapping(
        design={
            "ks_f": [15000, 80000], "cs_f": [1000, 8000], "ks_r": [15000, 80000],
            "cs_r": [1000, 8000], "ms": [900, 1500], "a": [1.0, 1.4],
        }
    )  # fmt: skip
    data["road"]["length"] = 40.0
    half = config.from_mapping(data)
    half_designs = [
        {**d, "ms": 900.0 + 120 * i, "a": 1.0 + 0.08 * i} for i, d in enumerate(HALF_SPREAD)
    ]
    return {"quarter car": (quarter, SPREAD), "half car": (half, half_designs)}


SCENARIOS = _scenarios()


@pytest.mark.parametrize("kind", list(SCENARIOS))
def test_copies_lay_out_as_blocks_named_by_prefix(kind):
    scen, _ = SCENARIOS[kind]
    single, packed = build_model(scen), build_pack(scen, 3)
    assert pack_layout_holds(single, packed, 3)
    for i in range(3):
        for name in scen.kind.sensors:
            assert packed.sensor(copy_prefix(i) + name).adr[0] == (
                single.sensor(name).adr[0] + i * single.nsensordata
            )


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("kind", list(SCENARIOS))
def test_packed_results_are_bit_identical_to_one_model_per_design(kind, threads):
    scen, designs = SCENARIOS[kind]
    designs = designs + designs[:2]  # 7 designs: an uneven last pack
    params = [scen.parameters(d) for d in designs]
    results = {}
    for pack in (1, 2, 3, 7):
        with BatchSimulator(
            build_model(scen),
            scen.kind,
            scen.road_input(),
            road_behind=scen.road_input,
            nthread=threads,
            packer=lambda size: build_pack(scen, size),
            pack_size=pack,
        ) as sim:
            sensordata, static, failure = sim.record(params)
            results[pack] = (sensordata.copy(), static.copy(), failure)
    reference = results[1]
    assert reference[2] == (None,) * len(designs)
    for pack, (sensordata, static, failure) in results.items():
        np.testing.assert_array_equal(sensordata, reference[0], err_msg=f"pack {pack}")
        np.testing.assert_array_equal(static, reference[1])
        assert failure == reference[2]


@pytest.mark.parametrize("kind", list(SCENARIOS))
def test_evaluator_metrics_are_the_same_whatever_the_pack(kind):
    scen, designs = SCENARIOS[kind]
    metrics = []
    for pack in (1, 4, None):
        with Evaluator(scen, pack_size=pack) as ev:
            metrics.append(ev.evaluate(designs * 2).metrics)
    for other in metrics[1:]:
        for name in metrics[0]:
            np.testing.assert_array_equal(other[name], metrics[0][name], err_msg=name)


def test_a_diverging_design_leaves_the_others_in_its_pack_unchanged():
    # RK4 at 1 ms diverges with Cs = 140 kN.s/m on a 50 kg wheel (explicit damping);
    # the loader refuses that, so the unstable scenario is built directly
    checked = config.from_mapping(sine_mapping(road__length=48.8))
    scen = dataclasses.replace(
        checked, simulation=SimulationSpec(timestep_s=0.001, integrator="rk4")
    )
    good, bad = scen.parameters(SPREAD[0]), scen.parameters(SPREAD[1])
    batch = [good, bad, scen.parameters(SPREAD[2]), good]
    runs = {}
    for pack in (1, 4):
        with BatchSimulator(
            build_model(scen),
            scen.kind,
            scen.road_input(),
            nthread=2,
            packer=lambda size: build_pack(scen, size),
            pack_size=pack,
        ) as sim:
            sensordata, _, failure = sim.record(batch)
            runs[pack] = (sensordata.copy(), failure)
            alone, _, alone_failure = sim.record([good])
            assert alone_failure == (None,)
            np.testing.assert_array_equal(sensordata[0], alone[0])
    assert runs[4][1][1] is not None and "diverged" in runs[4][1][1]
    assert runs[4][1][0] is None and runs[4][1][2] is None and runs[4][1][3] is None
    assert runs[4][1] == runs[1][1]
    for i in (0, 2, 3):
        np.testing.assert_array_equal(runs[4][0][i], runs[1][0][i])


def test_the_automatic_pack_keeps_every_thread_busy():
    scen, _ = SCENARIOS["quarter car"]
    with BatchSimulator(
        build_model(scen),
        scen.kind,
        scen.road_input(),
        nthread=2,
        packer=lambda size: build_pack(scen, size),
    ) as sim:
        assert sim.pack_size_for(1) == 1
        assert sim.pack_size_for(2) == 1  # two packs of one: both threads work
        assert sim.pack_size_for(8) == 4
        assert sim.pack_size_for(10_000) == sim.max_pack == 100


def test_a_pack_leaves_out_the_geoms_only_when_nothing_depends_on_them():
    scen, designs = SCENARIOS["quarter car"]
    assert geoms_are_visual(scen) and build_pack(scen, 3).ngeom == 0
    # a user's MJCF whose sprung body takes its mass and inertia from its shell geom
    xml = scen.mjcf_xml.replace(
        '<inertial pos="0 0 0" mass="1500" diaginertia="100 100 100"/>', ""
    ).replace('<geom name="body_shell" class="body_shell"/>', '<geom name="body_shell" '
              'class="body_shell" mass="1500"/>')  # fmt: skip
    assert xml != scen.mjcf_xml
    user = dataclasses.replace(scen, mjcf_xml=xml)
    assert not geoms_are_visual(user)
    single, packed = build_model(user), build_pack(user, 3)
    assert packed.ngeom == 3 * single.ngeom
    assert not np.array_equal(single.body_inertia, build_model(scen).body_inertia)
    params = [user.parameters(d) for d in designs[:3]]
    with Evaluator(user) as ev:
        sim = ev.simulator
        packed_data = sim.record(params)[0].copy()
        sim.pack_size = 1
        alone, _, _ = sim.record(params)
    np.testing.assert_array_equal(packed_data, alone)
