"""The GA's polish: a bound-aware compass (pattern) search from the best design, as
wide as the executor's batch (``optim.driver`` runs it after the stop, and in a wide run
to check a stall; the landscape's ground truth refines its L-BFGS-B results with it)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from suspga.optim.problem import CachedObjective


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
    max_simulations: int | None = None,
    until: Callable[[np.ndarray], bool] | None = None,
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
    to show that nothing near the point is better. ``max_simulations``: the search
    stops before a round whose new designs would take it past this many simulations
    (None: no limit). ``until``: the search stops after a move to a design (d,) for
    which it holds (the final polish hands a design that reaches a constraint's edge
    to the edge search).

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
    first = problem.simulations
    while h >= min_step and left > 0:
        left -= 1
        scales = _lengths(h, longer, lengths, min_step)
        trial = np.clip(u + (scales[:, None, None] * directions).reshape(-1, space.dim), 0.0, 1.0)
        scale_of = np.repeat(scales, len(directions))
        moved = np.any(trial != u, axis=1)
        trial, scale_of = trial[moved], scale_of[moved]
        designs = space.denormalise(trial)
        if max_simulations is not None:
            fresh = len({row.tobytes() for row in designs if problem.lookup(row) is None})
            if problem.simulations - first + fresh > max_simulations:
                break
        values = problem(designs) if len(trial) else np.empty(0)
        k = int(np.argmin(values)) if len(values) else -1
        if k >= 0 and values[k] < f:
            x, u, f, h = designs[k], trial[k], float(values[k]), float(scale_of[k])
            if directions is across:
                h = min(2.0 * h, step)
            directions = axes
            if until is not None and until(x):
                break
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


EDGE = 0.02  # a bound within this relative distance of the best is on its edge
# the edge search's other starts: how many, and how far apart (max-norm, of the box)
EDGE_STARTS, EDGE_SPREAD = 3, 0.15


def on_edge(problem: CachedObjective, x: np.ndarray) -> bool:
    """Whether a design (d,) of a constrained objective sits on a constraint's edge:
    some bound within EDGE (relative) of being violated, or violated."""
    if problem.parts is None:
        return False
    _, bounds = problem.split(x)
    return bool(bounds.size and bounds.max() > -EDGE)


def edge_search(
    problem: CachedObjective,
    start: np.ndarray,
    f_start: float,
    *,
    step: float,
    min_step: float,
    max_simulations: int,
    rtol: float = 1e-5,
    wide: float | None = None,
) -> tuple[np.ndarray, float]:
    """A constrained local search from a design on a constraint's edge: COBYLA
    (``scipy.optimize.minimize``, linear models of the objective before its penalty
    and of each bound's relative violation, ``CachedObjective.parts``) in normalised
    coordinates, from a trust radius of ``step`` down to ``min_step`` of each gene's
    range, one design per call, at most ``max_simulations`` new ones; run again from
    where it ended while that improves the best by more than ``rtol`` of it, then (with
    ``wide``) once from a trust radius of ``wide``, and on from its end if that
    improves: on an edge that ripples (a sampled controller's decisions), a small
    radius's linear models fit one ripple and stop in it. A compass
    search on the penalised objective stalls where the edge curves (every step along
    an axis or a diagonal leaves it, and the penalty's cliff refuses it); COBYLA's
    models of the bounds follow it. COBYLA may end a hair outside a bound, so the
    answer is the best *penalised* design it evaluated (or ``start``).

    Returns:
        (the best genes, their objective), as :func:`compass_search`.
    """
    from scipy.optimize import minimize

    space = problem.space
    best: list = [np.array(start, dtype=float), float(f_start)]
    first = problem.simulations

    class Spent(Exception):
        """The search's simulations are used up."""

    asked: dict[bytes, tuple[float, np.ndarray]] = {}

    def parts_at(u: np.ndarray) -> tuple[float, np.ndarray]:
        """A point's parts, the design asked of the problem once (COBYLA calls the
        objective and the constraints at each point)."""
        x = space.denormalise(np.clip(u, 0.0, 1.0))
        key = x.tobytes()
        if key not in asked:
            if problem.lookup(x) is None and problem.simulations - first >= max_simulations:
                raise Spent
            f = float(problem(x[None])[0])
            if f < best[1]:
                best[:] = [x, f]
            asked[key] = problem.split(x)
        return asked[key]

    def value(u: np.ndarray) -> float:
        return parts_at(u)[0]

    def slack(u: np.ndarray) -> np.ndarray:
        return -parts_at(u)[1]

    def cobyla(radius: float) -> bool:
        """One COBYLA run from the best, at a first trust radius: whether it gained."""
        f_before = best[1]
        minimize(
            value, space.normalise(best[0]), method="COBYLA",
            constraints=[{"type": "ineq", "fun": slack}],
            bounds=[(0.0, 1.0)] * space.dim,
            options={"rhobeg": radius, "tol": min_step, "maxiter": 100 * space.dim},
        )  # fmt: skip
        return best[1] < f_before - rtol * abs(f_before)

    try:
        # again from its end while that gains (a curved valley); then once at a wide
        # radius, whose models span a rough edge's ripples, and on if that gains
        while cobyla(step) or (wide is not None and cobyla(wide)):
            pass
    except Spent:
        pass
    return best[0], best[1]


def other_starts(
    problem: CachedObjective, x: np.ndarray, count: int = EDGE_STARTS, spread: float = EDGE_SPREAD
) -> np.ndarray:
    """Up to ``count`` (k, d) of the best designs evaluated, best first, each farther
    than ``spread`` of the box (max-norm, normalised) from ``x`` (d,) and from the
    ones before it: where a local search along an edge could end elsewhere. Only
    designs with a finite objective count."""
    space = problem.space
    chosen = [space.normalise(np.asarray(x, dtype=float))]
    starts = []
    for row in problem.ranked():
        if len(starts) == count or not np.isfinite(problem.lookup(row)[0]):
            break
        u = space.normalise(row)
        if all(np.max(np.abs(u - c)) > spread for c in chosen):
            chosen.append(u)
            starts.append(row)
    return np.array(starts).reshape(-1, space.dim)
