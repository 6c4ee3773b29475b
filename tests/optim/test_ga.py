"""The GA on the real evaluator: ground truth, determinism, cache, counts, stopping."""

from __future__ import annotations

import dataclasses
import io
import itertools
import json
from types import SimpleNamespace

import numpy as np
import pytest

from suspga import config
from suspga.cli import main
from suspga.log.reader import read_log
from suspga.optim.driver import STOP_DEFAULTS, StopRules, run_ga
from suspga.optim.ga import GeneticAlgorithm, _survivors, default_population, params_for
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.optim.surrogate import quadratic_minimum
from suspga.optim.termination import (
    Converged,
    GenerationStats,
    MaxGenerations,
    Stalled,
    first_reason,
)
from suspga.reference.landscape import landscape
from suspga.sim.evaluation import Evaluator
from tests.conftest import DATA, sine_mapping

KNOWN = DATA / "known_optimum.yaml"


class Bowl:
    """An analytic objective shaped like Evaluator.evaluate, for fast GA-only tests."""

    def __init__(self):
        self.calls = 0

    def __call__(self, designs):
        self.calls += 1
        x = np.array([[d["ks"], d["cs"]] for d in designs])
        f = ((x[:, 0] - 70000) / 1e4) ** 2 + ((x[:, 1] - 50000) / 1e4) ** 2 + 10.0

        return SimpleNamespace(metrics={"objective": f}, failure=(None,) * len(f))


SPACE = DesignSpace(("ks", "cs"), np.array([40000.0, 10000.0]), np.array([170000.0, 140000.0]))


@pytest.fixture(scope="module")
def known():
    scen = config.load(KNOWN)
    with Evaluator(scen) as ev:
        truth = landscape(CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes)), grid=21)
        yield scen, ev, truth


def test_known_scenario_has_an_interior_optimum_in_ks(known):
    _, ev, truth = known
    assert 25000 < truth.optimum[0] < 165000
    # the polished optimum is a local minimum: no neighbour 0.5 % of the range away
    # along either gene (inside the bounds) is better
    space = DesignSpace.from_genes(config.load(KNOWN).genes)
    step = 0.005 * (space.high - space.low)
    neighbours = [
        np.clip(truth.optimum + sign * step * unit, space.low, space.high)
        for unit in np.eye(2)
        for sign in (-1.0, 1.0)
    ]
    around = ev.evaluate([space.design(x) for x in neighbours]).metrics["objective"]
    assert np.all(around >= truth.optimum_objective * (1 - 1e-9)), (around, truth.optimum_objective)


@pytest.mark.parametrize("seed", range(5))
def test_ga_lands_within_half_a_percent_of_the_landscape_optimum(known, seed):
    scen, ev, truth = known
    problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
    result = run_ga(problem, scen.ga.params, np.random.default_rng(seed), stop=scen.ga.stop)
    gap = (result.objective - truth.optimum_objective) / abs(truth.optimum_objective)
    assert gap <= 0.005, (seed, result.best, result.objective, truth.optimum)
    assert result.simulations < 1000  # the evaluation budget


def test_same_seed_same_run_whatever_the_thread_count():
    scen = config.load(KNOWN)
    traces = []
    for threads in (1, 2):
        with Evaluator(scen, threads=threads) as ev:
            problem = CachedObjective(ev.evaluate, DesignSpace.from_genes(scen.genes))
            result = run_ga(
                problem,
                params_for("suspga", generations=8),
                np.random.default_rng(11),
                stop=StopRules(0, 0),
            )
        traces.append(result)
    a, b = traces
    np.testing.assert_array_equal(a.best, b.best)
    assert a.objective == b.objective
    assert [(h.best, h.mean, h.std, h.evaluations, h.simulations) for h in a.history] == [
        (h.best, h.mean, h.std, h.evaluations, h.simulations) for h in b.history
    ]


def test_other_seed_other_run():
    runs = []
    for seed in (1, 2):
        problem = CachedObjective(Bowl(), SPACE)
        runs.append(
            run_ga(
                problem,
                params_for("suspga", generations=5),
                np.random.default_rng(seed),
                stop=StopRules(0, 0),
            )
        )
    assert not np.array_equal(runs[0].best, runs[1].best)


