"""GAOT operators against their definitions."""

from __future__ import annotations

import numpy as np
import pytest

from suspga.optim import operators as op
from suspga.optim.surrogate import (
    EXACT_MAX_GENES,
    TRUST_MARGIN,
    box_quadratic_minimum,
    n_coefficients,
    quadratic_fit,
    quadratic_minimum,
)

LOW = np.array([40000.0, 10000.0, 0.0])
HIGH = np.array([170000.0, 140000.0, 1.0])


def population(n: int, rng: np.random.Generator) -> np.ndarray:
    return LOW + rng.random((n, 3)) * (HIGH - LOW)


def test_geometric_ranking_probabilities_follow_the_formula():
    q, n = 0.08, 50
    p = op.geometric_ranking_probabilities(n, q)
    q_norm = q / (1 - (1 - q) ** n)
    assert p.sum() == pytest.approx(1.0, abs=1e-12)
    assert p[0] == pytest.approx(q_norm)
    np.testing.assert_allclose(p[1:] / p[:-1], 1 - q)


def test_geometric_ranking_draws_by_rank_with_those_probabilities():
    rng = np.random.default_rng(0)
    objective = rng.permutation(20).astype(float)  # rank r holds objective r - 1
    draws = op.geometric_ranking(objective, 0.2, 400_000, rng)
    counts = np.bincount(objective[draws].astype(int), minlength=20) / 400_000
    expected = op.geometric_ranking_probabilities(20, 0.2)
    np.testing.assert_allclose(counts, expected, atol=3e-3)


def test_arithmetic_crossover_identities():
    rng = np.random.default_rng(1)
    p1, p2 = population(500, rng), population(500, rng)
    c1, c2 = op.arithmetic_crossover(p1, p2, rng)
    np.testing.assert_allclose(c1 + c2, p1 + p2)
    # one mixing factor a per pair, the same for every gene
    a = (c1 - p2) / (p1 - p2)
    np.testing.assert_allclose(a, a[:, :1] * np.ones((1, 3)), rtol=1e-9, atol=1e-9)
    assert np.all((a >= 0) & (a <= 1))
    assert np.all((c1 >= LOW) & (c1 <= HIGH) & (c2 >= LOW) & (c2 <= HIGH))


def test_heuristic_crossover_extrapolates_from_the_better_parent():
    rng = np.random.default_rng(2)
    better, worse = population(500, rng), population(500, rng)
    c1, c2 = op.heuristic_crossover(better, worse, LOW, HIGH, rng)
    np.testing.assert_array_equal(c2, better)
    moved = ~np.all(c1 == worse, axis=1)
    a = (c1[moved] - better[moved]) / (better[moved] - worse[moved])
    np.testing.assert_allclose(a, a[:, :1] * np.ones((1, 3)), rtol=1e-9, atol=1e-9)
    assert np.all((a >= 0) & (a <= 1))
    assert np.all((c1 >= LOW) & (c1 <= HIGH))
    # a better parent on the upper bound with the worse below it can never extrapolate
    stuck_better = np.tile(HIGH, (10, 1))
    stuck_worse = np.tile(0.5 * (LOW + HIGH), (10, 1))
    c1, _ = op.heuristic_crossover(stuck_better, stuck_worse, LOW, HIGH, rng)
    np.testing.assert_array_equal(c1, stuck_worse)


def test_simple_crossover_swaps_the_tail_after_one_cut():
    rng = np.random.default_rng(3)
    p1, p2 = population(300, rng), population(300, rng)
    c1, c2 = op.simple_crossover(p1, p2, rng)
    np.testing.assert_array_equal(c1 + c2, p1 + p2)
    from_p2 = c1 == p2
    # a prefix from p1, then a non-empty suffix from p2
    assert np.all(~from_p2[:, 0])
    assert np.all(from_p2[:, -1])
    assert np.all(np.diff(from_p2.astype(int), axis=1) >= 0)


