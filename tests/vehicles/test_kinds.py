"""Suite-wide checks of every registered vehicle kind (dm_control style): its MJCF, its
names, its tables, and the same answer whatever the thread count."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from suspga import config
from suspga.ride.statistics import from_parameters
from suspga.sim.evaluation import Evaluator
from suspga.sim.model import build_model, read_parameters, write_parameters
from suspga.vehicles import KINDS
from suspga.vehicles.base import Kind
from tests.conftest import ROOT

BOUNDS = {"N/m": [20000.0, 60000.0], "N.s/m": [1000.0, 4000.0]}


LINKAGE = ROOT / "tests" / "data" / "suspensions" / "HMMWV_DoubleWishboneFront.json"


def kind_scenario(kind: Kind) -> config.Scenario:
    """A small scenario of ``kind``: its required genes, a gentle sine road (a linkage
    corner: the HMMWV front's, at its step over a shorter road)."""
    vehicle: dict = {"model": kind.name}
    if kind.linkage:
        vehicle["hardpoints"] = str(LINKAGE)
    return config.from_mapping(
        {
            "name": f"test-{kind.name}",
            "vehicle": vehicle,
            "road": {"kind": "sine", "wavelength": 12.2, "amplitude": 0.01,
                     "length": 12.2 if kind.linkage else 36.6},
            "speed": 24.4,
            "simulation": {"timestep": kind.max_timestep_s or 0.0005},
            "design": {g: BOUNDS[kind.parameters[g].unit] for g in kind.required},
        }
    )  # fmt: skip


@pytest.fixture(params=sorted(KINDS), ids=str)
def kind(request) -> Kind:
    return KINDS[request.param]


def test_each_kind_has_its_mjcf_folder_declaring_it(kind):
    folder = ROOT / "mjcf" / kind.name
    assert {f"{kind.name}.xml", "scene.xml", "README.md"} <= {p.name for p in folder.iterdir()}
    text = (folder / f"{kind.name}.xml").read_text()
    assert kind.name == "quarter_car" or f'data="{kind.name}"' in text
    composed = kind_scenario(kind).kind  # a linkage's: with its corner's geometry
    assert composed is kind or (kind.linkage and composed.name == kind.name)


def test_each_kinds_tables_name_what_exists(kind):
    scen = kind_scenario(kind)
    kind = scen.kind
    responses = kind.exact([scen.parameters()], scen.road_input)
    for signal in kind.signals:
        assert getattr(responses, signal.field).shape == (1, scen.nstep), signal
    names = {s.name for s in kind.signals}
    assert len(names) == len(kind.signals)
    for plot in kind.plots:
        assert set(plot.signals) <= names, plot
    assert kind.default_metric in kind.metrics
    assert set(kind.population_axes or ()) <= set(kind.metrics)
    assert set(kind.comparison or {}) <= set(kind.parameters)
    assert set(kind.required) <= set(kind.parameters) and set(kind.defaults) <= set(kind.parameters)
    metrics = kind.ride_metrics(responses, [scen.parameters()], body_freq="spring")
    assert list(metrics) == list(kind.metrics)
    assert all(np.isfinite(v[0]) for v in metrics.values())


def test_each_parameter_is_written_and_read_back_by_name(kind):
    scen = kind_scenario(kind)
    model = build_model(scen)
    values = {
        name: (0.37 if p.signed else 1.23456789 * scen.parameters()[name])
        for name, p in kind.parameters.items()
    }
    write_parameters(model, kind, values)
    assert read_parameters(model, kind) == pytest.approx(values, rel=1e-15)


def test_each_kind_gives_the_same_answer_on_one_and_two_threads(kind):
    scen = kind_scenario(kind)
    genes = scen.genes
    designs = [{g.name: g.low + f * (g.high - g.low) for g in genes} for f in (0.0, 0.3, 1.0)]
    results = []
    for threads in (1, 2):
        with Evaluator(scen, threads=threads) as ev:
            results.append(ev.evaluate(designs))
    for name in results[0].metrics:
        np.testing.assert_array_equal(results[0].metrics[name], results[1].metrics[name])


def test_each_kinds_responses_start_at_rest_at_equilibrium(kind):
    """On a flat road (zero amplitude) nothing moves: the run starts at equilibrium."""
    scen = kind_scenario(kind)
    flat = dataclasses.replace(scen, road=dataclasses.replace(scen.road, amplitude_m=0.0))
    with Evaluator(flat) as ev:
        metrics = ev.evaluate([{}]).row(0)
    moving = {k: v for k, v in metrics.items() if not from_parameters(k) and k != "objective"}
    limit = 1e-9
    if kind.linkage:  # at rest to the solver's 1e-11 m/s^2 (its jerk to 1e-7 m/s^3), not 0
        moving.pop("crest_factor", None)  # a ratio of nothing to nothing
        limit = 1e-6
    assert max(abs(v) for v in moving.values() if np.isfinite(v)) < limit, moving


def test_an_inertia_no_rigid_body_has_is_one_line_exit_2_nothing_written(tmp_path):
    """On the full car, a pitch inertia above the roll and yaw inertias' sum (MuJoCo's
    writer would refuse the run's model) is refused at load, naming the key; on the
    linkage full car, whose yaw inertia follows the pitch inertia, it is a body."""
    import yaml

    import suspga
    from tests.conftest import run_cli

    for name in ("full_car", "full_car_linkage"):
        data = dict(kind_scenario(KINDS[name]).raw)
        data["vehicle"] = {**data["vehicle"], "pitch_inertia": 1e6, "roll_inertia": 500.0}
        if name == "full_car_linkage":
            assert suspga.load(data).parameters()["iy"] == 1e6
            continue
        path = tmp_path / "bad.yaml"
        path.write_text(yaml.safe_dump(data))
        log = tmp_path / "out.mcap"
        status, out, err = run_cli(["optimize", str(path), "--log", str(log)])
        assert status == 2 and out == "" and not log.exists()
        assert len(err.strip().splitlines()) == 1 and "vehicle.pitch_inertia" in err, err
