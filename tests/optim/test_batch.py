"""Batches as wide as the executor: a width of one or two is the narrow GA, a wide batch
fills every round and needs fewer of them, on analytic objectives whose optimum is known
(on a bound and a kink; at the bottom of a curved valley)."""

from __future__ import annotations

import dataclasses
import io
import itertools
import json
import statistics
from types import SimpleNamespace

import numpy as np
import pytest

from suspga.cli import main
from suspga.log.reader import read_log
from suspga.optim.driver import STOP_DEFAULTS, StopRules, run_ga
from suspga.optim.ga import GeneticAlgorithm, children, params_for
from suspga.optim.polish import compass_certifies, compass_search
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.optim.termination import Stalled
from suspga.sim.rollout import default_threads
from tests.conftest import DATA

KNOWN = DATA / "known_optimum.yaml"

SPACE = DesignSpace(("ks", "cs"), np.array([40000.0, 10000.0]), np.array([170000.0, 140000.0]))

# name -> (objective of ks, cs; its minimum over SPACE, worked out by hand)
OBJECTIVES = {
    # ks wants to go below its bound (the minimum on ks = 40,000); a kink at cs = 77,777
    "bound and kink": (
        lambda ks, cs: ((ks - 30000) / 1e4) ** 2 + np.abs(cs - 77777) / 1e4 + 10,
        11.0,
    ),
    # a long curved valley (Rosenbrock's, scaled): minimum 1 at ks = 105,000, cs = 75,000
    "curved valley": (
        lambda ks, cs: (
            1.0
            + (1 - (ks - 40000) / 65000) ** 2
            + 20 * ((cs - 10000) / 65000 - ((ks - 40000) / 65000) ** 2) ** 2
        ),
        1.0,
    ),
}


def as_problem(f) -> CachedObjective:
    def evaluate(designs):
        x = np.array([[d["ks"], d["cs"]] for d in designs])
        values = f(x[:, 0], x[:, 1])
        return SimpleNamespace(metrics={"objective": values}, failure=(None,) * len(values))

    return CachedObjective(evaluate, SPACE)


def run(name: str, batch: int, seed: int):
    f, _ = OBJECTIVES[name]
    params = params_for("suspga", batch=batch)
    return run_ga(as_problem(f), params, np.random.default_rng(seed), stop=STOP_DEFAULTS["suspga"])


def test_a_batch_of_one_or_two_is_the_narrow_ga():
    """(So a run on one core or two is the same run.)"""
    runs = [run("curved valley", batch, seed=3) for batch in (0, 1, 2)]
    first = runs[0]
    for other in runs[1:]:
        np.testing.assert_array_equal(other.best, first.best)
        assert [dataclasses.replace(h, elapsed_s=0) for h in other.history] == [
            dataclasses.replace(h, elapsed_s=0) for h in first.history
        ]
    assert children(params_for("suspga", batch=2)) == 2


def test_every_generation_fills_the_batch():
    params = params_for("suspga", batch=12)
    ga = GeneticAlgorithm(SPACE.low, SPACE.high, params, np.random.default_rng(0))
    f, _ = OBJECTIVES["curved valley"]
    for _ in range(6):
        x = ga.ask()
        assert len(x) >= 12
        assert np.all((x >= SPACE.low) & (x <= SPACE.high))
        ga.tell(f(x[:, 0], x[:, 1]))
    assert len(ga.population) == 24  # two survivors per child, more than population 8


@pytest.mark.parametrize("name", sorted(OBJECTIVES))
def test_wide_batches_reach_the_optimum_in_fewer_rounds(name):
    _, minimum = OBJECTIVES[name]
    rounds = {}
    for batch in (2, 32):
        results = [run(name, batch, seed) for seed in range(6)]
        for r in results:
            assert r.objective <= minimum * 1.005, (batch, r.objective)
        rounds[batch] = statistics.median(r.rounds for r in results)
    # at least half the rounds (measured: 24.5 -> 10 on the bound and kink, 47.5 -> 11.5
    # in the valley; 3-fold on both before the model stop shortened the narrow runs)
    assert rounds[32] * 2 <= rounds[2], rounds


