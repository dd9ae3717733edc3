"""A lifetime of traffic, block by block: static block maxima and peaks, the critical
events to solve with dynamics, the events drawn for fatigue, and the extreme-value
statistics of static and dynamic block maxima (issue 12 §1–§4).

One block (a day by default) of a traffic record is taken at a time, so that memory holds
one block whatever the record's length.  Its vehicles are cut into multiple-presence
events (each starts and ends with an empty deck, :func:`bridgevbi.traffic.events.cut_events`)
and its static effect R_s(t) at each station and response is swept through the influence
lines (:func:`bridgevbi.extremes.static.static_history`, eq. 1 there).  From that one sweep:

* each event's static peak, the largest |R_s| over its window (signed), so that the block
  maximum is the largest event peak and the block's ``top_events_per_block`` largest event
  peaks are kept for the peaks over a threshold: the exceedances of any threshold above
  the largest block's smallest kept peak are then complete (:func:`complete_above`);
* the critical events, the union over stations and responses of the k with the largest
  static peak (:func:`bridgevbi.extremes.critical.critical_events`), which are solved with
  the coupled engine for the dynamic block maximum;
* fatigue: the block's static moment history is rainflow-counted as a whole (cycles that
  span events included), and ``fatigue_events_per_block`` events are drawn with
  replacement with probability p_i ∝ Σ_s (|M_i,s| / max_j |M_j,s|)³ (an event's static
  moment peak to the power of the S–N slope, a proxy of its damage): solved with
  dynamics, they estimate the dynamic fatigue factor of the whole record by the
  Hansen–Hurwitz ratio (Cochran 1977, Sampling Techniques, §9A.2),

      DFF = Σ_draws D_dyn,i / p_i  /  Σ_draws D_stat,i / p_i                          (1)

  which is consistent for Σ D_dyn / Σ D_stat over all events as the draws grow (a ratio
  estimator: not unbiased for a finite number of draws), whatever the proxy (a good proxy
  only narrows its interval).

Extreme values (:func:`gev_levels`, :func:`gpd_levels`, :func:`ratio_interval`): GEV fits
of the static and each road class's dynamic block maxima (:mod:`bridgevbi.extremes.evt`;
magnitudes, the largest in either sense), return levels with profile-likelihood
intervals, the GPD of the static event peaks above the threshold, and the assessment
dynamic ratio z_T,dyn / z_T,stat with a paired bootstrap over blocks (the same blocks
resampled for both fits, so that their correlation, which the ratio's interval depends
on, is kept).

Units: forces [N], moments [N m], displacements [m], times [s].  A block maximum is the
effect of largest magnitude in either sense; the study reports the sense of most static
block maxima (``sense`` +1 sagging / upward, −1 hogging / downward) and how often the other
one governs, since near a point of contraflexure a fit would mix the two.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from bridgevbi.extremes.critical import critical_events, window_peaks
from bridgevbi.extremes.evt import (
    fit_gev,
    fit_gpd,
    gev_return_level_interval,
    gpd_return_level_interval,
)
from bridgevbi.extremes.fatigue import SNCurve, damage_along
from bridgevbi.extremes.static import Crossings, InfluenceTables, static_history
from bridgevbi.traffic.events import cut_events

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: The responses of a lifetime pass: the study's, in the samples' names.
RESPONSES = ("bending_moment", "displacement")

#: The S–N slope of the fatigue-draw proxy (EN 1993-1-9's m = 3 above Δσ_D).
PROXY_SLOPE = 3.0


@dataclass(frozen=True)
class BlockStatic:
    """What one block's static pass keeps (:func:`static_block`).

    Attributes
    ----------
    n_vehicles, n_events : int
    maxima : ndarray (n_resp, n_st)
        Static block maximum, the effect of largest magnitude, signed.
    maxima_event : ndarray (n_resp, n_st) int
        The ``event_id`` of each maximum.
    top_peaks : ndarray (n_resp, top, n_st)
        The magnitudes of the block's largest event peaks, decreasing (NaN where the block
        has fewer events).
    critical : ndarray int
        ``event_id`` of the events to solve for the dynamic block maximum.
    fatigue_events : ndarray int
        ``event_id`` of the events drawn for fatigue (with replacement), and
        ``fatigue_probability`` p_i of each draw.
    static_damage : ndarray (n_st,)
        Miner damage of the block's static moment history (NaN without fatigue settings).
    vehicles : DataFrame
        :func:`~bridgevbi.traffic.events.cut_events`'s vehicles of the critical and drawn
        events.
    summary : DataFrame
        Their event summaries.
    """

    n_vehicles: int
    n_events: int
    maxima: FloatArray
    maxima_event: IntArray
    top_peaks: FloatArray
    critical: IntArray
    fatigue_events: IntArray
    fatigue_probability: FloatArray
    static_damage: FloatArray
    vehicles: pd.DataFrame
    summary: pd.DataFrame


def fatigue_proxy(moment_peaks: FloatArray) -> FloatArray:
    """Draw probabilities p_i ∝ Σ_s (|M_i,s| / max_j |M_j,s|)^m of the events (rows)."""
    m = np.abs(np.asarray(moment_peaks, float))
    top = np.maximum(m.max(axis=0), np.finfo(float).tiny)
    w = np.sum((m / top) ** PROXY_SLOPE, axis=1)
    total = w.sum()
    return w / total if total > 0 else np.full(w.size, 1.0 / max(w.size, 1))


def static_block(
    table: pd.DataFrame,
    bridge_length: float,
    tables: Mapping[str, InfluenceTables],
    dt: float,
    *,
    lead_in_length: float,
    critical_per_block: int,
    top: int,
    fatigue_draws: int = 0,
    rng: np.random.Generator | None = None,
    curve: SNCurve | None = None,
    stress_per_moment: FloatArray | None = None,
) -> BlockStatic:
    """The static pass of one block (module docstring).

    Parameters
    ----------
    table : DataFrame
        The block's traffic table (:mod:`bridgevbi.traffic.table`, stream times [s]).
    bridge_length : float
        Deck length [m], for the events.
    tables : mapping
        ``{response: InfluenceTables}`` in :data:`RESPONSES` order (a subset of them);
        ``bending_moment`` is needed for fatigue.
    dt : float
        Grid step of the sweep [s].
    lead_in_length : float
        The events' approach [m] (only the dynamic solves use it).
    critical_per_block, top, fatigue_draws : int
        k of the critical events, the event peaks kept per block, the fatigue draws.
    rng : numpy.random.Generator
        For the fatigue draws.
    curve : SNCurve, optional
        With ``stress_per_moment`` [MPa per N m] per station: the block's static damage.
    """
    responses = list(tables)
    if len(table) == 0:
        raise ValueError("the block has no vehicles")
    vehicles, summary = cut_events(table, bridge_length, lead_in_length=lead_in_length, method="presence")
    start = summary["start_time_s"].to_numpy(float)
    end = start + summary["duration_s"].to_numpy(float)
    n_events = start.size
    crossings = Crossings.from_table(table)
    t0 = float(np.floor(start.min() / dt) * dt) if n_events else 0.0
    n_steps = int(np.ceil((end.max() - t0) / dt)) + 2 if n_events else 1
    peaks = {}
    damage = np.full(0, np.nan)
    for r in responses:
        history = static_history(crossings, tables[r], t0, dt, n_steps)
        peaks[r] = window_peaks(history, t0, dt, start, end)
        if r == "bending_moment" and curve is not None and stress_per_moment is not None:
            damage = damage_along(history, curve, stress_per_moment, axis=0)
        del history
    n_st = next(iter(peaks.values())).shape[1] if peaks else 0
    if damage.size == 0:
        damage = np.full(n_st, np.nan)
    maxima = np.zeros((len(responses), n_st))
    maxima_event = np.zeros((len(responses), n_st), np.int64)
    top_peaks = np.full((len(responses), top, n_st), np.nan)
    for i, r in enumerate(responses):
        mag = np.abs(peaks[r])
        k = np.argmax(mag, axis=0)
        maxima[i] = peaks[r][k, np.arange(n_st)]
        maxima_event[i] = k
        ordered = -np.sort(-mag, axis=0)[:top]
        top_peaks[i, : ordered.shape[0]] = ordered
    crit = critical_events(np.concatenate([peaks[r] for r in responses], axis=1), critical_per_block)
    if fatigue_draws and "bending_moment" in peaks:
        p = fatigue_proxy(peaks["bending_moment"])
        rng = rng if rng is not None else np.random.default_rng()
        drawn = rng.choice(n_events, size=int(fatigue_draws), replace=True, p=p).astype(np.int64)
        probability = p[drawn]
    else:
        drawn, probability = np.zeros(0, np.int64), np.zeros(0)
    ids = summary["event_id"].to_numpy().astype(np.int64)
    keep = ids[np.union1d(crit, drawn)]
    return BlockStatic(
        n_vehicles=len(table),
        n_events=n_events,
        maxima=maxima,
        maxima_event=ids[maxima_event],
        top_peaks=top_peaks,
        critical=ids[crit],
        fatigue_events=ids[drawn],
        fatigue_probability=probability,
        static_damage=damage,
        vehicles=vehicles[vehicles["event_id"].isin(keep)].reset_index(drop=True),
        summary=summary[summary["event_id"].isin(keep)].reset_index(drop=True),
    )


def complete_above(top_peaks: FloatArray) -> FloatArray:
    """The lowest threshold above which the kept event peaks (n_blocks, top, n_st) hold
    every exceedance of the record: the largest over the blocks of each block's smallest
    kept peak (a block with fewer events than ``top`` kept them all: −inf for it)."""
    smallest = np.where(np.isnan(top_peaks[:, -1]), -np.inf, top_peaks[:, -1])
    return np.asarray(np.max(smallest, axis=0), float)


@dataclass(frozen=True)
class ExtremeSettings:
    """The statistics' settings.

    Attributes
    ----------
    blocks_per_year : float
        Blocks in a year of traffic (days_per_year / block_days).
    return_periods : sequence of float
        [years].
    threshold_quantile : float
        The GPD threshold is this quantile of the static block maxima (raised to where the
        kept peaks are complete, :func:`complete_above`).
    confidence : float
        Of the intervals.
    bootstrap_samples : int
        Paired bootstrap resamples of the blocks for the ratio's interval.
    """

    blocks_per_year: float
    return_periods: Sequence[float] = (75.0, 100.0, 1000.0)
    threshold_quantile: float = 0.25
    confidence: float = 0.95
    bootstrap_samples: int = 200


def _guarded(interval) -> tuple[float, float]:
    """A profile interval, or NaN bounds with a logged warning where its search fails
    (a flat profile far in a heavy tail): one station's interval must not stop a study."""
    try:
        lo, hi = interval()
        return float(lo), float(hi)
    except RuntimeError as exc:
        logging.getLogger("bridgevbi.extremes").warning("interval left open: %s", exc)
        return float("nan"), float("nan")


