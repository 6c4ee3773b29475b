"""The polish's edge search on a curved constraint edge, against the optimum in closed
form: a linear objective over a disc, whose minimum is where the gradient points into
the disc's centre. The compass search alone stalls on such an edge (its steps leave the
disc and the penalty refuses them); the edge search follows it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from suspga.optim.polish import compass_search, edge_search, on_edge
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