@pytest.mark.parametrize("mode", ["gaot", "suspga"])
def test_elitism_keeps_the_best_and_the_cache_skips_known_designs(mode):
    problem = CachedObjective(Bowl(), SPACE)
    params = params_for(mode, generations=20, population=30, polish=False)
    result = run_ga(problem, params, np.random.default_rng(4), stop=StopRules(0, 0))
    best = [h.best for h in result.history]
    assert all(b2 <= b1 for b1, b2 in itertools.pairwise(best))
    # generation 0 asks for the population (suspga: and the box's 4 corners), every
    # later one for its children...
    children = params.offspring or params.population
    initial = params.population + 4 * params.corners
    assert result.evaluations == initial + children * params.generations
    # ...but elites and unchanged copies are not simulated again
    assert result.simulations < result.evaluations
    assert result.simulations == len(problem._cache)


def test_cached_objective_counts_and_marks_cached_records():
    seen = []
    problem = CachedObjective(Bowl(), SPACE, listeners=[seen.append])
    x = np.array([[50000.0, 20000.0], [60000.0, 30000.0], [50000.0, 20000.0]])
    f1 = problem(x)
    assert (problem.evaluations, problem.simulations) == (3, 2)
    assert [r.cached for r in seen[-1]] == [False, False, True]
    f2 = problem(x[:2])
    assert (problem.evaluations, problem.simulations) == (5, 2)
    assert all(r.cached for r in seen[-1])
    np.testing.assert_array_equal(f1[:2], f2)
    assert f1[0] == f1[2]


def test_ga_ask_tell_protocol():
    ga = GeneticAlgorithm(SPACE.low, SPACE.high, params_for("suspga"), np.random.default_rng(0))
    n = params_for("suspga").population
    x = ga.ask()
    assert x.shape == (n + 4, 2)  # and the box's four corners
    assert np.all((x >= SPACE.low) & (x <= SPACE.high))
    with pytest.raises(ValueError):
        ga.tell(np.zeros(3))
    ga.tell(np.arange(float(n + 4)))
    assert ga.best[1] == 0.0 and ga.generation == 0
    children = ga.ask()
    assert children.shape == (params_for("suspga").offspring, 2)
    ga.tell(np.full(len(children), 5.0))
    assert ga.generation == 1 and ga.population.shape == (n, 2)
    assert ga.best[1] == 0.0  # the best parent survived


def test_the_initial_population_holds_the_box_corners_up_to_three_genes():
    for d, corners in ((1, 2), (2, 4), (3, 8), (4, 0)):
        low, high = np.zeros(d), np.arange(1.0, d + 1)
        params = params_for("suspga", population=default_population("suspga", d))
        x = GeneticAlgorithm(low, high, params, np.random.default_rng(0)).ask()
        box = {tuple(c) for c in itertools.product(*zip(low, high, strict=True))}
        assert len({tuple(row) for row in x} & box) == corners, d
        assert len(x) == params.population + corners
    # gaot mode: the report's random initial population only
    x = GeneticAlgorithm(
        np.zeros(2), np.ones(2), params_for("gaot"), np.random.default_rng(0)
    ).ask()
    assert len(x) == params_for("gaot").population
    assert not {tuple(row) for row in x} & {(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)}


def test_a_narrow_basin_in_a_corner_is_found_from_every_seed():
    """Two basins in the unit box: a broad bowl whose floor (1.0) is the corner (1, 1),
    and a narrow one (0.5, 2 % of the box) in the corner (0, 1). Without the corners
    in the initial population the GA settles in the broad bowl for some seeds."""
    space = DesignSpace(("ks", "cs"), np.zeros(2), np.ones(2))

    def evaluate(designs):
        a, b = np.array([[d["ks"], d["cs"]] for d in designs]).T
        f = np.minimum(1 + (a - 1) ** 2 + (b - 1) ** 2, 0.5 + 50 * (a**2 + (b - 1) ** 2))
        return SimpleNamespace(metrics={"objective": f}, failure=(None,) * len(f))

    found = {}
    for corners in (False, True):
        params = params_for("suspga", corners=corners)
        found[corners] = [
            run_ga(
                CachedObjective(evaluate, space),
                params,
                np.random.default_rng(seed),
                stop=STOP_DEFAULTS["suspga"],
            ).objective
            for seed in range(10)
        ]
    assert max(found[True]) == pytest.approx(0.5, abs=1e-12)
    assert max(found[False]) > 0.9  # the test can tell: some seed missed the corner


def _stats(g, best, mean, std):
    return GenerationStats(g, best, mean, std, 0, 0, 0.0)


