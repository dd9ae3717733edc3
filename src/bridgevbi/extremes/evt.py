"""Extreme-value statistics of load effects: block maxima (GEV) and peaks over a threshold
(GPD), return levels and their profile-likelihood intervals (issue 12 §3).

A bridge is designed for the characteristic load effect, the one with a return period of
75 to 1000 years, which no simulation reaches directly: it is extrapolated from the
largest effects of shorter blocks (days) by the asymptotic laws of extremes (Coles 2001,
An Introduction to Statistical Modeling of Extreme Values, ch. 3–4; for bridge traffic
load effects, OBrien et al. 2015, Structural Safety 53).

Block maxima.  The maximum of a block of traffic follows the generalised extreme value law

    G(z) = exp{−[1 + ξ (z − μ)/σ]^(−1/ξ)},   1 + ξ (z − μ)/σ > 0                       (1)

(Gumbel for ξ = 0).  scipy's ``genextreme`` writes the shape as c = −ξ; here ξ is Coles'
sign (ξ > 0 a heavy upper tail, ξ < 0 a bounded one) and the conversion is done once, in
:func:`fit_gev`.  With n_b blocks a year, the level exceeded on average once in T years
is the block-maximum quantile of probability p = 1/(n_b T):

    z_T = μ − σ/ξ [1 − (−log(1 − p))^(−ξ)]                                               (2)

Peaks over a threshold u.  The excesses y = x − u of the values above u follow the
generalised Pareto law H(y) = 1 − (1 + ξ y/σ)^(−1/ξ) (scipy's ``genpareto``, c = ξ).
With λ_u exceedances a year, the T-year level is

    z_T = u + σ/ξ [(λ_u T)^ξ − 1]   (u + σ log(λ_u T) for ξ = 0)                          (3)

Both are fitted by maximum likelihood (scipy.stats; no further dependency: environment.md).
The interval of a return level is the profile likelihood's (Coles 2001, §2.6.6, §3.3.3):
the levels z whose profile log-likelihood, the likelihood maximised over the other
parameters with z_T fixed at z, lies within χ²₁(c)/2 of the maximum.  It is asymmetric
where the data say more about one side of z_T than the other, which the normal
approximation of the delta method cannot show.  The threshold choice is helped by the
mean residual life, e(u) = mean(x − u | x > u), linear in u above a threshold where the
GPD holds (:func:`mean_residual_life`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.optimize
import scipy.stats
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: The smallest shape fitted: for ξ ≤ −1 the likelihood of the GEV and the GPD is
#: unbounded (the end point at the largest value) and no maximum-likelihood estimate
#: exists (Coles 2001, §3.3.2 and §4.3.2); fits are kept above it.
_SHAPE_MIN = -1.0

#: A profile-likelihood bound farther than this many yardsticks (the larger of the scale
#: and the level's distance from the location) from the estimate is reported as unbounded
#: (NaN): so far out the data do not bound that side.
_UNBOUNDED = 1e4

#: Shapes |ξ| below this are treated as the ξ → 0 limit in (2) and (3) (relative error of
#: the expansion below 1e-12 over the probabilities of a return level).
_XI_ZERO = 1e-9


@dataclass(frozen=True)
class GEVFit:
    """A generalised extreme value law fitted to block maxima (eq. 1).

    Attributes
    ----------
    location, scale : float
        μ and σ > 0, in the data's unit.
    shape : float
        ξ, Coles' sign (scipy's c = −ξ).
    n : int
        Number of block maxima.
    log_likelihood : float
        At the maximum.
    data : ndarray
        The block maxima (for the profile likelihood and the plots).
    """

    location: float
    scale: float
    shape: float
    n: int
    log_likelihood: float
    data: FloatArray

    def quantile(self, probability: ArrayLike) -> FloatArray:
        """The block-maximum level not exceeded with ``probability``."""
        return np.asarray(
            scipy.stats.genextreme.ppf(probability, -self.shape, loc=self.location, scale=self.scale), float
        )

    def return_level(self, period: float, blocks_per_period: float) -> float:
        """z_T of eq. (2): the level exceeded once in ``period`` on average, with
        ``blocks_per_period`` blocks in that period's unit (e.g. blocks a year and T in
        years)."""
        return gev_return_level(self.location, self.scale, self.shape, 1.0 / (period * blocks_per_period))


@dataclass(frozen=True)
class GPDFit:
    """A generalised Pareto law fitted to the excesses over ``threshold``.

    Attributes
    ----------
    threshold : float
        u, in the data's unit.
    scale, shape : float
        σ > 0 and ξ (scipy's c = ξ).
    n_exceedances : int
    rate : float
        λ_u, exceedances per unit of time (a year).
    log_likelihood : float
    excesses : ndarray
        x − u of the exceedances.
    """

    threshold: float
    scale: float
    shape: float
    n_exceedances: int
    rate: float
    log_likelihood: float
    excesses: FloatArray

    def return_level(self, period: float) -> float:
        """z_T of eq. (3) for ``period`` in the rate's unit of time."""
        return gpd_return_level(self.threshold, self.scale, self.shape, self.rate * period)


def gev_return_level(location: float, scale: float, shape: float, probability: float) -> float:
    """Eq. (2): the level a block maximum exceeds with ``probability`` p."""
    y = -np.log1p(-probability)
    if abs(shape) < _XI_ZERO:
        return float(location - scale * np.log(y))
    return float(location - scale / shape * (1.0 - y ** (-shape)))


def gpd_return_level(threshold: float, scale: float, shape: float, exceedances: float) -> float:
    """Eq. (3): the level exceeded once among ``exceedances`` = λ_u T exceedances."""
    if abs(shape) < _XI_ZERO:
        return float(threshold + scale * np.log(exceedances))
    return float(threshold + scale / shape * (exceedances**shape - 1.0))


def _gev_nll(data: FloatArray, location: float, scale: float, shape: float) -> float:
    """−log L of eq. (1) (Coles 2001, eq. 3.7 and 3.9 for ξ → 0); inf outside the support.
    Written out rather than through scipy's logpdf: the interval coverage test ran 6.7×
    faster so (23.4 → 3.5 s), the likelihood being called inside every profile optimisation."""
    if scale <= 0:
        return np.inf
    z = (data - location) / scale
    if abs(shape) < _XI_ZERO:
        return float(data.size * np.log(scale) + np.sum(z) + np.sum(np.exp(-z)))
    t = 1.0 + shape * z
    if np.any(t <= 0.0):
        return np.inf
    log_t = np.log(t)
    with np.errstate(over="ignore"):  # far outside the bulk: an infinite −log L, as it should be
        tail = np.sum(np.exp(-log_t / shape))
    return float(data.size * np.log(scale) + (1.0 + 1.0 / shape) * np.sum(log_t) + tail)


def _gpd_nll(excesses: FloatArray, scale: float, shape: float) -> float:
    """−log L of the GPD (Coles 2001, eq. 4.10 and its ξ → 0 limit); inf outside the support."""
    if scale <= 0:
        return np.inf
    if abs(shape) < _XI_ZERO:
        return float(excesses.size * np.log(scale) + np.sum(excesses) / scale)
    t = 1.0 + shape * excesses / scale
    if np.any(t <= 0.0):
        return np.inf
    return float(excesses.size * np.log(scale) + (1.0 + 1.0 / shape) * np.sum(np.log(t)))


def _checked(values: ArrayLike, minimum: int, what: str) -> FloatArray:
    x = np.asarray(values, float).ravel()
    if x.size < minimum or not np.all(np.isfinite(x)):
        raise ValueError(f"{what}: expected at least {minimum} finite values, got {x.size}")
    if np.ptp(x) == 0.0:
        raise ValueError(f"{what}: all values equal; no distribution to fit")
    return x


def fit_gev(block_maxima: ArrayLike) -> GEVFit:
    """Maximum-likelihood GEV (eq. 1) of ``block_maxima`` (at least 10)."""
    x = _checked(block_maxima, 10, "block_maxima")
    # fitted to the standardised maxima (x − m)/s, so that the simplex's absolute
    # tolerances mean the same for moments in N m as for displacements in m; the law is
    # location-scale: μ = m + s μ', σ = s σ', ξ = ξ', log L = log L' − n log s
    m, s = float(np.mean(x)), float(np.std(x))
    xs = (x - m) / s
    # start from the Gumbel moments, then polish with the full likelihood: scipy's fit
    # alone can stop at a poor local optimum for small samples
    scale0 = float(np.sqrt(6.0) / np.pi)
    loc0 = -0.5772 * scale0
    best = None
    for shape0 in (0.0, 0.1, -0.1):
        with np.errstate(invalid="ignore"):
            res = scipy.optimize.minimize(
                lambda p: _gev_nll(xs, p[0], np.exp(p[1]), p[2]) if p[2] > _SHAPE_MIN else np.inf,
                [loc0, np.log(scale0), shape0],
                method="Nelder-Mead",
                options={"xatol": 1e-8, "fatol": 1e-10, "maxiter": 20000, "maxfev": 20000},
            )
        if np.isfinite(res.fun) and (best is None or res.fun < best.fun):
            best = res
    assert best is not None
    loc, log_scale, shape = best.x
    return GEVFit(
        float(m + s * loc),
        float(s * np.exp(log_scale)),
        float(shape),
        x.size,
        -float(best.fun) - x.size * np.log(s),
        x,
    )


def fit_gpd(values: ArrayLike, threshold: float, rate: float) -> GPDFit:
    """Maximum-likelihood GPD of the excesses of ``values`` over ``threshold`` (at least
    10 exceedances); ``rate``: exceedances per unit of time (their number over the
    record's duration)."""
    x = np.asarray(values, float).ravel()
    excess = _checked(x[x > threshold] - threshold, 10, "exceedances")
    # fitted to the excesses over their mean s (scale-free tolerances, as in fit_gev):
    # σ = s σ', log L = log L' − n log s
    s = float(np.mean(excess))
    es = excess / s
    best = None
    for shape0 in (0.0, 0.1, -0.1):
        with np.errstate(invalid="ignore"):
            res = scipy.optimize.minimize(
                lambda p: _gpd_nll(es, np.exp(p[0]), p[1]) if p[1] > _SHAPE_MIN else np.inf,
                [0.0, shape0],
                method="Nelder-Mead",
                options={"xatol": 1e-8, "fatol": 1e-10, "maxiter": 20000, "maxfev": 20000},
            )
        if np.isfinite(res.fun) and (best is None or res.fun < best.fun):
            best = res
    assert best is not None
    log_scale, shape = best.x
    return GPDFit(
        float(threshold),
        float(s * np.exp(log_scale)),
        float(shape),
        excess.size,
        float(rate),
        -float(best.fun) - excess.size * np.log(s),
        excess,
    )


def _profile_interval(
    estimate: float,
    log_likelihood: float,
    profile: Callable[[float, FloatArray], tuple[float, FloatArray]],
    start: FloatArray,
    spread: float,
    confidence: float,
) -> tuple[float, float]:
    """The levels z around ``estimate`` with 2 (log L_max − log L_p(z)) ≤ χ²₁(confidence).

    ``profile(z, start)`` maximises the likelihood over the other parameters from
    ``start`` and returns (log L_p(z), the optimum).  Each side is marched outward from
    the estimate in growing steps, every optimisation starting from the previous z's
    optimum (continuation): started from the overall optimum instead, a z far from the
    estimate puts the start outside the law's support (its data beyond the lower end of a
    ξ > 0 law) and the search stops there, not at the χ² crossing.  The crossing is then
    bracketed and found by Brent's method, each z starting from the inner end's optimum, and
    checked to lie on the level (a profile too steep there for that, as where a ξ < 0
    law's end point meets the largest value, raises: the caller leaves it open).  A side
    with no
    crossing within :data:`_UNBOUNDED` scales of the estimate is unbounded (NaN): so far out
    the profile is flat to round-off and a bound there says only that the data do not
    bound that side (a short record of heavy-tailed maxima).

    Raises
    ------
    RuntimeError
        The profile at the bracketed root is not at the χ² level, or the march stalled
        where the profile is not finite (the search failed).
    """
    limit = 0.5 * float(scipy.stats.chi2.ppf(confidence, 1))
    bounds = []
    for side in (-1.0, 1.0):
        step, inner, inner_start, found = 0.1 * spread, estimate, np.asarray(start, float), np.nan
        unbounded = False
        for _ in range(60):  # steps growing by 1.4
            outer = inner + side * step
            if abs(outer - estimate) > _UNBOUNDED * spread:
                unbounded = True  # the data do not bound this side: NaN
                break
            value, optimum = profile(outer, inner_start)
            if not np.isfinite(value):
                step *= 0.5  # too far for the start: a smaller step from the same point
                continue
            if log_likelihood - value - limit > 0:
                lo_start = inner_start

                def gap(z: float, lo_start: FloatArray = lo_start) -> float:
                    v, _ = profile(z, lo_start)
                    # outside the support from this start: beyond the crossing
                    return log_likelihood - v - limit if np.isfinite(v) else 1.0

                # Brent's method on the one-step bracket (10 or so profiles against the 30
                # of bisection to the same 1e-7 of the scale)
                found = float(scipy.optimize.brentq(gap, inner, outer, xtol=1e-7 * spread))
                check, _ = profile(found, lo_start)
                if not abs(log_likelihood - check - limit) <= 1e-3:
                    raise RuntimeError(
                        f"profile likelihood: the interval bound {found:.6g} is not at the "
                        f"chi-square level (gap {log_likelihood - check - limit:.3g})"
                    )
                break
            inner, inner_start, step = outer, optimum, step * 1.4
        if np.isnan(found) and not unbounded:
            raise RuntimeError(
                f"profile likelihood: the search stalled at {inner:.6g} (the profile is not finite beyond it)"
            )
        bounds.append(float(found))
    return bounds[0], bounds[1]


def gev_return_level_interval(
    fit: GEVFit, period: float, blocks_per_period: float, confidence: float = 0.95
) -> tuple[float, float]:
    """Profile-likelihood interval of :meth:`GEVFit.return_level` (Coles 2001, §3.3.3):
    the GEV reparametrised by (z_T, σ, ξ), μ = z_T + σ/ξ [1 − y^(−ξ)], y = −log(1 − p)."""
    p = 1.0 / (period * blocks_per_period)
    y = -np.log1p(-p)
    x = fit.data

    def location(z: float, scale: float, shape: float) -> float:
        return z + scale * np.log(y) if abs(shape) < _XI_ZERO else z + scale / shape * (1.0 - y ** (-shape))

    def nll(q: FloatArray, z: float) -> float:
        if q[1] <= -1.0:  # no maximum-likelihood estimate exists there (Coles 2001, §3.3.2)
            return np.inf
        return _gev_nll(x, location(z, np.exp(q[0]), q[1]), np.exp(q[0]), q[1])

    def profile(z: float, start: FloatArray) -> tuple[float, FloatArray]:
        with np.errstate(invalid="ignore"):  # simplex points outside the support are inf
            res = scipy.optimize.minimize(
                nll,
                start,
                args=(z,),
                method="Nelder-Mead",
                options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 4000},
            )
        return -float(res.fun), np.asarray(res.x, float)

    estimate = fit.return_level(period, blocks_per_period)
    start = np.array([np.log(fit.scale), fit.shape])
    # the march's yardstick: the level's own distance from the bulk where that exceeds the
    # scale (a heavy tail puts z_T many scales out, and its interval with it)
    spread = max(fit.scale, abs(estimate - fit.location))
    return _profile_interval(estimate, fit.log_likelihood, profile, start, spread, confidence)


