"""The campaign report's statistics against their definitions and analytic cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import binom
from scipy.stats import spearmanr as scipy_spearman

from orchestration.campaigns.stats import (
    clopper_pearson,
    covariance_ellipse,
    mean_sigma,
    percentiles,
    spearman,
)


@pytest.mark.parametrize("n", [1, 10, 100, 300])
def test_clopper_pearson_at_no_and_all_successes_is_the_closed_form(n):
    # k = 0: P(X = 0 | p_high) = (1 - p_high)^n = 0.025; k = n: p_low^n = 0.025
    assert clopper_pearson(0, n) == pytest.approx((0.0, 1 - 0.025 ** (1 / n)), rel=1e-12)
    assert clopper_pearson(n, n) == pytest.approx((0.025 ** (1 / n), 1.0), rel=1e-12)


@pytest.mark.parametrize(("k", "n"), [(1, 10), (50, 100), (97, 100), (3, 300), (299, 300)])
def test_clopper_pearson_bounds_put_two_and_a_half_percent_in_each_binomial_tail(k, n):
    low, high = clopper_pearson(k, n)
    # the definition: P(X >= k | low) = P(X <= k | high) = 0.025 (to the beta quantile's
    # accuracy, far below a thousandth of the tail)
    assert binom.sf(k - 1, n, low) == pytest.approx(0.025, rel=1e-9)
    assert binom.cdf(k, n, high) == pytest.approx(0.025, rel=1e-9)
    assert low < k / n < high


def test_clopper_pearson_rejects_impossible_counts():
    for k, n in ((1, 0), (-1, 5), (6, 5)):
        with pytest.raises(ValueError):
            clopper_pearson(k, n)


def test_percentiles_interpolate_between_order_statistics():
    # 0, 1, ..., 100: the p-th percentile of type 7 is p itself
    assert percentiles(np.arange(101.0)) == pytest.approx([50.0, 99.0, 99.865], abs=1e-12)
    assert percentiles([4.0, 1.0, 3.0, 2.0], [50.0, 0.0, 100.0]) == [2.5, 1.0, 4.0]
    assert all(math.isnan(v) for v in percentiles([math.nan]))


def test_mean_sigma_is_the_sample_standard_deviation():
    mean, sigma = mean_sigma([1.0, 2.0, 3.0, 4.0, math.nan])
    assert mean == 2.5 and sigma == pytest.approx(math.sqrt(5 / 3), rel=1e-15)


def test_spearman_is_one_for_a_monotone_relation_and_matches_scipy_with_ties():
    x = np.linspace(-3, 3, 50)
    assert spearman(x, np.exp(x)) == pytest.approx(1.0, abs=1e-15)
    assert spearman(x, -x**3) == pytest.approx(-1.0, abs=1e-15)
    rng = np.random.default_rng(3)
    a, b = rng.integers(0, 5, 40).astype(float), rng.normal(size=40)
    assert spearman(a, b) == pytest.approx(scipy_spearman(a, b).statistic, abs=1e-12)
    assert math.isnan(spearman([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]))


def test_the_three_sigma_ellipse_of_a_known_covariance():
    # points whose sample covariance is exactly R diag(4, 1) R^T (R: 30 deg), centre (1, -2)
    rng = np.random.default_rng(7)
    z = rng.normal(size=(200, 2))
    z -= z.mean(axis=0)
    z = z @ np.linalg.inv(np.linalg.cholesky(np.cov(z, rowvar=False)).T)
    angle = math.radians(30)
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    points = z @ (rotation @ np.diag([2.0, 1.0])).T + [1.0, -2.0]
    ellipse = covariance_ellipse(points[:, 0], points[:, 1])
    np.testing.assert_allclose(ellipse.centre, [1.0, -2.0], atol=1e-12)
    np.testing.assert_allclose(sorted(ellipse.semi_axes), [3.0, 6.0], rtol=1e-12)
    major = ellipse.axes[:, int(np.argmax(ellipse.semi_axes))]
    assert abs(major @ rotation[:, 0]) == pytest.approx(1.0, abs=1e-12)
    # every boundary point lies at Mahalanobis distance 3
    offsets = ellipse.boundary() - ellipse.centre
    covariance = rotation @ np.diag([4.0, 1.0]) @ rotation.T
    distance = np.sqrt(np.einsum("ij,jk,ik->i", offsets, np.linalg.inv(covariance), offsets))
    np.testing.assert_allclose(distance, 3.0, rtol=1e-12)