def _changed(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    return np.sum(before != after, axis=1)


def test_boundary_and_uniform_mutation_change_one_gene_within_bounds():
    rng = np.random.default_rng(4)
    x = population(2000, rng)
    b = op.boundary_mutation(x, LOW, HIGH, rng)
    assert np.all(_changed(x, b) == 1)
    changed = b != x
    assert np.all(np.isin(b[changed], np.concatenate([LOW, HIGH])))
    u = op.uniform_mutation(x, LOW, HIGH, rng)
    assert np.all(_changed(x, u) == 1)
    assert np.all((u >= LOW) & (u <= HIGH))
    # uniform over the bounds: mean of redrawn normalised genes near 1/2
    gene = np.argmax(u != x, axis=1)
    norm = (u[np.arange(len(u)), gene] - LOW[gene]) / (HIGH - LOW)[gene]
    assert norm.mean() == pytest.approx(0.5, abs=0.02)


@pytest.mark.parametrize("generation", [0, 25, 50, 90])
def test_nonuniform_step_has_the_expected_size(generation):
    # E[(u (1 - r))^b] = (1 - r)^b / (b + 1), r = G/Gmax
    rng = np.random.default_rng(5)
    span = np.ones(200_000)
    b, gmax = 3.0, 100
    step = op.nonuniform_delta(span, generation, gmax, b, rng)
    r = generation / gmax
    assert step.mean() == pytest.approx((1 - r) ** b / (b + 1), rel=0.02)
    assert np.all((step >= 0) & (step <= (1 - r) ** b + 1e-12))


def test_nonuniform_ratio_is_capped_at_099():
    rng = np.random.default_rng(6)
    late = op.nonuniform_delta(np.ones(1000), 150, 100, 1.0, np.random.default_rng(6))
    capped = op.nonuniform_delta(np.ones(1000), 99, 100, 1.0, rng)
    np.testing.assert_allclose(late, capped)
    assert late.max() > 0


def test_nonuniform_mutation_stays_in_bounds_and_shrinks_with_generation():
    rng = np.random.default_rng(7)
    x = population(5000, rng)
    early = op.nonuniform_mutation(x, LOW, HIGH, 1, 100, 3.0, rng)
    late = op.nonuniform_mutation(x, LOW, HIGH, 90, 100, 3.0, rng)
    for y in (early, late):
        assert np.all(_changed(x, y) <= 1)
        assert np.all((y >= LOW) & (y <= HIGH))
    size = lambda y: np.abs((y - x) / (HIGH - LOW)).sum(axis=1).mean()  # noqa: E731
    assert size(late) < 0.01 * size(early)


def test_multi_nonuniform_mutation_moves_every_gene():
    rng = np.random.default_rng(8)
    x = population(1000, rng)
    y = op.multi_nonuniform_mutation(x, LOW, HIGH, 1, 100, 3.0, rng)
    assert np.mean(_changed(x, y) == 3) > 0.99
    assert np.all((y >= LOW) & (y <= HIGH))


def _bowl(x: np.ndarray, centre: np.ndarray, hessian: np.ndarray) -> np.ndarray:
    dx = x - centre
    return 7.0 + 0.5 * np.einsum("ni,ij,nj->n", dx, hessian, dx)


def test_quadratic_approximation_finds_an_exact_quadratics_minimum():
    rng = np.random.default_rng(5)
    low, high = np.array([40e3, 10e3, -1.0]), np.array([170e3, 140e3, 1.0])
    centre = np.array([83e3, 61e3, 0.2])
    scale = high - low
    a = rng.normal(size=(3, 3))
    hessian = (a @ a.T + 3 * np.eye(3)) / np.outer(scale, scale)  # positive definite
    x = low + rng.random((20, 3)) * scale
    proposal = quadratic_minimum(x, _bowl(x, centre, hessian), low, high)
    np.testing.assert_allclose(proposal, centre, rtol=1e-6)


def test_quadratic_approximation_stays_in_its_trust_region_and_the_bounds():
    low, high = np.zeros(2), np.ones(2)
    grid = np.stack(np.meshgrid(np.linspace(0, 1, 4), np.linspace(0, 1, 4)), -1).reshape(-1, 2)
    # minimum at (2, 0.5), outside the box: the best 8 points are the columns x = 2/3 and
    # x = 1, whose region (widened by a quarter, clipped) reaches x = 1: the answer (1, 0.5)
    f = (grid[:, 0] - 2.0) ** 2 + (grid[:, 1] - 0.5) ** 2
    np.testing.assert_allclose(quadratic_minimum(grid, f, low, high), [1.0, 0.5], atol=1e-7)
    # minimum at (0.5, 0.5) but the best 8 points all have x >= 2/3 when the others failed
    f = (grid[:, 0] - 0.5) ** 2 + (grid[:, 1] - 0.5) ** 2
    f[grid[:, 0] < 0.5] = np.inf
    p = quadratic_minimum(grid, f, low, high)
    lowest_x = 2 / 3 - TRUST_MARGIN * (1 - 2 / 3)
    np.testing.assert_allclose(p, [lowest_x, 0.5], atol=1e-7)
    # a saddle: the proposal is the lowest point of the fit inside the region
    rng = np.random.default_rng(1)
    x = rng.random((12, 2))
    f = x[:, 0] ** 2 - (x[:, 1] - 0.3) ** 2
    p = quadratic_minimum(x, f, low, high)
    best = x[np.argsort(f)[:8]]
    span = best.max(0) - best.min(0)
    lo = np.maximum(best.min(0) - TRUST_MARGIN * span, 0)
    hi = np.minimum(best.max(0) + TRUST_MARGIN * span, 1)
    assert np.all((p >= lo - 1e-12) & (p <= hi + 1e-12))
    gx, gy = np.meshgrid(np.linspace(lo[0], hi[0], 201), np.linspace(lo[1], hi[1], 201))
    assert p[0] ** 2 - (p[1] - 0.3) ** 2 <= (gx**2 - (gy - 0.3) ** 2).min() + 1e-9


def test_quadratic_approximation_needs_enough_distinct_finite_points():
    low, high = np.zeros(2), np.ones(2)
    assert n_coefficients(2) == 6 and n_coefficients(4) == 15
    x = np.random.default_rng(2).random((10, 2))
    f = np.sum((x - 0.4) ** 2, axis=1)
    assert quadratic_minimum(x[:7], f[:7], low, high) is None  # 7 < 6 + 2
    doubled = np.vstack([x[:7], x[:7]])
    assert quadratic_minimum(doubled, np.tile(f[:7], 2), low, high) is None  # duplicates
    f_failed = f.copy()
    f_failed[:3] = np.inf  # failed designs are left out: 7 points remain
    assert quadratic_minimum(x, f_failed, low, high) is None
    np.testing.assert_allclose(quadratic_minimum(x, f, low, high), [0.4, 0.4], atol=1e-7)


@pytest.mark.parametrize("d", [1, 2, 3])
def test_box_quadratic_minimum_is_the_global_minimum_convex_or_not(d):
    # against a dense grid of the box: the exact minimiser is feasible and no grid point
    # is lower; 40 random problems, half of them indefinite
    rng = np.random.default_rng(d)
    n = {1: 2001, 2: 201, 3: 41}[d]
    for trial in range(40):
        a = rng.normal(size=(d, d))
        h = a @ a.T if trial % 2 else a + a.T  # positive semi-definite / indefinite
        g = rng.normal(size=d)
        lo = rng.uniform(-1, 0, d)
        hi = lo + rng.uniform(0.1, 2, d)
        v = box_quadratic_minimum(g, h, lo, hi)
        assert np.all((v >= lo) & (v <= hi))
        axes = [np.linspace(lo[i], hi[i], n) for i in range(d)]
        grid = np.stack(np.meshgrid(*axes), -1).reshape(-1, d)
        q_grid = grid @ g + 0.5 * np.einsum("ni,ij,nj->n", grid, h, grid)
        assert g @ v + 0.5 * v @ h @ v <= q_grid.min() + 1e-12


def test_box_quadratic_minimum_beyond_the_exact_size_uses_a_local_search():
    d = EXACT_MAX_GENES + 1
    rng = np.random.default_rng(0)
    a = rng.normal(size=(d, d))
    h = a @ a.T + d * np.eye(d)  # convex: the local search finds the one minimum
    inside = rng.uniform(0.3, 0.7, d)
    v = box_quadratic_minimum(-h @ inside, h, np.zeros(d), np.ones(d))
    np.testing.assert_allclose(v, inside, atol=1e-6)


def test_a_quadratic_fit_confirms_a_sampled_smooth_minimum_only():
    """``QuadraticFit.confirms``: exact fit and no predicted gain, both within rtol."""
    low, high = np.zeros(2), np.ones(2)
    centre, hessian = np.array([0.4, 0.6]), np.array([[2.0, 0.5], [0.5, 1.0]])
    around = centre + 0.01 * np.array(
        [[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [-1, 1], [1, -1], [-1, -1]]
    )
    fit = quadratic_fit(around, _bowl(around, centre, hessian), low, high)
    np.testing.assert_allclose(fit.predicted, 7.0, rtol=1e-12)
    assert fit.residual <= 1e-12 and fit.confirms(1e-9)
    # the same bowl sampled beside its minimum: the fit predicts its own minimiser's value
    shifted = around + 0.03
    fit = quadratic_fit(shifted, _bowl(shifted, centre, hessian), low, high)
    np.testing.assert_allclose(fit.predicted, _bowl(fit.minimiser[None], centre, hessian)[0])
    # by hand: the best sample is dx = (0.02, 0.02) off the centre, 7 + dx.H.dx/2 = 7.0008;
    # the trust region (the samples' box widened by a quarter) ends at dx = (0.015, 0.015)
    np.testing.assert_allclose(fit.minimiser, centre + 0.015)
    np.testing.assert_allclose(fit.best - fit.predicted, 0.0008 - 0.00045, rtol=1e-9)
    assert not fit.confirms(1e-5)
    # a kink through the best sample: no quadratic fits |x| on samples spread unevenly
    # (on a symmetric three-level stencil |x| is x^2/h exactly: any fit would confirm)
    scattered = centre + 0.01 * np.random.default_rng(2).normal(size=(12, 2))
    scattered[0] = centre
    kink = 7.0 + np.abs(scattered[:, 0] - centre[0]) + (scattered[:, 1] - centre[1]) ** 2
    fit = quadratic_fit(scattered, kink, low, high)
    assert fit.residual > 5 * 1e-5 * 7.0
    assert not fit.confirms(1e-5)
    assert quadratic_fit(around[:7], _bowl(around[:7], centre, hessian), low, high) is None
    # designs that leave the fit free (all on one line, as a population on a bound) fit a
    # bowl exactly, but no design is checked by the others: nothing is confirmed
    line = np.column_stack([np.linspace(0.2, 0.6, 9), np.full(9, 0.5)])
    fit = quadratic_fit(line, _bowl(line, centre, hessian), low, high)
    assert fit.residual == np.inf and not fit.confirms(1e-5)
