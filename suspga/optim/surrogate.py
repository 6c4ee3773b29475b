"""Quadratic approximation: a model-based individual for the real-coded GA.

The best few distinct designs of the population (n_coefficients(d) + 2 of them: 8 for
two genes) are fitted, by least squares, with a full quadratic
q(u) = c + g.u + u.H.u/2 in the unit box u = (x - low)/(high - low); the minimiser of q
over their bounding box, widened by a quarter of its size on each side and clipped to
the bounds (a trust region: the fit is not trusted far from its data), is proposed as
one child per generation. The minimiser is exact and global, convex fit or not
(:func:`box_quadratic_minimum` enumerates the active sets).

This is the quadratic-approximation operator of hybrid real-coded GAs (Deep & Das,
"Quadratic approximation based hybrid genetic algorithm for function optimization",
Applied Mathematics and Computation 203, 2008), fitted to the population's best rather
than to three points. It costs one simulation per generation and no random draws; on a
smooth valley it jumps to the bottom in a generation or two, and where the fit is poor
the proposal is one more child that selection discards.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

import numpy as np
from scipy import optimize

TRUST_MARGIN = 0.25  # of the fitted points' span, each side (measured: docs/optimisation.md)


def n_coefficients(d: int) -> int:
    """Coefficients of a full quadratic in d variables: 1 + d + d(d + 1)/2."""
    return 1 + d + d * (d + 1) // 2


def first_distinct(x: np.ndarray) -> np.ndarray:
    """Indices of the first occurrence of each distinct row of x (n, d), in order.

    Exact (bitwise) comparison, as the evaluation cache keys designs; a dictionary of
    row bytes is faster than ``np.unique(axis=0)`` for the few rows of a population.
    """
    seen: set[bytes] = set()
    first = []
    for i, row in enumerate(np.ascontiguousarray(x)):
        key = row.tobytes()
        if key not in seen:
            seen.add(key)
            first.append(i)
    return np.array(first, dtype=int)


@functools.lru_cache(maxsize=16)
def _upper(d: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column indices of the upper triangle (i <= j) of a d x d matrix."""
    return np.triu_indices(d)


def _features(u: np.ndarray) -> np.ndarray:
    """(n, n_coefficients) design matrix: 1, u_i, u_i u_j (i <= j)."""
    i, j = _upper(u.shape[1])
    return np.hstack([np.ones((len(u), 1)), u, u[:, i] * u[:, j]])


@dataclass(frozen=True)
class QuadraticFit:
    """A least-squares quadratic through the best distinct designs (:func:`quadratic_fit`).

    Attributes:
        minimiser: (d,) its trust-region minimiser, inside the bounds.
        predicted: the quadratic's value there, objective units.
        best: the lowest objective among the fitted designs.
        residual: the largest error of the fit at a fitted design when fitted without it
            (the leave-one-out, PRESS, residual e_i / (1 - h_ii), h the hat matrix),
            objective units; infinite when a design fixes the fit alone (h_ii = 1:
            near-duplicate designs, too few distinct ones), so that a fit that merely
            interpolates confirms nothing.
    """

    minimiser: np.ndarray
    predicted: float
    best: float
    residual: float

    def confirms(self, rtol: float) -> bool:
        """Whether the fit predicts each design from the others and predicts no gain,
        both within rtol * |best|: the best design is the minimum over its trust region
        of a model the designs check."""
        tol = rtol * abs(self.best)
        return self.residual <= tol and self.best - self.predicted <= tol


def quadratic_minimum(
    x: np.ndarray, f: np.ndarray, low: np.ndarray, high: np.ndarray
) -> np.ndarray | None:
    """The trust-region minimiser of the least-squares quadratic through the best of (x, f),
    (d,) inside the bounds; None when fewer than n_coefficients(d) + 2 distinct finite
    points are available (:func:`quadratic_fit`)."""
    fit = quadratic_fit(x, f, low, high)
    return None if fit is None else fit.minimiser