def gev_levels(maxima: FloatArray, settings: ExtremeSettings) -> dict:
    """GEV fit of block maxima (magnitudes) and its return levels with intervals."""
    x = np.asarray(maxima, float)
    x = x[np.isfinite(x)]
    nan = np.full(len(settings.return_periods), np.nan)
    if x.size < 10 or np.ptp(x) <= 0:
        return {"fit": None, "level": nan, "lower": nan, "upper": nan}
    fit = fit_gev(x)
    level = np.array([fit.return_level(t, settings.blocks_per_year) for t in settings.return_periods])
    if fit.shape >= 1.0:
        # maxima without a finite mean: a record too short, or mixing populations; the
        # profile is flat for decades around such levels and says nothing
        logging.getLogger("bridgevbi.extremes").warning(
            "GEV shape %.2f >= 1 from %d block maxima: intervals left open", fit.shape, x.size
        )
        return {"fit": fit, "level": level, "lower": nan, "upper": nan}
    bounds = np.array(
        [
            _guarded(
                lambda t=t: gev_return_level_interval(fit, t, settings.blocks_per_year, settings.confidence)
            )
            for t in settings.return_periods
        ]
    )
    return {"fit": fit, "level": level, "lower": bounds[:, 0], "upper": bounds[:, 1]}


