"""NSGA-II (pymoo) over the batched evaluator: the front against brute force and
against the weighted-sum optimum, hypervolume, determinism, CLI, log and report."""

from __future__ import annotations

import copy
import itertools
import json
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from suspga import config
from suspga.errors import InputError
from suspga.log.reader import read_log
from suspga.optim.pareto import (
    FAILED,
    ParetoSpec,
    hypervolume,
    non_dominated,
    objective_matrix,
    run_nsga2,
)
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.ride.objectives import Constraint
from suspga.sim.evaluation import Evaluator
from suspga.vehicles import KINDS
from tests.conftest import (
    ROOT,
    assert_layout_fits,
    assert_png,
    half_mapping,
    optimize_and_report,
    run_cli,
    wait_for_generations,
)

PARETO = yaml.safe_load((ROOT / "scenarios" / "quarter_car_pareto.yaml").read_text())


def pareto_mapping(**changes: object) -> dict:
    """The shipped quarter-car Pareto scenario, shortened for tests (5 s of road)."""
    data = copy.deepcopy(PARETO)
    data["road"]["length"] = 122.0
    data["nsga2"] = {"population": 32, "generations": 16, "seed": 3}
    data.update(changes)
    return data


def _dominates(p: np.ndarray, q: np.ndarray) -> bool:
    return bool(np.all(p <= q) and np.any(p < q))


# --- definitions ---------------------------------------------------------------------
def test_constraint_values_are_relative_violations():
    spec = ParetoSpec(
        objectives=("a", "b"),
        constraints=(Constraint("c", low=1.0), Constraint("d", high=0.5), Constraint("e", 2, 4)),
    )
    rows = [
        {"a": 1.0, "b": 2.0, "c": 1.5, "d": 0.25, "e": 3.0},  # feasible
        {"a": 1.0, "b": 2.0, "c": 0.5, "d": 1.0, "e": 5.0},  # all three violated
        {"a": np.nan, "b": 2.0, "c": 1.5, "d": 0.25, "e": 3.0},  # failed
    ]
    f, g = objective_matrix(rows, spec)
    np.testing.assert_allclose(g[0], [-0.5, -0.5, -0.25, -0.5])  # e: max, then min
    np.testing.assert_allclose(g[1], [0.5, 1.0, 0.25, -1.5])
    assert (f[2] == FAILED).all() and (g[2] == FAILED).all()
    assert f[0].tolist() == [1.0, 2.0]


def test_non_dominated_matches_brute_force():
    rng = np.random.default_rng(5)
    f = rng.random((200, 3))
    g = rng.normal(size=(200, 1))
    front = set(non_dominated(f, g).tolist())
    feasible = [i for i in range(200) if g[i, 0] <= 0]
    brute = {i for i in feasible if not any(_dominates(f[j], f[i]) for j in feasible)}
    assert front == brute


def test_hypervolume_of_a_staircase():
    # rectangles to the reference (4, 4): 1x1 + 1x2 + 1x3
    points = np.array([[1.0, 3.0], [2.0, 2.0], [3.0, 1.0], [5.0, 0.5]])
    assert hypervolume(points, np.array([4.0, 4.0])) == pytest.approx(6.0, rel=1e-12)


# --- the study -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pareto")
    path = folder / "pareto.yaml"
    path.write_text(yaml.safe_dump(pareto_mapping(), sort_keys=False))
    log = folder / "pareto.mcap"
    status, out, err = run_cli(["optimize", str(path), "--json", "--log", str(log), "--quiet"])
    assert status == 0, err
    return path, log, json.loads(out)


def test_json_has_the_documented_fields(study):
    _, _, payload = study
    assert {"front", "hypervolume", "generations", "evaluations", "simulations", "wall_s"} <= set(
        payload
    )
    assert payload["generations"] == 16
    # the log holds NSGA-II's requests, then the single-objective polish's; each
    # distinct design was simulated once
    individuals = read_log(study[1]).individuals
    simulated = payload["simulations"] + payload["weighted_optimum"]["simulations"]
    distinct = {tuple(i["genes"].values()) for i in individuals}
    assert simulated == len(distinct) == sum(not i["cached"] for i in individuals)
    assert len(individuals) > payload["evaluations"]
    point = payload["front"][0]
    assert set(point["design"]) == {"ks", "cs"}
    assert set(point["objectives"]) == {"max_abs_body_accel", "mean_abs_body_disp"}


