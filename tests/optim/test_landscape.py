"""The landscape's optimum against a dense reference grid, on analytic objectives whose
optimum lies on a bound, in a corner, on a kink and on a constraint's slanted edge."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from suspga.optim.polish import compass_search
from suspga.optim.problem import CachedObjective, DesignSpace
from suspga.reference.landscape import landscape, profile_search

SPACE = DesignSpace(("ks", "cs"), np.array([40000.0, 10000.0]), np.array([170000.0, 140000.0]))

OBJECTIVES = {
    # the optimum below the ks bound, on a kink in cs between grid lines
    "bound and kink": lambda ks, cs: ((ks - 30000) / 1e4) ** 2 + np.abs(cs - 77777) / 1e4 + 10,
    # a corner: both genes want to go below their bounds
    "corner": lambda ks, cs: (ks / 1e5) ** 2 + (cs / 1e5) ** 1.5 + 1,
    # two basins: the grid's best cell is in the shallower one's neighbourhood
    "two basins": lambda ks, cs: (
        5.0
        - 1.0 * np.exp(-(((ks - 60000) / 8000) ** 2 + ((cs - 30000) / 8000) ** 2))
        - 1.02 * np.exp(-(((ks - 151111) / 2500) ** 2 + ((cs - 118888) / 2500) ** 2))
    ),
}


def edge(slope, bend, lift):
    """A penalised constraint (the suite's static penalty) whose edge crosses the box at a
    slant: in normalised genes (a, b), the objective 1 + b + lift (a - 0.3)^2 wants b
    low, b >= 0.5 + slope (a - 0.3) + bend (a - 0.3)^2 holds it up, and the optimum lies
    on that edge, where no step of one gene, nor of both by the same amount, improves."""

    def f(ks, cs):
        a, b = SPACE.normalise(np.stack([ks, cs], axis=-1)).T
        limit = 0.5 + slope * (a - 0.3) + bend * (a - 0.3) ** 2
        return 1 + b + lift * (a - 0.3) ** 2 + 50 * np.maximum(limit - b, 0)

    return f


# three of these four edges the grid and pattern search alone ended 0.5-0.8 % above
OBJECTIVES |= {
    "edge, shallow and bent": edge(-0.25, 1.0, 0.3),
    "edge, slanted": edge(-0.7, 0.0, 0.3),
    "edge, steep": edge(-1.5, 0.0, 1.0),
    "edge, rising": edge(0.3, 1.0, 1.0),
}


def as_problem(f):
    def evaluate(designs):
        x = np.array([[d["ks"], d["cs"]] for d in designs])
        values = f(x[:, 0], x[:, 1])
        return SimpleNamespace(metrics={"objective": values}, failure=(None,) * len(values))

    return CachedObjective(evaluate, SPACE)


@pytest.mark.parametrize("name", sorted(OBJECTIVES))
def test_landscape_optimum_within_a_hundredth_of_a_percent_of_a_dense_grid(name):
    f = OBJECTIVES[name]
    ks, cs = np.meshgrid(
        np.linspace(40000, 170000, 2601), np.linspace(10000, 140000, 2601), indexing="ij"
    )
    dense = float(np.min(f(ks, cs)))
    land = landscape(as_problem(f), grid=41)
    assert land.optimum_objective <= dense * (1 + 1e-4), (land.optimum_objective, dense)
    assert land.optimum_objective <= land.grid_best_objective


def test_a_bound_optimum_lands_on_the_bound():
    land = landscape(as_problem(OBJECTIVES["bound and kink"]), grid=41)
    assert land.optimum[0] == 40000.0  # exactly on the bound, not short of it
    assert land.optimum[1] == pytest.approx(77777, abs=1.0)  # on the kink


def test_the_diagonal_compass_search_follows_a_ridge_the_axes_cannot():
    """A kink along the diagonal of the normalised box: a step in one gene alone leaves
    the ridge and costs more than it gains, so the plain search stops where it starts;
    the diagonal steps walk the ridge to its lowest point u = (0.8, 0.8)."""

    def f(ks, cs):
        a, b = SPACE.normalise(np.stack([ks, cs], axis=-1)).T
        return 10 * np.abs(a - b) + (a + b - 1.6) ** 2 + 1

    start = SPACE.denormalise(np.array([0.3, 0.3]))
    found = {}
    for diagonals in (False, True):
        problem = as_problem(f)
        found[diagonals] = compass_search(
            problem, start, float(f(*start)), step=0.02, min_step=1e-7, diagonals=diagonals
        )
    np.testing.assert_array_equal(found[False][0], start)  # stuck at the start
    u = SPACE.normalise(found[True][0])
    np.testing.assert_allclose(u, [0.8, 0.8], atol=1e-5)
    assert found[True][1] == pytest.approx(1.0, abs=1e-4)


def test_a_polish_that_improves_nothing_returns_the_start_bit_for_bit():
    """The study looks its final design up in the cache by its exact bytes; a start whose
    round trip through the normalised coordinates moves it by an ulp (this one, found
    when a wide run's polish confirmed its best) must come back unchanged."""
    space = DesignSpace(("ks", "cs"), np.array([10000.0, 500.0]), np.array([80000.0, 6000.0]))
    start = np.array([14804.956141739181, 2262.6448776970587])
    assert not np.array_equal(space.denormalise(space.normalise(start)), start)
    bowl = {"ks": start[0], "cs": start[1]}

    def evaluate(designs):
        f = np.array([sum(((d[k] - v) / v) ** 2 for k, v in bowl.items()) for d in designs])
        return SimpleNamespace(metrics={"objective": f}, failure=(None,) * len(f))

    for search in (
        lambda p: compass_search(p, start, 0.0, step=0.02, min_step=1e-3, width=32),
        lambda p: compass_search(p, start, 0.0, step=0.02, min_step=1e-3, diagonals=True),
        lambda p: profile_search(p, start, 0.0, width=0.05),
    ):
        problem = CachedObjective(evaluate, space)
        problem(start[None, :])
        x, f = search(problem)
        assert x.tobytes() == start.tobytes() and f == 0.0
        assert problem.lookup(x) is not None