def gpd_levels(peaks: FloatArray, threshold: float, years: float, settings: ExtremeSettings) -> dict:
    """GPD fit of the event peaks over ``threshold`` (``years`` of record) and its return
    levels with intervals."""
    x = np.asarray(peaks, float)
    x = x[np.isfinite(x)]
    nan = np.full(len(settings.return_periods), np.nan)
    n_exceed = int(np.sum(x > threshold))
    if n_exceed < 10:
        return {"fit": None, "level": nan, "lower": nan, "upper": nan}
    fit = fit_gpd(x, threshold, n_exceed / years)
    level = np.array([fit.return_level(t) for t in settings.return_periods])
    if fit.shape >= 1.0:  # as in gev_levels
        logging.getLogger("bridgevbi.extremes").warning(
            "GPD shape %.2f >= 1 from %d exceedances: intervals left open", fit.shape, n_exceed
        )
        return {"fit": fit, "level": level, "lower": nan, "upper": nan}
    bounds = np.array(
        [
            _guarded(lambda t=t: gpd_return_level_interval(fit, t, settings.confidence))
            for t in settings.return_periods
        ]
    )
    return {"fit": fit, "level": level, "lower": bounds[:, 0], "upper": bounds[:, 1]}


def ratio_interval(
    static: FloatArray, dynamic: FloatArray, settings: ExtremeSettings, rng: np.random.Generator
) -> tuple[FloatArray, FloatArray]:
    """Percentile interval of z_T,dyn / z_T,stat at each return period by a paired
    bootstrap of the blocks (the same resampled blocks for both GEV fits)."""
    s, d = np.asarray(static, float), np.asarray(dynamic, float)
    ok = np.isfinite(s) & np.isfinite(d)
    s, d = s[ok], d[ok]
    n_t = len(settings.return_periods)
    if s.size < 10 or settings.bootstrap_samples < 2:
        return np.full(n_t, np.nan), np.full(n_t, np.nan)
    ratios = []
    for _ in range(int(settings.bootstrap_samples)):
        rows = rng.integers(0, s.size, s.size)
        if np.ptp(s[rows]) <= 0 or np.ptp(d[rows]) <= 0:
            continue
        fs, fd = fit_gev(s[rows]), fit_gev(d[rows])
        ratios.append(
            [
                fd.return_level(t, settings.blocks_per_year) / fs.return_level(t, settings.blocks_per_year)
                for t in settings.return_periods
            ]
        )
    if len(ratios) < 2:
        return np.full(n_t, np.nan), np.full(n_t, np.nan)
    r = np.asarray(ratios)
    alpha = 0.5 * (1.0 - settings.confidence)
    return np.quantile(r, alpha, axis=0), np.quantile(r, 1.0 - alpha, axis=0)


