"""The default GA (as ``suspga optimize`` runs it: its settings, its stop rules, its
final polish) on problems with the optimum on a bound and on a penalty kink, its
objective from the exact linear quarter car (an oracle that costs milliseconds), scored
against a dense grid of the same oracle polished by the landscape's compass search."""

from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from suspga import config
from suspga.optim.driver import STOP_DEFAULTS, default_stop, run_ga
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape
from suspga.ride.objectives import objective
from tests.conftest import sine_mapping

WITHIN = 0.005  # 0.5 %

# a light corner on an ISO 8608 class B road; the report's objective
LIGHT = {
    "vehicle": {"model": "quarter_car", "sprung_mass": 250.0, "unsprung_mass": 30.0,
                "tire_stiffness": 150000.0, "tire_damping": 300.0},
    "road": {"kind": "iso8608", "class": "B", "length": 60.0, "spacing": 0.1, "seed": 9},
    "speed": 20.0,
    "simulation": {"timestep": 0.002},
}  # fmt: skip
PROBLEMS = {
    # the damping wants to go below its bound; the springs settle inside
    "optimum on a bound": {**LIGHT, "design": {"ks": [2000, 40000], "cs": [600, 3000]}},
    # comfort wants a softer spring than a 1 Hz body allows: the optimum on the
    # constraint's kink, ks = (2 pi)^2 ms = 9,870 N/m
    "optimum on a penalty kink": {
        **LIGHT,
        "design": {"ks": [5000, 40000], "cs": [300, 3000]},
        "objective": {
            "kind": "metric",
            "metric": "wk_rms_body_accel",
            "constraints": {"body_freq_hz": {"min": 1.0}},
        },
    },
}


def oracle(scen: config.Scenario) -> CachedObjective:
    """The scenario's objective from the exact linear solution (no MuJoCo)."""
    kind = scen.kind

    def evaluate(designs):
        params = [scen.parameters(d) for d in designs]
        metrics = kind.ride_metrics(kind.exact(params, scen.road_input), params)
        metrics["objective"] = objective(metrics, scen.objective)
        return SimpleNamespace(metrics=metrics, failure=(None,) * len(designs))

    return CachedObjective(evaluate, DesignSpace.from_genes(scen.genes))


@pytest.fixture(scope="module", params=sorted(PROBLEMS))
def problem(request):
    scen = config.from_mapping(sine_mapping(**PROBLEMS[request.param]))
    truth = landscape(oracle(scen), grid=31)
    return request.param, scen, truth


def test_the_truth_is_where_the_problem_says(problem):
    name, scen, truth = problem
    ks, cs = truth.optimum
    low = {g.name: g.low for g in scen.genes}
    if name == "optimum on a bound":
        assert cs == low["cs"] and ks > low["ks"] * 1.05
    else:
        kink = (2 * np.pi) ** 2 * scen.parameters()["ms"]
        assert ks == pytest.approx(kink, rel=1e-3)


@pytest.mark.parametrize("seed", range(6))
def test_the_default_ga_ends_within_half_a_percent(problem, seed):
    _, scen, truth = problem
    result = run_ga(
        oracle(scen), scen.ga.params, np.random.default_rng(seed), stop=STOP_DEFAULTS["suspga"]
    )
    assert result.objective <= truth.optimum_objective * (1 + WITHIN), (
        result.objective / truth.optimum_objective - 1,
        result.best,
        result.stop_reason,
    )


def test_the_polish_is_a_default_of_suspga_mode_only_and_can_be_turned_off():
    assert config.from_mapping(sine_mapping()).ga.params.polish
    assert not config.from_mapping(sine_mapping(ga={"mode": "gaot"})).ga.params.polish
    assert not config.from_mapping(sine_mapping(ga={"polish": False})).ga.params.polish


def test_the_corners_are_a_default_of_suspga_mode_only_and_can_be_turned_off():
    assert config.from_mapping(sine_mapping()).ga.params.corners
    assert not config.from_mapping(sine_mapping(ga={"mode": "gaot"})).ga.params.corners
    assert not config.from_mapping(sine_mapping(ga={"corners": False})).ga.params.corners


def test_the_polish_only_improves_and_is_counted():
    scen = config.from_mapping(sine_mapping(**PROBLEMS["optimum on a penalty kink"]))
    runs = {}
    for polish in (False, True):
        params = dataclasses.replace(scen.ga.params, polish=polish)
        runs[polish] = run_ga(
            oracle(scen), params, np.random.default_rng(3), stop=STOP_DEFAULTS["suspga"]
        )
    before, after = runs[False], runs[True]
    # the same GA run, then the polish: never worse, its simulations counted
    trace = [[(g.best, g.simulations) for g in r.history] for r in (before, after)]
    assert trace[0] == trace[1][:-1]
    # the polish is one more generation, flagged, whose counts are the run's
    assert after.history[-1].polish and not any(g.polish for g in after.history[:-1])
    assert after.history[-1].simulations == after.simulations
    assert after.history[-1].best == after.objective
    assert after.objective <= before.objective
    assert after.simulations > before.simulations


def test_the_stall_window_grows_with_the_genes_as_the_population_does():
    """Six generations a gene, twelve at least; gaot has none; a scenario's own wins."""
    assert [default_stop("suspga", d).stall_generations for d in (1, 2, 3, 4, 6)] == [
        12, 12, 18, 24, 36,
    ]  # fmt: skip
    assert default_stop("gaot", 4) == STOP_DEFAULTS["gaot"]
    four = {"ks": [10000, 40000], "cs": [500, 3000], "ms": [200, 400], "mus": [20, 50]}
    assert config.from_mapping(sine_mapping(design=four)).ga.stop.stall_generations == 24
    assert config.from_mapping(sine_mapping()).ga.stop.stall_generations == 12
    own = sine_mapping(design=four, ga={"stall_generations": 12})
    assert config.from_mapping(own).ga.stop.stall_generations == 12
