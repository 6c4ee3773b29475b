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


def compass_search(
    problem: CachedObjective,
    start: np.ndarray,
    f_start: float,
    *,
    step: float,
    min_step: float = 1e-9,
    width: int = 1,
    diagonals: bool = False,
    rounds: int | None = None,
) -> tuple[np.ndarray, float]:
    """A bound-aware compass (pattern) search in normalised coordinates: from the
    point, try each gene up and down by ``step`` of its range (clipped onto the
    bounds), move to the best improvement, else halve the step; stop below
    ``min_step``. It needs no gradient, so it walks along a bound and settles on a
    kink.

    A batch of ``width`` designs (an executor's width) holds m = width // 2d step
    lengths at once, up and down each gene: the step, half of it, a quarter ...,
    and from m = 4 also twice and four times the step (capped at half the range), so
    that a long walk to a bound takes a few rounds; when m >= 4 lengths cannot hold
    every halving left down to ``min_step``, they spread evenly (in log) from the
    longest to the last halving, so that a round that improves nothing ends the search
    (a converged wide polish costs one round, not two). The search moves to the best
    improvement and goes on from the step that made it, or from the shortest step
    halved when none did. m = 1 is the plain search, one round per halving; each round
    is one call of ``problem``.

    With ``diagonals``, a round in which no gene's step improves is followed by one
    that moves two genes at once (each pair up/down, up/up ...) by the same steps
    before the step is halved; a diagonal success doubles the step (up to ``step``),
    so that the search follows a ridge across the axes, such as a constraint's edge
    that lowering one gene alone crosses. A batch with room for every direction at two
    lengths or more tries the pairs in every round instead.

    ``rounds``: stop after this many rounds (None: when the step falls below
    ``min_step``); a width for which :func:`compass_certifies` holds needs one round
    to show that nothing near the point is better.

    Returns:
        (the best genes, their objective): the very array evaluated, or a copy of
        ``start`` when nothing improved (so that the problem's cache holds it, bit for
        bit; a round trip through the normalised coordinates may move it by an ulp).
    """
    space = problem.space
    x, f = np.array(start, dtype=float), float(f_start)
    u = space.normalise(x)
    axes, across, lengths = _pattern(space.dim, width, diagonals)
    longer = min(2, lengths // 4)  # steps longer than h in a wide batch
    h, directions = step, axes
    left = np.inf if rounds is None else rounds
    while h >= min_step and left > 0:
        left -= 1
        scales = _lengths(h, longer, lengths, min_step)
        trial = np.clip(u + (scales[:, None, None] * directions).reshape(-1, space.dim), 0.0, 1.0)
        scale_of = np.repeat(scales, len(directions))
        moved = np.any(trial != u, axis=1)
        trial, scale_of = trial[moved], scale_of[moved]
        designs = space.denormalise(trial)
        values = problem(designs) if len(trial) else np.empty(0)
        k = int(np.argmin(values)) if len(values) else -1
        if k >= 0 and values[k] < f:
            x, u, f, h = designs[k], trial[k], float(values[k]), float(scale_of[k])
            if directions is across:
                h = min(2.0 * h, step)
            directions = axes
        elif across is not None and directions is axes:
            directions = across  # the same steps across two genes, then halve
        else:
            h, directions = float(scales[-1]) / 2.0, axes
    return x, f


def compass_certifies(dim: int, width: int, diagonals: bool) -> bool:
    """Whether a :func:`compass_search` of this batch ``width`` over ``dim`` genes ends
    after one round that improves nothing: every direction (and pair, with
    ``diagonals``) at four step lengths or more in one batch, its lengths reaching the
    last halving (:func:`_lengths`). Such a round is a certificate: nothing within the
    polish's steps of the point is better (two genes with diagonals: width 32 or more)."""
    _, across, lengths = _pattern(dim, width, diagonals)
    return across is None and lengths >= 4


def _pattern(dim: int, width: int, diagonals: bool) -> tuple[np.ndarray, np.ndarray | None, int]:
    """A compass search's directions in normalised coordinates: (the directions a round
    tries, (2d, d) or with every pair at once (2d^2, d); the pairs' (2d(d-1), d)
    directions for a round of their own, or None; step lengths per round), for a batch
    of ``width`` designs (:func:`compass_search`)."""
    eye = np.eye(dim)
    axes = np.vstack([eye, -eye])
    lengths = max(1, width // (2 * dim))
    pairs = [eye[i] * a + eye[j] * b
             for i in range(dim) for j in range(i + 1, dim)
             for a in (1, -1) for b in (1, -1)]  # fmt: skip
    across = np.array(pairs) if diagonals and pairs else None
    if across is not None and width // (len(axes) + len(across)) >= 2:
        # a batch wide enough for every direction at two lengths or more: all at once
        axes, across = np.vstack([axes, across]), None
        lengths = width // len(axes)
    return axes, across, lengths


def _lengths(h: float, longer: int, m: int, min_step: float) -> np.ndarray:
    """A round's m step lengths from h (normalised): h x 2^longer, ..., halving, none
    below ``min_step`` nor above half the range (bar h itself). When the halvings left
    down to ``min_step`` outnumber m >= 4, the m lengths spread evenly (in log) from the
    longest to the last halving instead, so that a round that improves nothing ends
    the search rather than leaving a round of finer steps."""
    halvings = h * 2.0 ** np.arange(longer, longer - 64, -1)
    halvings = halvings[(halvings >= min_step) & ((halvings <= 0.5) | (halvings == h))]
    if m >= 4 and len(halvings) > m:
        return np.geomspace(halvings[0], halvings[-1], m)
    return halvings[:m]
