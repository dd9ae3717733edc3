"""Diagnostic figures of the extreme-value fits (issue 12 §3): return levels with their
intervals, the quantile–quantile plot of a GEV fit, and the mean residual life of a
threshold choice (Coles 2001, §2.6.7, §3.3.4 and §4.3.1, whose forms these follow).

Each function draws on the Agg canvas (no display) and returns the
:class:`matplotlib.figure.Figure`; with ``path`` it also saves it, atomically.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from bridgevbi.extremes.evt import GEVFit, gev_return_level_interval, mean_residual_life
from bridgevbi.io import write_atomic


def _figure(size: tuple[float, float]) -> tuple[Figure, Axes]:
    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _save(fig: Figure, path: str | Path | None) -> Figure:
    if path is not None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fmt = path.suffix.lstrip(".").lower() or "png"
        write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150), suffix=f".{fmt}")
    return fig


def plot_return_levels(
    fits: Mapping[str, GEVFit],
    blocks_per_year: float,
    periods: Sequence[float] = (75.0, 100.0, 1000.0),
    unit: tuple[str, float] = ("kN m", 1e-3),
    confidence: float = 0.95,
    path: str | Path | None = None,
    title: str | None = None,
    intervals: Mapping[str, Sequence[tuple[float, float]]] | None = None,
) -> Figure:
    """Return level against return period [years] of each fit (e.g. static and dynamic),
    with its profile-likelihood interval at ``periods`` and the block maxima at their
    empirical return periods (Weibull plotting positions i/(n+1)).

    ``intervals`` gives the (lower, upper) bound at each period per fit where they are
    already known (the study's statistics); otherwise they are computed here.  A NaN
    bound (unbounded, or a failed search) is drawn as no bar on that side."""
    fig, ax = _figure((6.4, 4.2))
    name, factor = unit
    grid = np.geomspace(1.0 / blocks_per_year * 1.5, max(periods) * 1.5, 80)
    for k, (label, fit) in enumerate(fits.items()):
        color = f"C{k}"
        levels = [fit.return_level(t, blocks_per_year) for t in grid]
        ax.plot(grid, factor * np.asarray(levels), color=color, label=f"{label}: GEV (ξ = {fit.shape:.3f})")
        for m, t in enumerate(periods):
            if intervals is not None and label in intervals:
                lo, hi = intervals[label][m]
            else:
                try:
                    lo, hi = gev_return_level_interval(fit, t, blocks_per_year, confidence)
                except RuntimeError:
                    lo, hi = np.nan, np.nan
            z = fit.return_level(t, blocks_per_year)
            upper = hi if np.isfinite(hi) else z
            lo = lo if np.isfinite(lo) else z
            ax.errorbar(
                [t * 1.08**k],  # side by side, not on top of each other
                [factor * z],
                yerr=[[factor * (z - lo)], [factor * (upper - z)]],
                fmt="o",
                color=color,
                capsize=3,
            )
        data = np.sort(fit.data)
        n = data.size
        empirical = 1.0 / (1.0 - np.arange(1, n + 1) / (n + 1)) / blocks_per_year
        ax.plot(empirical, factor * data, ".", color=color, alpha=0.5, markersize=4)
    ax.set_xscale("log")
    ax.set_xlabel("Return period [years]")
    ax.set_ylabel(f"Return level [{name}]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(
        fontsize="small",
        title=f"points: block maxima; bars: {100 * confidence:g} % profile intervals",
        title_fontsize="small",
    )
    if title:
        ax.set_title(title, fontsize="medium")
    return _save(fig, path)


def plot_qq(fit: GEVFit, unit: tuple[str, float] = ("kN m", 1e-3), path: str | Path | None = None) -> Figure:
    """Empirical against fitted quantiles of the block maxima (plotting positions
    i/(n+1)); on the diagonal where the GEV describes them."""
    fig, ax = _figure((4.6, 4.4))
    name, _ = unit
    _qq(ax, fit, unit)
    ax.set_ylabel(f"Block maximum [{name}]")
    ax.legend(fontsize="small")
    return _save(fig, path)


def _qq(ax: Axes, fit: GEVFit, unit: tuple[str, float]) -> None:
    """The QQ points of ``fit`` and the 1:1 line on ``ax``."""
    name, factor = unit
    data = np.sort(fit.data)
    model = fit.quantile(np.arange(1, data.size + 1) / (data.size + 1))
    ax.plot(factor * model, factor * data, "o", markersize=3, label=f"{data.size} block maxima")
    lims = [factor * min(model.min(), data.min()), factor * max(model.max(), data.max())]
    ax.plot(lims, lims, color="0.4", linewidth=1, label="1:1")
    ax.set_xlabel(f"GEV quantile [{name}]")
    ax.grid(alpha=0.3)


def plot_mean_residual_life(
    values: ArrayLike,
    thresholds: ArrayLike,
    chosen: float | None = None,
    unit: tuple[str, float] = ("kN m", 1e-3),
    path: str | Path | None = None,
    title: str | None = None,
) -> Figure:
    """Mean excess e(u) over the threshold u with its 95 % interval; above a threshold where
    the GPD holds it is linear in u (``chosen``, drawn as a vertical line)."""
    fig, ax = _figure((6.0, 4.0))
    name, factor = unit
    mrl = mean_residual_life(values, thresholds)
    ax.plot(factor * mrl[:, 0], factor * mrl[:, 1], color="C0", label="mean excess")
    ax.fill_between(
        factor * mrl[:, 0],
        factor * mrl[:, 2],
        factor * mrl[:, 3],
        color="C0",
        alpha=0.2,
        label="95 % interval",
    )
    if chosen is not None:
        ax.axvline(factor * chosen, color="C3", linestyle="--", label="threshold")
    ax.set_xlabel(f"Threshold u [{name}]")
    ax.set_ylabel(f"Mean excess over u [{name}]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    if title:
        ax.set_title(title, fontsize="medium")
    return _save(fig, path)


def plot_qq_panels(
    fits: Mapping[str, GEVFit],
    unit: tuple[str, float] = ("kN m", 1e-3),
    path: str | Path | None = None,
    title: str | None = None,
) -> Figure:
    """:func:`plot_qq` of several fits (static, each road class's dynamic) side by side."""
    n = max(len(fits), 1)
    fig = Figure(figsize=(3.2 * n + 0.4, 3.6), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, n, squeeze=False)[0]
    name, _ = unit
    for ax, (label, fit) in zip(axes, fits.items()):
        _qq(ax, fit, unit)
        ax.set_title(f"{label} ({fit.data.size} blocks, ξ = {fit.shape:.3f})", fontsize="small")
    axes[0].set_ylabel(f"Block maximum [{name}]")
    if title:
        fig.suptitle(title, fontsize="medium")
    return _save(fig, path)


def plot_dynamic_vs_static(
    static: ArrayLike,
    dynamic: Mapping[str, ArrayLike],
    unit: tuple[str, float] = ("kN m", 1e-3),
    path: str | Path | None = None,
    title: str | None = None,
) -> Figure:
    """Each block's dynamic maximum against its static one (one colour per road class),
    with the lines of ratio 1 and of the blocks' median ratio per class."""
    fig, ax = _figure((5.6, 4.6))
    name, factor = unit
    s = np.asarray(static, float)
    hi = np.nanmax(s)
    for k, (label, values) in enumerate(dynamic.items()):
        d = np.asarray(values, float)
        ok = np.isfinite(s) & np.isfinite(d)
        median = float(np.median(d[ok] / s[ok])) if ok.any() else np.nan
        ax.plot(
            factor * s[ok],
            factor * d[ok],
            "o",
            markersize=3,
            color=f"C{k}",
            alpha=0.7,
            label=f"class {label}: median ratio {median:.3f}",
        )
        hi = max(hi, np.nanmax(d) if ok.any() else hi)
        if np.isfinite(median):
            ax.plot([0, factor * hi], [0, factor * hi * median], color=f"C{k}", linewidth=0.8)
    lo = np.nanmin(s)
    ax.plot(
        [factor * lo, factor * hi],
        [factor * lo, factor * hi],
        color="0.3",
        linestyle="--",
        linewidth=1,
        label="dynamic = static",
    )
    ax.set_xlim(factor * lo * 0.97, factor * hi * 1.02)
    ax.set_ylim(factor * lo * 0.97, factor * hi * 1.02)
    ax.set_xlabel(f"Static block maximum [{name}]")
    ax.set_ylabel(f"Dynamic block maximum [{name}]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    if title:
        ax.set_title(title, fontsize="medium")
    return _save(fig, path)