def test_stopping_rules():
    assert MaxGenerations(3).check([_stats(3, 1, 1, 1)]) == "max_generations"
    assert MaxGenerations(3).check([_stats(2, 1, 1, 1)]) is None
    assert Converged(1e-3).check([_stats(1, 100.0, 100.05, 0.05)]) == "converged"
    assert Converged(1e-3).check([_stats(1, 100.0, 100.5, 0.05)]) is None
    assert Converged(1e-3).check([_stats(1, 100.0, 100.05, 0.5)]) is None
    flat = [_stats(g, 5.0, 6.0, 1.0) for g in range(12)]
    assert Stalled(10, 1e-6).check(flat) == "stalled"
    assert Stalled(10, 1e-6).check(flat[:10]) is None
    improving = [_stats(g, 5.0 - g, 6.0, 1.0) for g in range(12)]
    assert Stalled(10, 1e-6).check(improving) is None
    rules = [MaxGenerations(20), Converged(1e-3), Stalled(10)]
    assert first_reason(rules, flat) == "stalled"


def _analytic(f) -> CachedObjective:
    space = DesignSpace(("ks", "cs"), np.array([0.0, 0.0]), np.array([1.0, 1.0]))

    def evaluate(designs):
        x = np.array([[d["ks"], d["cs"]] for d in designs])
        values = f(x[:, 0], x[:, 1])
        return SimpleNamespace(metrics={"objective": values}, failure=(None,) * len(values))

    return CachedObjective(evaluate, space)


@pytest.mark.parametrize("seed", range(4))
def test_model_stop_ends_a_smooth_interior_run_early_and_not_a_kinked_one(seed):
    """The default stop rules on a bowl (minimum 3 at (0.3, 0.7)): the quadratic fit
    confirms the best before the stall window would, and the run ends at the minimum.
    With a kink through the minimum the fit confirms only a population drawn within
    the tolerance of it (no quadratic fits |x| across a wider one)."""

    def bowl(ks, cs):
        return 3.0 + (ks - 0.3) ** 2 + 0.5 * (ks - 0.3) * (cs - 0.7) + 2 * (cs - 0.7) ** 2

    defaults = params_for("suspga", batch=2)
    with_model = STOP_DEFAULTS["suspga"]
    smooth = run_ga(_analytic(bowl), defaults, np.random.default_rng(seed), stop=with_model)
    assert smooth.stop_reason == "model_converged"
    assert smooth.objective <= 3.0 * (1 + 1e-5)
    without = dataclasses.replace(with_model, model_rtol=0.0)
    stalled = run_ga(_analytic(bowl), defaults, np.random.default_rng(seed), stop=without)
    assert stalled.stop_reason == "stalled"
    assert smooth.simulations < stalled.simulations
    kinked = run_ga(
        _analytic(lambda ks, cs: bowl(ks, cs) + np.abs(ks - 0.3)),
        defaults,
        np.random.default_rng(seed),
        stop=with_model,
    )
    assert kinked.objective <= 3.0 * (1 + 1e-4), kinked.stop_reason


def test_optimize_cli_json_reports_the_run(tmp_path):
    out, err = io.StringIO(), io.StringIO()
    log = tmp_path / "run.mcap"
    status = main(
        ["optimize", str(KNOWN), "--seed", "3", "--generations", "6", "--json", "--log", str(log)],
        out=out,
        err=err,
    )
    assert status == 0
    payload = json.loads(out.getvalue())
    assert set(payload) >= {
        "best",
        "objective",
        "metrics",
        "generations",
        "evaluations",
        "simulations",
        "wall_s",
        "stop_reason",
    }
    assert payload["generations"] <= 6 + 1  # and the final polish's
    assert read_log(log).generations[-1]["polish"]
    assert payload["objective"] == payload["metrics"]["objective"]
    # every requested design is in the log; each distinct one was simulated once
    individuals = read_log(log).individuals
    assert len(individuals) == payload["evaluations"]
    distinct = {tuple(i["genes"].values()) for i in individuals}
    assert payload["simulations"] == len(distinct) == sum(not i["cached"] for i in individuals)
    params = params_for("suspga")
    # two children a generation up to the polish, whose evaluations the log holds too
    gens = read_log(log).generations
    initial = params.population + 4  # and the box's corners
    ga_evaluations = initial + params.offspring * (payload["generations"] - 1)
    assert gens[-2]["evaluations"] == ga_evaluations
    assert payload["evaluations"] == gens[-1]["evaluations"] > ga_evaluations
    # the same run again gives the same answer; progress went to stderr as plain lines
    out2 = io.StringIO()
    main(
        ["optimize", str(KNOWN), "--seed", "3", "--generations", "6", "--json", "--no-log"],
        out=out2,
        err=io.StringIO(),
    )
    again = json.loads(out2.getvalue())
    assert again["best"] == payload["best"] and again["objective"] == payload["objective"]
    assert err.getvalue().count("\n") == payload["generations"] + 1
    assert err.getvalue().startswith("gen    0/6")
    lines = err.getvalue().splitlines()  # the polish's generation says so
    assert lines[-1].endswith("(polish)") and not any("polish" in line for line in lines[:-1])


