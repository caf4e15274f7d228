"""The statistics a Monte Carlo report states, each in its textbook form.

- :func:`clopper_pearson`: the exact (Clopper-Pearson) two-sided confidence interval of a
  binomial proportion: ``k`` successes in ``n`` trials,
  ``[B(a/2; k, n - k + 1), B(1 - a/2; k + 1, n - k)]`` with ``B`` the beta quantile (the
  lower bound 0 for k = 0, the upper 1 for k = n);
- :func:`percentiles`: sample percentiles by linear interpolation between order statistics
  (numpy's default, Hyndman-Fan type 7); P99.865 is the one-sided 3-sigma point of a normal;
- :func:`mean_sigma`: mean and sample standard deviation (n - 1);
- :func:`spearman`: Spearman's rank correlation (Pearson's of the average ranks);
- :func:`covariance_ellipse`: the k-sigma ellipse of 2-D points: centre, semi-axes
  ``k sqrt(lambda_i)`` along the eigenvectors of the sample covariance (k = 3 holds 98.89 % of
  a bivariate normal: ``1 - exp(-k^2 / 2)``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import beta, rankdata

PERCENTILES = (50.0, 99.0, 99.865)
"""The percentiles a report tabulates: median, P99, and the 3-sigma one-sided point."""


def clopper_pearson(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact two-sided confidence interval of a success probability."""
    if trials < 1 or not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials, trials >= 1 (got {successes}, {trials})")
    tail = (1.0 - confidence) / 2.0
    low = 0.0 if successes == 0 else float(beta.ppf(tail, successes, trials - successes + 1))
    high = 1.0 if successes == trials else float(beta.ppf(1 - tail, successes + 1,
                                                          trials - successes))
    return low, high


def percentiles(values: Sequence[float], points: Sequence[float] = PERCENTILES) -> list[float]:
    """Percentiles of the finite values (NaN for none)."""
    data = np.asarray(values, dtype=float)
    data = data[np.isfinite(data)]
    if not len(data):
        return [math.nan] * len(points)
    return [float(v) for v in np.percentile(data, points)]


def mean_sigma(values: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation of the finite values (NaN where undefined)."""
    data = np.asarray(values, dtype=float)
    data = data[np.isfinite(data)]
    mean = float(np.mean(data)) if len(data) else math.nan
    sigma = float(np.std(data, ddof=1)) if len(data) > 1 else math.nan
    return mean, sigma


def spearman(x: Sequence[float], y: Sequence[float]) -> float:
    """Spearman's rho over the pairs where both are finite (NaN for fewer than three pairs or
    a constant side)."""
    a, b = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(a) & np.isfinite(b)
    if keep.sum() < 3:
        return math.nan
    ra, rb = rankdata(a[keep]), rankdata(b[keep])
    if np.ptp(ra) == 0 or np.ptp(rb) == 0:
        return math.nan
    return float(np.corrcoef(ra, rb)[0, 1])


@dataclass(frozen=True)
class Ellipse:
    """centre (2,), semi-axes (2,) and their directions (columns of a 2 x 2 rotation)."""

    centre: np.ndarray
    semi_axes: np.ndarray
    axes: np.ndarray

    def boundary(self, points: int = 181) -> np.ndarray:
        """``points`` x 2 points on the ellipse."""
        angle = np.linspace(0.0, 2.0 * math.pi, points)
        circle = np.stack([np.cos(angle), np.sin(angle)])
        return (self.centre[:, None] + self.axes @ (self.semi_axes[:, None] * circle)).T


def covariance_ellipse(x: Sequence[float], y: Sequence[float], k: float = 3.0) -> Ellipse:
    """The k-sigma ellipse of the finite (x, y) pairs (at least three)."""
    points = np.column_stack([np.asarray(x, dtype=float), np.asarray(y, dtype=float)])
    points = points[np.isfinite(points).all(axis=1)]
    if len(points) < 3:
        raise ValueError("an ellipse needs at least three points")
    eigenvalues, eigenvectors = np.linalg.eigh(np.cov(points, rowvar=False))
    return Ellipse(points.mean(axis=0), k * np.sqrt(np.clip(eigenvalues, 0.0, None)),
                   eigenvectors)