def test_a_wide_compass_search_lands_on_the_bound_in_fewer_rounds():
    f, minimum = OBJECTIVES["bound and kink"]
    start = np.array([90000.0, 30000.0])
    found = {}
    for width in (1, 32):
        problem = as_problem(f)
        x, fx = compass_search(
            problem, start, float(f(*start)), step=0.02, min_step=1e-6, width=width
        )
        found[width] = (fx, problem.rounds, x)
    for fx, _, x in found.values():
        assert x[0] == SPACE.low[0]  # on the bound exactly
        assert fx == pytest.approx(minimum, rel=1e-5)
    assert found[32][1] * 2 <= found[1][1], found


@pytest.mark.parametrize("width", [1, 8, 32])
def test_a_polish_at_the_minimum_tries_every_halving_down_to_the_least(width):
    """At a smooth minimum nothing improves: the search still tries each gene up and down
    at its longest step and at the last halving at or above ``min_step`` (2 % / 16 =
    0.125 %), in as many rounds as its lengths need: at width 1 each of the five
    halvings takes a round along the axes and one across them, at width 8 two halvings
    share those two rounds, and at width 32 one round holds every direction at four
    lengths spread from 4 % to 0.125 % of the range."""
    f, _ = OBJECTIVES["curved valley"]
    tried = []

    def bowl(ks, cs):
        tried.extend(zip(ks, cs, strict=True))
        return f(ks, cs)

    problem = as_problem(bowl)
    start = np.array([105000.0, 75000.0])  # the valley's minimum
    x, fx = compass_search(
        problem, start, float(f(*start)), step=0.02, min_step=0.001, width=width, diagonals=True
    )
    assert np.array_equal(x, start) and fx == 1.0
    steps = {abs(k - start[0]) / (SPACE.high[0] - SPACE.low[0]) for k, c in tried if c == start[1]}
    assert min(steps) == pytest.approx(0.02 / 16)
    assert max(steps) == pytest.approx(0.02 if width < 32 else 0.04)
    assert problem.rounds == {1: 10, 8: 6, 32: 1}[width]


def test_the_stall_window_counts_children_not_generations():
    rules = StopRules(stall_generations=12, stall_rtol=1e-5)

    def window(children: int) -> int:
        (stall,) = [r for r in rules.rules(100, children) if isinstance(r, Stalled)]
        return stall.generations

    assert window(0) == 12  # the narrow GA
    assert window(8) == 5  # 8 children a generation: 5 generations hold 40 children
    assert window(32) == 2  # 32 children a generation: 2 generations hold 64
    assert window(128) == 2  # never fewer than two generations
    assert window(3) == 12  # nor more than the narrow GA's
    narrow = dataclasses.replace(rules, stall_generations=2)
    assert [r.generations for r in narrow.rules(100, 32) if isinstance(r, Stalled)] == [2]
    # a run that checks a stall with a polish round: that round is the window's last
    (checked,) = [r for r in rules.rules(100, 32, checked=True) if isinstance(r, Stalled)]
    assert checked.generations == 1


@pytest.mark.parametrize("diagonals", [False, True])
def test_a_polish_certifies_in_one_round_exactly_when_compass_certifies_says_so(diagonals):
    """At a minimum nothing improves: the search ends after one round for exactly the
    widths ``compass_certifies`` names (every direction at four lengths at least)."""
    f, _ = OBJECTIVES["curved valley"]
    start = np.array([105000.0, 75000.0])  # the valley's minimum
    certified = []
    for width in (1, 2, 8, 15, 16, 24, 31, 32, 40, 64):
        problem = as_problem(f)
        compass_search(
            problem, start, 1.0, step=0.02, min_step=0.001, width=width, diagonals=diagonals
        )
        assert (problem.rounds == 1) == compass_certifies(2, width, diagonals), width
        if problem.rounds == 1:
            certified.append(width)
    assert certified[0] == (16 if not diagonals else 32)  # 4 lengths x 4 or 8 directions


def _records(problem: CachedObjective) -> list[tuple]:
    """Every design ``problem`` simulates from now on, in order (a listener)."""
    fresh: list[tuple] = []
    problem.listeners.append(
        lambda records: fresh.extend(
            (r.genes, r.objective, dict(r.metrics), r.failure) for r in records if not r.cached
        )
    )
    return fresh