def test_every_front_point_is_feasible_and_non_dominated_by_any_evaluated_design(study):
    _, log, payload = study
    record = read_log(log)
    objectives = ("max_abs_body_accel", "mean_abs_body_disp")

    def feasible(m):
        return (
            m["body_freq_hz"] >= 1.0
            and m["max_abs_body_accel"] <= 9.8
            and m["max_abs_susp_travel"] <= 0.13
        )

    # every design NSGA-II evaluated (the weighted-sum polish after it is logged later)
    evaluated = np.array(
        [
            [i["metrics"][o] for o in objectives]
            for i in record.individuals
            if i["failure"] is None and feasible(i["metrics"]) and i["generation"] <= 16
        ]
    )
    assert len(evaluated) > 100
    for point in payload["front"]:
        p = np.array([point["objectives"][o] for o in objectives])
        assert not any(_dominates(q, p) for q in evaluated), point
    # and each point's metrics in the log are those of a feasible design
    by_genes = {tuple(i["genes"].values()): i for i in record.individuals}
    for point in payload["front"]:
        assert feasible(by_genes[tuple(point["design"].values())]["metrics"])


def test_hypervolume_rises_over_generations(study):
    _, _, payload = study
    _, log, _ = study
    hv = [f["hypervolume"] for f in read_log(log).fronts]
    assert len(hv) == 17
    assert hv[-1] > hv[0] * 1.01
    # the final front gathers every generation's non-dominated designs
    assert payload["hypervolume"] >= hv[-1] * (1 - 1e-12)
    # elitist: the front of the parents survives; crowding may trim it slightly
    drops = [b / a - 1 for a, b in itertools.pairwise(hv) if b < a]
    assert all(d > -1e-3 for d in drops), drops


def test_weighted_sum_optimum_is_on_or_behind_the_front(study):
    # independent ground truth: the report's weighted sum (mean|z1| + 3 max|z1''|) over a
    # grid of the constrained region, not the study's own polish
    path, _, payload = study
    scen = config.load(path)
    ks = np.linspace(59300, 170000, 24)  # body_freq_hz >= 1 Hz: ks >= 59218 N/m
    cs = np.linspace(10000, 140000, 24)
    designs = [{"ks": k, "cs": c} for k in ks for c in cs]
    with Evaluator(scen) as ev:
        grid = ev.evaluate(designs)
    ok = grid.metrics["max_abs_susp_travel"] <= 0.13
    weighted = grid.metrics["mean_abs_body_disp"] + 3.0 * grid.metrics["max_abs_body_accel"]
    best = int(np.argmin(np.where(ok, weighted, np.inf)))
    w = np.array(
        [grid.metrics["max_abs_body_accel"][best], grid.metrics["mean_abs_body_disp"][best]]
    )
    front = np.array(
        [
            [p["objectives"]["max_abs_body_accel"], p["objectives"]["mean_abs_body_disp"]]
            for p in payload["front"]
        ]
    )
    # some front point is as good in both objectives, within 0.5 %
    assert np.min(np.max(front / w - 1.0, axis=1)) <= 0.005
    # the study's own weighted optimum is at least as good as the grid's, and on the front
    study_w = payload["weighted_optimum"]
    ws = np.array(
        [study_w["objectives"]["max_abs_body_accel"], study_w["objectives"]["mean_abs_body_disp"]]
    )
    assert ws[1] + 3 * ws[0] <= weighted[best] * (1 + 1e-9)
    assert np.min(np.max(front / ws - 1.0, axis=1)) <= 0.005
    assert not any(_dominates(ws * 1.005, q) for q in front)


def test_log_holds_the_fronts_and_report_draws_them(study, tmp_path):
    _, log, payload = study
    record = read_log(log)
    assert record.complete
    final = record.final_front
    assert [p["genes"] for p in final["points"]] == [p["design"] for p in payload["front"]]
    assert final["weighted_optimum"]["design"] == payload["weighted_optimum"]["design"]
    assert len(record.fronts) == 17
    status, out, err = run_cli(["report", str(log), "--out", str(tmp_path / "r"), "--json"])
    assert status == 0, err
    summary = json.loads(out)
    names = {Path(f).name for f in summary["figures"]}
    assert {"pareto_front.png", "hypervolume.png"} <= names
    for figure in summary["figures"]:
        assert_png(Path(figure))
    assert summary["hypervolume"] == pytest.approx(payload["hypervolume"])


def test_foxglove_layout_for_an_nsga2_log(study, tmp_path):
    _, log, _ = study
    layout = assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
    assert "Plot!hypervolume" in layout["configById"]


