"""The polish's edge search on a curved constraint edge, against the optimum in closed
form: a linear objective over a disc, whose minimum is where the gradient points into
the disc's centre. The compass search alone stalls on such an edge (its steps leave the
disc and the penalty refuses them); the edge search follows it. An edge with two local
minima: the edge search ends in the one it starts by, the polish's other starts find
the better. An edge with a ripple in front of its minimum: the edge search's wide radius
carries it past. The compass hands a design on an edge to the edge search."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from suspga.optim.driver import POLISH_STEP, _final_polish
from suspga.optim.polish import EDGE_SPREAD, compass_search, edge_search, on_edge, other_starts
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.ride.objectives import Constraint, ObjectiveSpec, design_parts, objective

CENTRE, RADIUS, SLOPE = np.array([1.0, 1.0]), 0.5, np.array([1.0, 2.0])
# minimise x + 2 y inside the disc: the optimum is the centre less the radius along SLOPE
OPTIMUM = CENTRE - RADIUS * SLOPE / np.linalg.norm(SLOPE)
F_OPTIMUM = float(SLOPE @ OPTIMUM)
SPEC = ObjectiveSpec(
    kind="weighted",
    weights={"cost": 1.0},
    constraints=(Constraint("spread", high=RADIUS**2),),
)


def problem(spec: ObjectiveSpec = SPEC) -> CachedObjective:
    def evaluate(designs):
        x = np.array([[d["x"], d["y"]] for d in designs])
        metrics = {"cost": x @ SLOPE, "spread": ((x - CENTRE) ** 2).sum(axis=1)}
        metrics["objective"] = objective(metrics, spec)
        return SimpleNamespace(metrics=metrics, failure=(None,) * len(designs))

    space = DesignSpace(("x", "y"), np.zeros(2), np.full(2, 2.0))
    return CachedObjective(evaluate, space, parts=design_parts(spec))


START = np.array([1.0, 0.5])  # on the edge, below the centre: 6 % above the optimum


def test_the_compass_alone_stalls_on_the_curved_edge():
    p = problem()
    f0 = float(p(START[None])[0])
    _, f = compass_search(p, START, f0, step=0.02, min_step=0.001, diagonals=True)
    assert f > F_OPTIMUM * 1.05


def test_the_edge_search_follows_the_edge_to_the_optimum():
    p = problem()
    f0 = float(p(START[None])[0])
    assert on_edge(p, START)
    x, f = edge_search(p, START, f0, step=0.02, min_step=1e-4, max_simulations=500)
    assert f == pytest.approx(F_OPTIMUM, rel=1e-4)
    np.testing.assert_allclose(x, OPTIMUM, atol=2e-3)
    assert p.lookup(x)[0] == f  # the answer is a design it evaluated, penalty and all
    assert p.simulations <= 200


def test_the_edge_search_keeps_to_its_budget():
    p = problem()
    f0 = float(p(START[None])[0])
    _, f = edge_search(p, START, f0, step=0.02, min_step=1e-4, max_simulations=5)
    assert p.simulations <= 1 + 5
    assert f <= f0


def test_an_objective_without_constraints_has_no_edge():
    spec = ObjectiveSpec(kind="weighted", weights={"cost": 1.0})
    p = problem(spec)
    assert p.parts is None and not on_edge(p, START)
    inside = problem()
    assert not on_edge(inside, CENTRE)  # a bound far from being reached


def floor(x: np.ndarray) -> np.ndarray:
    """A wavy floor over [0, 2]: local minima 0.225 near x = 0.5 and 0.275 near 1.5."""
    return 0.5 + 0.3 * np.cos(2 * np.pi * x) + 0.05 * x


def above(floor_of) -> CachedObjective:
    """Minimise y over the box [0, 2]^2 above a floor (clearance y / floor(x) >= 1)."""
    spec = ObjectiveSpec(
        kind="weighted", weights={"height": 1.0}, constraints=(Constraint("clearance", low=1.0),)
    )

    def evaluate(designs):
        x = np.array([[d["x"], d["y"]] for d in designs])
        metrics = {"height": x[:, 1], "clearance": x[:, 1] / floor_of(x[:, 0])}
        metrics["objective"] = objective(metrics, spec)
        return SimpleNamespace(metrics=metrics, failure=(None,) * len(designs))

    space = DesignSpace(("x", "y"), np.zeros(2), np.full(2, 2.0))
    return CachedObjective(evaluate, space, parts=design_parts(spec))


def wavy() -> CachedObjective:
    """Minimise y above the wavy floor."""
    return above(floor)


BY_THE_WORSE = np.array([1.5, 0.28])  # on the edge above the worse minimum


def test_the_edge_search_ends_in_the_minimum_it_starts_by():
    p = wavy()
    f0 = float(p(BY_THE_WORSE[None])[0])
    _, f = edge_search(p, BY_THE_WORSE, f0, step=0.02, min_step=1e-4, max_simulations=400)
    assert f > 0.27


def test_the_polish_starts_again_from_the_runs_other_good_designs():
    p = wavy()
    p(np.array([[0.45, 0.6], [0.55, 0.7], [1.45, 0.4]]))  # what the GA had seen
    f0 = float(p(BY_THE_WORSE[None])[0])
    _, f = _final_polish(p, 1, BY_THE_WORSE, f0, POLISH_STEP, budget=400)
    assert f == pytest.approx(float(floor(np.linspace(0.4, 0.6, 20001)).min()), rel=1e-3)


def test_the_other_starts_are_the_best_designs_far_apart():
    p = wavy()
    designs = np.array([[0.45, 0.6], [0.5, 0.62], [0.55, 0.7], [1.45, 0.4], [1.0, 1.9]])
    p(designs)
    p(np.array([[1.0, 0.01]]))  # infeasible: penalised, but finite
    starts = other_starts(p, BY_THE_WORSE)
    space = p.space
    chosen = space.normalise(np.vstack([BY_THE_WORSE, starts]))
    gaps = np.abs(chosen[:, None] - chosen[None]).max(axis=2)
    assert np.all(gaps[np.triu_indices(len(chosen), 1)] > EDGE_SPREAD)
    np.testing.assert_array_equal(starts[0], [0.45, 0.6])  # the best far from the start
    values = [p.lookup(s)[0] for s in starts]
    assert values == sorted(values)


def rippled_floor(x: np.ndarray) -> np.ndarray:
    """A floor falling to the right with a ripple on it, a few per cent of the box wide
    (a sampled controller's decisions put such ripples on an edge): a local minimum in
    front of it near x = 0.67, the lowest at the right bound."""
    return 1.0 - 0.2 * x + 0.05 * np.exp(-(((x - 0.75) / 0.04) ** 2))


def rippled() -> CachedObjective:
    """Minimise y above the rippled floor."""
    return above(rippled_floor)


ON_A_RIPPLE = np.array([0.6, float(rippled_floor(np.array([0.6]))[0]) + 1e-3])
LOWEST = float(rippled_floor(np.linspace(1.9, 2.0, 10001)).min())


@pytest.mark.parametrize("wide", [None, 0.2])
def test_a_wide_radius_follows_a_rippled_edge_past_its_ripples(wide):
    p = rippled()
    f0 = float(p(ON_A_RIPPLE[None])[0])
    x, f = edge_search(p, ON_A_RIPPLE, f0, step=0.02, min_step=1e-4, max_simulations=600,
                       wide=wide)  # fmt: skip
    if wide is None:  # a 2 % radius's linear models fit one ripple and stop in it
        assert x[0] < 0.75 and f > LOWEST + 0.1
    else:
        assert f == pytest.approx(LOWEST, abs=2e-3)


def test_the_compass_stops_where_until_first_holds():
    spec = ObjectiveSpec(kind="weighted", weights={"cost": 1.0})
    p = problem(spec)  # x + 2 y over the box, no constraint: it walks to the origin
    start = np.array([1.5, 1.5])
    f0 = float(p(start[None])[0])
    x, _ = compass_search(p, start, f0, step=0.1, min_step=0.001, until=lambda x: x[1] < 1.0)
    assert x[1] < 1.0 and x[1] > 0.5  # the first move across y = 1, not the walk's end
    full, _ = compass_search(problem(spec), start, f0, step=0.1, min_step=0.001)
    np.testing.assert_allclose(full, [0.0, 0.0], atol=1e-9)


def test_the_polish_hands_the_compass_over_to_the_edge_search_at_the_edge():
    p = problem()
    inside = CENTRE + np.array([0.1, 0.1])  # off the edge: the compass walks to it
    f0 = float(p(inside[None])[0])
    _, f = _final_polish(p, 1, inside, f0, POLISH_STEP, budget=150)
    assert f == pytest.approx(F_OPTIMUM, rel=1e-3)
    assert p.simulations <= 1 + 150 + 150