def quadratic_fit(
    x: np.ndarray, f: np.ndarray, low: np.ndarray, high: np.ndarray
) -> QuadraticFit | None:
    """The least-squares quadratic through the best of (x, f) and its trust-region minimum.

    Args:
        x: (n, d) designs.
        f: (n,) their objective values (non-finite ones are ignored).
        low: (d,) lower bounds.
        high: (d,) upper bounds.

    Returns:
        The fit; None when fewer than n_coefficients(d) + 2 distinct finite points are
        available.
    """
    low, high = np.asarray(low, float), np.asarray(high, float)
    d = x.shape[1]
    k = n_coefficients(d) + 2
    keep = np.isfinite(f)
    order = np.argsort(f[keep], kind="stable")
    xs, fs = x[keep][order], f[keep][order]
    best = first_distinct(xs)[:k]  # the best of each design, best first
    if len(best) < k:
        return None
    u, fv = (xs[best] - low) / (high - low), fs[best]
    scale = max(float(np.ptp(fv)), 1e-300)
    features = _features(u)
    coef, *_ = np.linalg.lstsq(features, (fv - fv[0]) / scale, rcond=None)
    residual = _left_out_residual(features, features @ coef - (fv - fv[0]) / scale) * scale
    g = coef[1 : 1 + d]
    h = np.zeros((d, d))
    i, j = _upper(d)
    h[i, j] += coef[1 + d :]
    h = h + h.T  # d2/du_i du_j of sum c_ij u_i u_j (i <= j): diagonal 2 c_ii
    span = u.max(axis=0) - u.min(axis=0)
    lo = np.maximum(u.min(axis=0) - TRUST_MARGIN * span, 0.0)
    hi = np.minimum(u.max(axis=0) + TRUST_MARGIN * span, 1.0)
    v = box_quadratic_minimum(g, h, lo, hi)
    predicted = float(fv[0] + scale * (coef[0] + g @ v + 0.5 * v @ h @ v))
    return QuadraticFit(low + v * (high - low), predicted, float(fv[0]), residual)


def _left_out_residual(features: np.ndarray, residuals: np.ndarray) -> float:
    """max |e_i / (1 - h_ii)| of a least-squares fit with design matrix ``features``
    (k, p) and residuals e (k,); inf where a leverage h_ii reaches 1."""
    u, sv, _ = np.linalg.svd(features, full_matrices=False)
    rank = int(np.sum(sv > sv[0] * 1e-8))
    leverage = np.sum(u[:, :rank] ** 2, axis=1)
    if rank < features.shape[1] or np.any(leverage > 1.0 - 1e-6):
        return float("inf")
    return float(np.max(np.abs(residuals) / (1.0 - leverage)))


EXACT_MAX_GENES = 6  # 3^6 = 729 active sets; beyond, a local quasi-Newton search


def box_quadratic_minimum(
    g: np.ndarray, h: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> np.ndarray:
    """The minimiser of q(v) = g.v + v.h.v/2 over the box lo <= v <= hi, (d,).

    Exact and global for d <= EXACT_MAX_GENES, convex or not: a minimiser is a KKT
    point, each coordinate at its lower bound, its upper bound, or free with the
    free coordinates' gradient zero; all 3^d such points are formed and the lowest
    feasible one is taken (on ties, the first in the enumeration). Beyond that, a
    bounded quasi-Newton search from the box centre.

    Args:
        g: (d,) gradient at v = 0.
        h: (d, d) symmetric Hessian.
        lo: (d,) lower corner.
        hi: (d,) upper corner, >= lo.
    """
    d = len(g)
    if d > EXACT_MAX_GENES:
        res = optimize.minimize(
            lambda v: (float(g @ v + 0.5 * v @ h @ v), g + h @ v),
            0.5 * (lo + hi),
            jac=True,
            method="L-BFGS-B",
            bounds=list(zip(lo, hi, strict=True)),
            options={"ftol": 1e-15, "gtol": 1e-12},
        )
        return np.clip(res.x, lo, hi)
    best, best_q = None, np.inf
    tol = 1e-12 * (1.0 + np.abs(hi - lo))
    for upper, free, fixed in _active_sets(d):
        v = np.where(upper, hi, lo)
        if free.size:
            vf = _stationary(g, h, v, free, fixed)
            if vf is None or np.any(vf < lo[free] - tol[free]) or np.any(vf > hi[free] + tol[free]):
                continue
            v[free] = np.clip(vf, lo[free], hi[free])
        q = float(g @ v + 0.5 * v @ h @ v)
        if q < best_q:
            best, best_q = v, q
    return best


def _stationary(
    g: np.ndarray, h: np.ndarray, v: np.ndarray, free: np.ndarray, fixed: np.ndarray
) -> np.ndarray | None:
    """The free coordinates where q's gradient in them is zero, the others held at v;
    None when h is singular there (a flat direction: its bounds are enumerated too)."""
    rhs = -(g[free] + h[free][:, fixed] @ v[fixed])
    if free.size == 1:  # a division (four of the nine sets for two genes)
        k = free[0]
        return None if h[k, k] == 0.0 else rhs / h[k, k]
    try:
        return np.linalg.solve(h[free][:, free], rhs)
    except np.linalg.LinAlgError:
        return None


@functools.lru_cache(maxsize=EXACT_MAX_GENES)
def _active_sets(d: int) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]:
    """Every (at upper bound (d,) bool, free indices, fixed indices) of d coordinates,
    each coordinate at its lower bound, its upper bound or free (3^d sets)."""
    sets = []
    for pattern in itertools.product((0, 1, 2), repeat=d):  # lower, upper, free
        p = np.array(pattern)
        sets.append((p == 1, np.flatnonzero(p == 2), np.flatnonzero(p != 2)))
    return tuple(sets)
