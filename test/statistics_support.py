# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Statistical tests the sensor tests share, each with its distribution and a stated significance.

- :func:`mean_statistic`: ``N (m - mu)^T S^-1 (m - mu)`` ~ chi-square(d) for the sample mean ``m``
  of ``N`` draws with known covariance ``S``.
- :func:`covariance_statistic`: the likelihood-ratio statistic for ``Cov = S`` with known mean,
  ``N (tr(S^-1 C) - ln det(S^-1 C) - d)`` ~ chi-square(d (d + 1) / 2) asymptotically (Anderson,
  *An Introduction to Multivariate Statistical Analysis*, sec. 10.8), ``C`` the sample
  covariance about the known mean.
- :func:`overlapping_allan_variance` and the equivalent degrees of freedom of the overlapping
  estimator for white and random-walk frequency noise (Howe, Allan & Barnes 1981, as tabulated
  in NIST SP 1065, table 5), for chi-square confidence intervals of an Allan variance.
"""

import numpy as np
from scipy import stats

#: Significance of every test: the probability that a correct model fails it (per check).
ALPHA = 1e-3


def upper_critical(dof, alpha=ALPHA):
    """Return the value a chi-square(dof) statistic exceeds with probability ``alpha``."""
    return stats.chi2.ppf(1.0 - alpha, dof)


def mean_statistic(samples, mean, covariance):
    """Return ``N (m - mu)^T S^-1 (m - mu)``, chi-square with ``d`` degrees of freedom."""
    samples = np.asarray(samples, dtype=float)
    offset = samples.mean(axis=0) - np.asarray(mean, dtype=float)
    return samples.shape[0] * offset @ np.linalg.solve(covariance, offset)


def covariance_statistic(samples, mean, covariance):
    """Return the likelihood-ratio statistic for ``Cov = covariance`` (dof ``d (d + 1) / 2``)."""
    samples = np.asarray(samples, dtype=float)
    count, dimension = samples.shape
    centred = samples - np.asarray(mean, dtype=float)
    ratio = np.linalg.solve(covariance, centred.T @ centred / count)
    sign, log_det = np.linalg.slogdet(ratio)
    assert sign > 0
    return count * (np.trace(ratio) - log_det - dimension)


def overlapping_allan_variance(rates, tau0, m):
    """
    Return the overlapping Allan variance at ``tau = m tau0`` of rate samples.

    ``rates`` (M,) or (M, k) are interval averages at spacing ``tau0`` s; with the phase
    ``x_i = tau0 sum_(j < i) y_j`` (``N = M + 1`` points), ``AVAR = sum (x_(i+2m) - 2 x_(i+m) +
    x_i)^2 / (2 m^2 tau0^2 (N - 2m))``, per column.
    """
    rates = np.asarray(rates, dtype=float)
    phase = np.concatenate((np.zeros((1,) + rates.shape[1:]), np.cumsum(rates, axis=0))) * tau0
    n = phase.shape[0]
    second = phase[2 * m:] - 2.0 * phase[m:n - m] + phase[:n - 2 * m]
    return (second ** 2).sum(axis=0) / (2.0 * m * m * tau0 * tau0 * (n - 2 * m))


def edf_white_fm(n, m):
    """Return the edf of the overlapping AVAR for white FM noise (``n`` phase points)."""
    return (3.0 * (n - 1) / (2.0 * m) - 2.0 * (n - 2) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)


def edf_random_walk_fm(n, m):
    """Return the edf of the overlapping AVAR for random-walk FM noise (``n`` phase points)."""
    return (n - 2) / m * ((n - 1) ** 2 - 3.0 * m * (n - 1) + 4.0 * m * m) / (n - 3) ** 2


def variance_interval(estimate, edf, alpha=ALPHA):
    """Return the two-sided ``1 - alpha`` chi-square interval of a variance from its estimate."""
    return (edf * estimate / stats.chi2.ppf(1.0 - alpha / 2.0, edf),
            edf * estimate / stats.chi2.ppf(alpha / 2.0, edf))
