"""Ground truth for two genes: the objective on a grid, polished from its best cells.

The grid's best cell need not be the optimum's cell (a penalty kink, a second basin),
and a quasi-Newton polish stops short of a bound or a kink, so the polish starts from
the grid's best local minima and each L-BFGS-B result is refined by a bound-aware
compass search (steps clipped onto the bounds, across gene pairs too, halved down to
1e-9 of the range). A pattern search still stops on a constraint's edge that crosses
the axes at a slant (every step it tries leaves the edge), so the best of those
polishes ends with a profile search: nested bounded Brent line searches, one gene
outside and the other inside, in both orders, which follow an edge of any slope."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from suspga.optim.baselines import local_search
from suspga.optim.polish import compass_search
from suspga.optim.problem import CachedObjective


@dataclass(frozen=True)
class Landscape:
    """The objective over a grid of a 2-gene design space.

    Attributes:
        names: the two gene names.
        axes: two (grid,) arrays of gene values, SI units.
        values: (grid, grid) objective, ``values[i, j]`` at (axes[0][i], axes[1][j]).
        grid_best: (2,) best grid point.
        grid_best_objective: its objective.
        optimum: (2,) the polished optimum.
        optimum_objective: its objective.
    """

    names: tuple[str, str]
    axes: tuple[np.ndarray, np.ndarray]
    values: np.ndarray
    grid_best: np.ndarray
    grid_best_objective: float
    optimum: np.ndarray
    optimum_objective: float


def landscape(problem: CachedObjective, *, grid: int = 41, starts: int = 4) -> Landscape:
    """Evaluates a ``grid`` x ``grid`` lattice over the bounds and polishes it.

    Args:
        problem: the objective over exactly two genes.
        grid: points per axis (at least 3).
        starts: how many of the grid's best local minima the polish starts from.

    Returns:
        The landscape and its true optimum (the best of the grid and every polish).
    """
    space = problem.space
    if space.dim != 2:
        raise ValueError(f"a landscape needs exactly two free genes, the scenario has {space.dim}")
    axes = tuple(np.linspace(space.low[k], space.high[k], grid) for k in range(2))
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
    values = problem(mesh).reshape(grid, grid)
    i = int(np.argmin(values))
    grid_best, grid_f = mesh[i], float(values.flat[i])
    optimum, optimum_f = grid_best, grid_f
    for cell in _best_minima(values, starts):
        start = mesh[cell]
        polished = local_search(problem, start, step=0.1 / (grid - 1))
        x, f = (polished.best, polished.objective)
        if not f < float(values.flat[cell]):
            x, f = start, float(values.flat[cell])
        x, f = compass_search(problem, x, f, step=1.0 / (grid - 1), diagonals=True)
        if f < optimum_f:
            optimum, optimum_f = x, f
    optimum, optimum_f = profile_search(problem, optimum, optimum_f, width=2.0 / (grid - 1))
    return Landscape(
        names=(space.names[0], space.names[1]),
        axes=axes,
        values=values,
        grid_best=grid_best,
        grid_best_objective=grid_f,
        optimum=optimum,
        optimum_objective=optimum_f,
    )


def profile_search(
    problem: CachedObjective,
    start: np.ndarray,
    f_start: float,
    *,
    width: float,
    xatol: float = 1e-4,
) -> tuple[np.ndarray, float]:
    """Minimises a two-gene objective near ``start`` by its profile: in normalised
    coordinates, the outer gene by a bounded Brent search over start +- ``width``, each of
    its trials the minimum over the inner gene by another within +- 2 ``width`` of the
    start's (a box bound in reach is also tried exactly); then the same with the genes'
    roles swapped, from the best found. A line search in each gene needs no direction
    that stays on a slanted edge, so it follows a kink a pattern search stops on.

    Args:
        problem: the objective over exactly two genes.
        start: (2,) genes, SI units.
        f_start: their objective.
        width: the outer search's half-width, of each gene's range.
        xatol: each line search's tolerance, of the range.

    Returns:
        (the best genes evaluated, their objective), ``start`` if nothing was better.
    """
    space = problem.space
    best_x, best_f = np.array(start, dtype=float), float(f_start)
    best_u = space.normalise(best_x)

    def value(u: np.ndarray) -> float:
        nonlocal best_x, best_u, best_f
        x = space.denormalise(u[None, :])
        v = float(problem(x)[0])
        if v < best_f:
            best_x, best_u, best_f = x[0], u.copy(), v
        return v if np.isfinite(v) else float(np.finfo(float).max)

    def line_min(func, centre: float, half: float) -> float:
        lo, hi = max(0.0, centre - half), min(1.0, centre + half)
        found = optimize.minimize_scalar(
            func, bounds=(lo, hi), method="bounded", options={"xatol": xatol}
        )
        # bounded Brent never tries its ends: a bound in reach is tried exactly
        return min([float(found.fun), *(func(e) for e in (lo, hi) if e in (0.0, 1.0))])

    def search(outer: int) -> None:
        inner, centre = 1 - outer, best_u.copy()

        def point(a: float, b: float) -> float:
            u = centre.copy()
            u[outer], u[inner] = a, b
            return value(u)

        def profile(a: float) -> float:
            return line_min(lambda b: point(a, b), centre[inner], 2.0 * width)

        line_min(profile, centre[outer], width)

    search(0)
    search(1)
    return best_x, best_f


def _best_minima(values: np.ndarray, count: int) -> list[int]:
    """Flat indices of the grid's best cells that are no worse than their eight
    neighbours (local minima), best first, at most ``count`` (the best cell first)."""
    padded = np.pad(values, 1, constant_values=np.inf)
    n, m = values.shape
    around = [padded[1 + di : 1 + di + n, 1 + dj : 1 + dj + m]
              for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]  # fmt: skip
    minima = np.flatnonzero((values <= np.minimum.reduce(around)).ravel())
    order = minima[np.argsort(values.ravel()[minima], kind="stable")]
    best = int(np.argmin(values))
    return [best, *[int(c) for c in order if c != best]][:count]