def _improved(before, after) -> bool:
    return before.best - after.best > STOP_DEFAULTS["suspga"].stall_rtol * abs(after.best)


@pytest.mark.parametrize("name", sorted(OBJECTIVES))
def test_a_wide_run_checks_each_stall_with_one_polish_round(name):
    """At W = 32 a generation that does not improve is followed by one polish round (a
    certificate, ``compass_certifies``): the run ends there if that round improves
    nothing, else the GA goes on from the design it found. A run resumed after any
    generation, a check included, is the uninterrupted run."""
    f, minimum = OBJECTIVES[name]
    params = params_for("suspga", batch=32)
    stop = STOP_DEFAULTS["suspga"]
    went_on = 0
    for seed in range(4):
        problem = as_problem(f)
        fresh = _records(problem)
        states, counts = [], []

        def keep(stats, ga, fresh=fresh, states=states, counts=counts):
            states.append(ga.snapshot())
            counts.append(len(fresh))

        whole = run_ga(problem, params, np.random.default_rng(seed), stop=stop,
                       on_generation=[keep])  # fmt: skip
        h = whole.history
        assert whole.objective <= minimum * 1.005 and whole.stop_reason == "stalled"
        assert h[-1].polish and not _improved(h[-2], h[-1])  # the last check found nothing
        assert h[-1].rounds == h[-2].rounds + 1  # in one round
        for k in range(1, len(h)):
            if h[k].polish:  # a check follows a generation that improved nothing
                assert not h[k - 1].polish and not _improved(h[k - 2], h[k - 1])
                if k < len(h) - 1:  # a check that improved: the GA went on
                    assert _improved(h[k - 1], h[k])
                    went_on += 1
        for k in range(len(h) - 1):  # resumed after generation k, whatever it was
            again = as_problem(f)
            again.preload(fresh[: counts[k]], evaluations=h[k].evaluations,
                          simulations=h[k].simulations, rounds=h[k].rounds)  # fmt: skip
            resumed = run_ga(again, params, np.random.default_rng(seed), stop=stop,
                             resume=(states[k], h[: k + 1]))  # fmt: skip
            assert resumed.objective == whole.objective and resumed.rounds == whole.rounds
            np.testing.assert_array_equal(resumed.best, whole.best)
            assert [dataclasses.replace(g, elapsed_s=0) for g in resumed.history] == [
                dataclasses.replace(g, elapsed_s=0) for g in h
            ], (seed, k)
    assert went_on > 0  # some check improved and the GA went on


def test_the_batch_is_the_executors_width_unless_fixed(tmp_path):
    """``suspga optimize``: the local executor's width is the machine's cores, whatever
    the thread count (which never changes a run); ``--batch`` fixes the width; the log
    records it and the rounds."""
    runs = {}
    for label, extra in {
        "1 thread": ["--threads", "1"],
        "2 threads": ["--threads", "2"],
        "batch 6": ["--threads", "1", "--batch", "6"],
    }.items():
        log = tmp_path / f"{label}.mcap"
        out = io.StringIO()
        args = ["optimize", str(KNOWN), "--seed", "2", "--generations", "4", "--json"]
        assert main([*args, "--log", str(log), *extra], out=out, err=io.StringIO()) == 0
        runs[label] = (json.loads(out.getvalue()), read_log(log))
    cores = default_threads()
    for label, width in (("1 thread", cores), ("2 threads", cores), ("batch 6", 6)):
        payload, record = runs[label]
        assert payload["batch"] == width
        assert json.loads(record.metadata["settings"])["ga"]["batch"] == width
        rounds = [g["rounds"] for g in record.generations]
        assert rounds[0] == 1 and rounds[-1] == payload["rounds"]
        assert all(b >= a for a, b in itertools.pairwise(rounds))
    narrow, other_narrow = runs["1 thread"][0], runs["2 threads"][0]
    for key in ("best", "objective", "evaluations", "simulations", "rounds"):
        assert narrow[key] == other_narrow[key], key
    # a wide generation: 2 x 6 initial designs and the box's 4 corners, then 6 children
    gens = runs["batch 6"][1].generations
    assert [g["evaluations"] for g in gens[:3]] == [16, 22, 28]