def test_resume_of_a_finished_nsga2_log_gives_its_front_again(study, tmp_path):
    _, log, payload = study
    again = tmp_path / "again.mcap"
    status, out, err = run_cli(["optimize", "--resume", str(log), "--log", str(again), "--json"])
    assert status == 0, err
    got = json.loads(out)
    for key in ("front", "hypervolume", "weighted_optimum", "evaluations", "simulations"):
        assert got[key] == payload[key], key
    assert [f["hypervolume"] for f in read_log(again).fronts] == [
        f["hypervolume"] for f in read_log(log).fronts
    ]


def test_same_seed_same_front_whatever_the_threads():
    scen = config.from_mapping(
        pareto_mapping(nsga2={"population": 12, "generations": 4, "seed": 9})
    )
    fronts = []
    for threads in (1, 2, 2):
        with Evaluator(scen, threads=threads) as ev:
            problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
            result = run_nsga2(problem, scen.pareto, np.random.default_rng(9))
        fronts.append((result.genes, result.objectives, [h.hypervolume for h in result.history]))
    for other in fronts[1:]:
        np.testing.assert_array_equal(other[0], fronts[0][0])
        np.testing.assert_array_equal(other[1], fronts[0][1])
        assert other[2] == fronts[0][2]
    with Evaluator(scen) as ev:
        problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
        other_seed = run_nsga2(problem, scen.pareto, np.random.default_rng(10))
    assert not np.array_equal(other_seed.genes, fronts[0][0])


def test_cache_counts_every_request_and_simulates_each_design_once():
    scen = config.from_mapping(
        pareto_mapping(nsga2={"population": 12, "generations": 3, "seed": 1})
    )
    with Evaluator(scen) as ev:
        problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
        records = []
        problem.listeners.append(records.extend)
        result = run_nsga2(problem, scen.pareto, np.random.default_rng(1))
    assert result.evaluations == 12 * 4 == len(records)
    distinct = {tuple(r.genes) for r in records}
    assert result.simulations == len(distinct) == sum(not r.cached for r in records)


def test_half_car_nsga2_study_and_its_report(tmp_path):
    data = half_mapping(
        algorithm="nsga2",
        objectives=["wk_rms_seat_accel", "rms_front_dynamic_tire_load_ratio"],
        constraints={"max_abs_front_travel": {"max": 0.08}},
        nsga2={"population": 8, "generations": 2, "seed": 2},
    )
    data["road"]["length"] = 60.0
    payload, log, summary = optimize_and_report(tmp_path, data)
    assert set(payload["front"][0]["design"]) == {"ks_f", "cs_f", "ks_r", "cs_r"}
    names = {Path(f).name for f in summary["figures"]}
    plots = {f"{p.key}.png" for p in KINDS["half_car"].plots}
    assert names == {"pareto_front.png", "hypervolume.png", *plots}
    series = read_log(log).responses["best"]
    assert {"heave", "pitch", "seat_acc", "front_travel", "rear_travel"} <= set(series)


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"objectives": ["max_abs_body_accel", "nope"]}, "objectives[1]"),
        ({"objectives": ["max_abs_body_accel"]}, "objectives"),
        ({"constraints": {"body_freq_hz": {"min": 2.0, "max": 1.0}}}, "constraints.body_freq_hz"),
        ({"constraints": {"body_freq_hz": {}}}, "constraints.body_freq_hz"),
        ({"nsga2": {"reference": [1.0]}}, "nsga2.reference"),
        ({"nsga2": {"population": 2}}, "nsga2.population"),
        ({"algorithm": "ga"}, "objectives"),
        ({"algorithm": "nsga3"}, "algorithm"),
    ],
)
def test_bad_pareto_input_names_the_key(change, key):
    with pytest.raises(InputError) as info:
        config.from_mapping(pareto_mapping(**change), file="p.yaml")
    assert info.value.key == key


def test_sigterm_stops_nsga2_after_a_generation_and_finishes_the_log(tmp_path):
    data = pareto_mapping(nsga2={"population": 24, "generations": 200, "seed": 1})
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    log = tmp_path / "stopped.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-m", "suspga", "optimize", str(path), "--log", str(log), "--quiet"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait_for_generations(log, proc, 2)
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143
    assert "terminated" in err and "Traceback" not in err
    assert "Pareto front" in out
    record = read_log(log)
    assert record.complete and 2 <= len(record.fronts) < 200
    assert record.final_front is not None and record.final_front["points"]
    assert record.final_front["weighted_optimum"] is None  # not polished after a stop