def block_ratio(
    numerator: FloatArray, denominator: FloatArray, confidence: float, n_boot: int, rng: np.random.Generator
) -> tuple[float, float, float]:
    """Σ_b N_b / Σ_b D_b over blocks b, with the percentile interval of a bootstrap of the
    blocks (NaN where the denominator vanishes)."""
    num, den = np.asarray(numerator, float), np.asarray(denominator, float)
    if num.size == 0 or den.sum() <= 0:
        return float("nan"), float("nan"), float("nan")
    estimate = float(num.sum() / den.sum())
    if num.size < 2 or n_boot < 2:
        return estimate, float("nan"), float("nan")
    rows = rng.integers(0, num.size, (int(n_boot), num.size))
    d = den[rows].sum(axis=1)
    boot = num[rows].sum(axis=1)[d > 0] / d[d > 0]
    alpha = 0.5 * (1.0 - confidence)
    return estimate, float(np.quantile(boot, alpha)), float(np.quantile(boot, 1.0 - alpha))


def hansen_hurwitz_ratio(
    dynamic: FloatArray,
    static: FloatArray,
    probability: FloatArray,
    groups: IntArray,
    confidence: float,
    n_boot: int,
    rng: np.random.Generator,
) -> tuple[float, float, float]:
    """Eq. (1): Σ D_dyn/p / Σ D_stat/p over the draws, with a percentile interval from a
    bootstrap of the ``groups`` (the blocks) the draws came from."""
    dyn, sta, p = (np.asarray(a, float) for a in (dynamic, static, probability))
    ok = np.isfinite(dyn) & np.isfinite(sta) & (p > 0)
    dyn, sta, p, g = dyn[ok], sta[ok], p[ok], np.asarray(groups)[ok]
    blocks, index = np.unique(g, return_inverse=True)
    num = np.bincount(index, weights=dyn / p, minlength=blocks.size).astype(float)
    den = np.bincount(index, weights=sta / p, minlength=blocks.size).astype(float)
    return block_ratio(num, den, confidence, n_boot, rng)