def test_optimize_cli_table_and_flag_errors():
    out, err = io.StringIO(), io.StringIO()
    assert (
        main(
            ["optimize", str(KNOWN), "--generations", "2", "--quiet", "--no-log"], out=out, err=err
        )
        == 0
    )
    assert "best design" in out.getvalue() and "objective" in out.getvalue()
    assert err.getvalue() == ""
    for flags, words in (
        (["--population", "1"], "at least 2"),
        (["--population", "2"], "ga.elite"),
        (["--seed", "-1"], "must be in [0, 2^63)"),
    ):
        err = io.StringIO()
        assert main(["optimize", str(KNOWN), "--no-log", *flags], out=io.StringIO(), err=err) == 2
        assert words in err.getvalue() and err.getvalue().count("\n") == 1


def test_quadratic_child_is_suspgas_default_and_off_in_gaot_mode():
    assert params_for("suspga").quadratic and not params_for("gaot").quadratic
    gaot = config.from_mapping(sine_mapping(ga={"mode": "gaot"}))
    assert not gaot.ga.params.quadratic
    off = config.from_mapping(sine_mapping(ga={"quadratic": False}))
    assert not off.ga.params.quadratic
    assert off.ga.params.population == params_for("suspga").population


def test_survivors_are_the_best_distinct_designs_of_parents_and_children():
    x = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [2.0, 2.0], [4.0, 4.0], [5.0, 5.0]])
    f = np.array([3.0, 1.0, 2.0, 1.0, 0.5, 2.0])
    kept_x, kept_f = _survivors(x, f, 4)
    # sorted by objective; the copy of [2, 2] counts once; the tie 2.0 keeps the earlier row
    np.testing.assert_array_equal(kept_f, [0.5, 1.0, 2.0, 2.0])
    np.testing.assert_array_equal(kept_x, [[4, 4], [2, 2], [3, 3], [5, 5]])
    # copies come back only when there are too few distinct designs
    kept_x, kept_f = _survivors(x[[1, 3, 4]], f[[1, 3, 4]], 3)
    np.testing.assert_array_equal(kept_f, [0.5, 1.0, 1.0])


def test_steady_state_generation_keeps_a_distinct_population_that_never_worsens():
    problem = CachedObjective(Bowl(), SPACE)
    params = params_for("suspga", generations=40)
    best, sizes, distinct = [], [], []

    def watch(stats, ga):
        best.append(stats.best)
        sizes.append(len(ga.population))
        distinct.append(len(np.unique(ga.population, axis=0)))

    run_ga(problem, params, np.random.default_rng(2), stop=StopRules(0, 0), on_generation=[watch])
    assert all(b2 <= b1 for b1, b2 in itertools.pairwise(best))
    # the initial population and the box's four corners, then the best distinct mu
    assert sizes[0] == distinct[0] == params.population + 4
    assert set(sizes[1:]) == {params.population} and set(distinct[1:]) == {params.population}


def test_quadratic_child_is_not_a_design_the_population_already_holds():
    # a plane rising from the corner the population holds: the fit's minimum in its
    # trust region is that corner, exactly, so the last child is the GA's own instead
    # (the quadratic child draws no random numbers: both runs share one stream)
    runs = []
    for quadratic in (True, False):
        params = params_for("suspga", quadratic=quadratic)
        ga = GeneticAlgorithm(np.zeros(2), np.ones(2), params, np.random.default_rng(0))
        x = ga.ask()
        x[0] = [0.0, 0.0]
        ga._pending = x.copy()
        ga.tell(x.sum(axis=1))
        runs.append((ga, ga.ask()))
    (ga, with_fit), (_, without) = runs
    proposal = quadratic_minimum(ga.population, ga.objective, ga.low, ga.high)
    np.testing.assert_array_equal(proposal, [0.0, 0.0])
    assert not np.array_equal(without[-1], proposal)
    np.testing.assert_array_equal(with_fit, without)


def test_default_population_is_the_quadratic_fits_support():
    assert [default_population("suspga", d) for d in (1, 2, 3, 4)] == [8, 8, 12, 17]
    assert default_population("gaot", 4) == 100
    two = config.from_mapping(sine_mapping())
    three = config.from_mapping(sine_mapping(design__kt=[150000.0, 250000.0]))
    assert two.ga.params.population == 8 and three.ga.params.population == 12
    fixed = config.from_mapping(sine_mapping(design__kt=[1e5, 2e5], ga={"population": 9}))
    assert fixed.ga.params.population == 9
