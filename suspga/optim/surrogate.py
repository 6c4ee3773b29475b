"""Quadratic approximation: a model-based individual for the real-coded GA.

The best few distinct designs of the population (n_coefficients(d) + 2 of them: 8 for
two genes) are fitted, by least squares, with a full quadratic
q(u) = c + g.u + u.H.u/2 in the unit box u = (x - low)/(high - low); the minimiser of q
over their bounding box, widened by a quarter of its size on each side and clipped to
the bounds (a trust region: the fit is not trusted far from its data), is proposed as
one child per generation. This is the quadratic-approximation operator of hybrid
real-coded GAs (Deep & Das, "Quadratic approximation based hybrid genetic algorithm for
function optimization", Applied Mathematics and Computation 203, 2008), fitted to the
population's best rather than to three points. It costs one simulation per generation
and no random draws; on a smooth valley it jumps to the bottom in a generation or two,
and where the fit is poor the proposal is one more child that selection discards.
"""

from __future__ import annotations

import numpy as np
from scipy import optimize

TRUST_MARGIN = 0.25  # of the fitted points' span, each side (measured: docs/optimisation.md)


def n_coefficients(d: int) -> int:
    """Coefficients of a full quadratic in d variables: 1 + d + d(d + 1)/2."""
    return 1 + d + d * (d + 1) // 2


def _features(u: np.ndarray) -> np.ndarray:
    """(n, n_coefficients) design matrix: 1, u_i, u_i u_j (i <= j)."""
    n, d = u.shape
    i, j = np.triu_indices(d)
    return np.hstack([np.ones((n, 1)), u, u[:, i] * u[:, j]])


def quadratic_minimum(
    x: np.ndarray, f: np.ndarray, low: np.ndarray, high: np.ndarray
) -> np.ndarray | None:
    """The trust-region minimiser of the least-squares quadratic through the best of (x, f).

    Args:
        x: (n, d) designs.
        f: (n,) their objective values (non-finite ones are ignored).
        low: (d,) lower bounds.
        high: (d,) upper bounds.

    Returns:
        (d,) the proposed design, inside the bounds; None when fewer than
        n_coefficients(d) + 2 distinct finite points are available.
    """
    low, high = np.asarray(low, float), np.asarray(high, float)
    d = x.shape[1]
    k = n_coefficients(d) + 2
    keep = np.isfinite(f)
    order = np.argsort(f[keep], kind="stable")
    xs, fs = x[keep][order], f[keep][order]
    _, first = np.unique(xs, axis=0, return_index=True)  # first = best of each design
    best = np.sort(first)[:k]
    if len(best) < k:
        return None
    u, fv = (xs[best] - low) / (high - low), fs[best]
    scale = max(float(np.ptp(fv)), 1e-300)
    coef, *_ = np.linalg.lstsq(_features(u), (fv - fv[0]) / scale, rcond=None)
    g = coef[1 : 1 + d]
    h = np.zeros((d, d))
    i, j = np.triu_indices(d)
    h[i, j] += coef[1 + d :]
    h = h + h.T  # d2/du_i du_j of sum c_ij u_i u_j (i <= j): diagonal 2 c_ii
    span = u.max(axis=0) - u.min(axis=0)
    lo = np.maximum(u.min(axis=0) - TRUST_MARGIN * span, 0.0)
    hi = np.minimum(u.max(axis=0) + TRUST_MARGIN * span, 1.0)

    try:  # a convex fit whose stationary point is inside the region: that point, exactly
        np.linalg.cholesky(h)
        inside = np.linalg.solve(h, -g)
        if np.all((inside >= lo) & (inside <= hi)):
            return low + inside * (high - low)
    except np.linalg.LinAlgError:
        pass

    def q(v: np.ndarray) -> tuple[float, np.ndarray]:
        return float(g @ v + 0.5 * v @ h @ v), g + h @ v

    res = optimize.minimize(
        q,
        u[0],
        jac=True,
        method="L-BFGS-B",
        bounds=list(zip(lo, hi, strict=True)),
        options={"ftol": 1e-15, "gtol": 1e-12},
    )
    return low + np.clip(res.x, lo, hi) * (high - low)