def gpd_return_level_interval(fit: GPDFit, period: float, confidence: float = 0.95) -> tuple[float, float]:
    """Profile-likelihood interval of :meth:`GPDFit.return_level`: the GPD reparametrised by
    (z_T, ξ), σ = ξ (z_T − u) / (m^ξ − 1), m = λ_u T.  The exceedance rate is taken as
    known (its own sampling error is small against the tail's for the records here)."""
    m = fit.rate * period
    y = fit.excesses

    def scale(z: float, shape: float) -> float:
        return (
            (z - fit.threshold) / np.log(m)
            if abs(shape) < _XI_ZERO
            else shape * (z - fit.threshold) / (m**shape - 1.0)
        )

    def profile(z: float, start: FloatArray) -> tuple[float, FloatArray]:
        with np.errstate(invalid="ignore"):  # inf outside the support
            res = scipy.optimize.minimize_scalar(
                lambda shape: _gpd_nll(y, scale(z, shape), shape),
                bounds=(_SHAPE_MIN, 2.0),
                method="bounded",
                options={"xatol": 1e-10},
            )
        return -float(res.fun), np.array([res.x])

    estimate = fit.return_level(period)
    spread = max(fit.scale, abs(estimate - fit.threshold))  # as in gev_return_level_interval
    return _profile_interval(estimate, fit.log_likelihood, profile, np.array([fit.shape]), spread, confidence)


def mean_residual_life(values: ArrayLike, thresholds: ArrayLike, confidence: float = 0.95) -> FloatArray:
    """e(u) = mean(x − u | x > u) for each threshold u, with its normal interval.

    Returns
    -------
    ndarray (n_u, 4)
        u, e(u), lower and upper bound (NaN with fewer than two exceedances).
    """
    x = np.asarray(values, float).ravel()
    z = float(scipy.stats.norm.ppf(0.5 + 0.5 * confidence))
    out = []
    for u in np.atleast_1d(np.asarray(thresholds, float)):
        excess = x[x > u] - u
        if excess.size < 2:
            out.append((u, np.nan, np.nan, np.nan))
            continue
        mean = float(excess.mean())
        half = z * float(excess.std(ddof=1)) / np.sqrt(excess.size)
        out.append((u, mean, mean - half, mean + half))
    return np.asarray(out, float)
