"""Figures of a Monte Carlo DAF study, for ``results/<study>/figures/`` and the report.

* :func:`plot_daf_by_road_class` — box plots of the DAF per road roughness class.
* :func:`plot_daf_vs_speed` — DAF against speed: the samples, the mean per speed band and
  the 5–95 % percentile band.
* :func:`plot_daf_vs_weight` — DAF against the total gross weight of the event, coloured
  by event type (the DAF of heavy events is what matters for design).
* :func:`plot_time_history` — dynamic against static response of one representative
  event (:func:`representative_samples` picks one per bridge).
* :func:`plot_convergence` — running mean and confidence interval of the DAF against the
  number of samples: does the study have enough samples?
* :func:`plot_solve_time` — histogram of the wall time per sample.
* :func:`plot_roughness_psd` — spectra of the stored road roughness realizations against
  the ISO 8608 classes they were drawn from.

Every function works on the ``samples`` Dataset of a study (or, for the time history, on
a histories Dataset), builds its figure with the object-oriented matplotlib API on the Agg
canvas (no ``pyplot`` state, no display), returns the :class:`matplotlib.figure.Figure`
and, given ``path``, saves it there atomically (temporary file renamed onto it).  A short
caption for the Snakemake report is stored on the figure; read it with
:func:`figure_caption` or write it with :func:`write_caption`.

The DAF of one response depends on the station, so figures that pool samples use one
station per bridge and response, by default the *governing* one
(:func:`bridgevbi.study.tables.governing_stations`: the largest median peak static
response); ``stations`` selects others.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from bridgevbi.study.tables import (EVENT_TYPES, RESPONSES, _write_text_atomic, daf_frame,
                                    governing_stations, running_statistics)
from bridgevbi.traffic.plots import save_figure

__all__ = [
    "figure_caption",
    "plot_convergence",
    "plot_daf_by_road_class",
    "plot_daf_vs_speed",
    "plot_daf_vs_weight",
    "plot_roughness_psd",
    "plot_solve_time",
    "plot_time_history",
    "representative_samples",
    "write_caption",
]

#: Axis label of each response's DAF.
DAF_LABELS = {"displacement": "DAF of displacement [-]", "bending_moment": "DAF of bending moment [-]"}
_RESPONSE_TEXT = {"displacement": "displacement", "bending_moment": "bending moment"}
_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*")
CAPTION_ATTR = "_bridgevbi_caption"


# --------------------------------------------------------------------------- helpers

def figure_caption(fig: Figure) -> str:
    """The caption stored on a figure of this module (``""`` if none)."""
    return getattr(fig, CAPTION_ATTR, "")


def write_caption(fig: Figure, path) -> Path:
    """Write the figure's caption to ``path`` (e.g. an ``.rst`` file for the Snakemake
    report), atomically."""
    return _write_text_atomic(Path(path), figure_caption(fig) + "\n")


def _finish(fig: Figure, caption: str, path) -> Figure:
    setattr(fig, CAPTION_ATTR, caption)
    if path is not None:
        save_figure(fig, path)
    return fig


def _figure(n_panels: int, width: float = 5.2, height: float = 4.0):
    fig = Figure(figsize=(width * n_panels, height), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(1, n_panels, i + 1) for i in range(n_panels)]
    return fig, axes


def _colors(n: int):
    cmap = matplotlib.colormaps["tab10"]
    return [cmap(i % 10) for i in range(n)]


def _frame(samples: xr.Dataset, stations="governing", speed_bands="auto") -> pd.DataFrame:
    """:func:`daf_frame` at the selected station of each bridge and response, with a
    ``bridge`` column (``""`` without a ``bridge`` variable) and a ``series`` label."""
    frame = daf_frame(samples, speed_bands)
    band_order = list(frame.attrs.get("speed_bands", []))
    if frame.empty:
        raise ValueError("samples: no finite DAF to plot")
    if "bridge" not in frame:
        frame["bridge"] = ""
    frame["bridge"] = frame["bridge"].astype(str)
    if isinstance(stations, str) and stations == "governing":
        gov = governing_stations(samples)
        want = np.array([gov.get((b, r), math.nan) for b, r in zip(frame["bridge"], frame["response"])])
        frame = frame[np.isclose(frame["station"].to_numpy(float), want, rtol=0, atol=1e-9)]
    elif isinstance(stations, dict):
        want = np.array([float(stations.get(b, math.nan)) for b in frame["bridge"]])
        frame = frame[np.isclose(frame["station"].to_numpy(float), want, rtol=0, atol=1e-9)]
    elif isinstance(stations, (int, float)) and not isinstance(stations, bool):
        frame = frame[np.isclose(frame["station"].to_numpy(float), float(stations), rtol=0, atol=1e-9)]
    elif not (isinstance(stations, str) and stations == "all"):
        raise ValueError(f"stations: expected 'governing', 'all', a station [m] or a dict, got {stations!r}")
    if frame.empty:
        raise ValueError(f"samples: no finite DAF at the selected stations {stations!r}")
    frame = frame.copy()
    frame["series"] = [_series_label(b, s) for b, s in zip(frame["bridge"], frame["station"])]
    frame.attrs["speed_bands"] = band_order
    return frame


def _series_label(bridge: str, station: float) -> str:
    return f"{bridge}, x = {station:g} m" if bridge else f"x = {station:g} m"


def _responses(frame) -> list[str]:
    return [r for r in RESPONSES if (frame["response"] == r).any()]


def _series(frame) -> list[str]:
    return list(dict.fromkeys(frame.sort_values(["bridge", "station"])["series"]))


def _station_text(frame) -> str:
    pairs = frame[["series", "response"]].drop_duplicates()
    per = {}
    for s, r in zip(pairs["series"], pairs["response"]):
        per.setdefault(s, []).append(_RESPONSE_TEXT[r])
    return "; ".join(f"{s} ({', '.join(rs)})" for s, rs in per.items())


# --------------------------------------------------------------------------- distributions

def plot_daf_by_road_class(samples: xr.Dataset, stations="governing", path=None) -> Figure:
    """Box plots of the DAF per road roughness class, one panel per response.

    Parameters
    ----------
    samples : xarray.Dataset
        The study's samples, with ``road_class`` (ISO 8608 class, "A"–"H").
    stations : "governing", "all", float or dict
        Station per bridge (see the module docstring).
    path : str or path-like, optional
        Save the figure there (PNG, or the format of the suffix).

    Returns
    -------
    matplotlib.figure.Figure
        Boxes: quartiles and median; whiskers: 5 and 95 % percentiles; dots: samples
        beyond them.  One box per bridge and station, side by side.
    """
    frame = _frame(samples, stations)
    if "road_class" not in frame:
        raise ValueError("samples: no road_class variable")
    frame["road_class"] = frame["road_class"].astype(str)
    classes = sorted(frame["road_class"].unique())
    series = _series(frame)
    colors = _colors(len(series))
    responses = _responses(frame)
    fig, axes = _figure(len(responses))
    width = 0.8 / len(series)
    for ax, response in zip(axes, responses):
        fr = frame[frame["response"] == response]
        for k, (name, color) in enumerate(zip(series, colors)):
            data, pos = [], []
            for i, rc in enumerate(classes):
                x = fr.loc[(fr["series"] == name) & (fr["road_class"] == rc), "daf"].to_numpy(float)
                if x.size:
                    data.append(x)
                    pos.append(i + (k - 0.5 * (len(series) - 1)) * width)
            if not data:
                continue
            ax.boxplot(data, positions=pos, widths=0.85 * width, whis=(5, 95), patch_artist=True,
                       manage_ticks=False, boxprops={"facecolor": (*color[:3], 0.35), "edgecolor": color},
                       medianprops={"color": color, "linewidth": 1.8}, whiskerprops={"color": color},
                       capprops={"color": color},
                       flierprops={"marker": ".", "markersize": 3, "markeredgecolor": color})
        ax.set_xticks(range(len(classes)), classes)
        ax.set_xlim(-0.6, len(classes) - 0.4)
        ax.set_xlabel("Road roughness class (ISO 8608)")
        ax.set_ylabel(DAF_LABELS[response])
        ax.axhline(1.0, color="0.6", linewidth=0.8, linestyle=":")
        ax.grid(axis="y", alpha=0.3)
    if len(series) > 1:
        axes[0].legend(handles=[Patch(facecolor=(*c[:3], 0.35), edgecolor=c, label=s)
                                for s, c in zip(series, colors)], fontsize="small")
    n = frame["sample"].nunique()
    caption = (f"Distribution of the dynamic amplification factor (max|dynamic| / max|static|) by road "
               f"roughness class (ISO 8608), {n} samples, at {_station_text(frame)}. Boxes: quartiles and "
               f"median; whiskers: 5 and 95 % percentiles; dots: samples beyond them.")
    return _finish(fig, caption, path)


def _band_points(fr: pd.DataFrame, band_order) -> pd.DataFrame:
    """Per speed band: median speed [km/h] and mean, 5 and 95 % percentile DAF."""
    rows = []
    for band in band_order:
        g = fr[fr["speed_band"] == band]
        if g.empty or band == "unknown":
            continue
        x = g["daf"].to_numpy(float)
        p05, p95 = np.percentile(x, [5.0, 95.0])
        rows.append({"speed": float(np.median(g["speed_kmh"])), "mean": float(np.mean(x)),
                     "p05": float(p05), "p95": float(p95), "n": x.size})
    return pd.DataFrame(rows, columns=["speed", "mean", "p05", "p95", "n"])


def plot_daf_vs_speed(samples: xr.Dataset, stations="governing", speed_bands="auto", path=None) -> Figure:
    """DAF against speed: samples, mean per speed band and 5–95 % percentile band.

    Parameters
    ----------
    samples : xarray.Dataset
        The study's samples, with ``speed_kmh`` [km/h] or ``mean_speed`` [m/s].
    stations : "governing", "all", float or dict
        Station per bridge (see the module docstring).
    speed_bands : sequence of float, None or "auto"
        Speed bands [km/h] of the mean and percentile band
        (:func:`bridgevbi.study.tables.daf_frame`); each band is drawn at the median
        speed of its samples.
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
    """
    frame = _frame(samples, stations, speed_bands)
    if "speed_kmh" not in frame:
        raise ValueError("samples: neither speed_kmh nor mean_speed")
    band_order = frame.attrs["speed_bands"]
    series = _series(frame)
    colors = _colors(len(series))
    responses = _responses(frame)
    fig, axes = _figure(len(responses))
    for ax, response in zip(axes, responses):
        fr = frame[frame["response"] == response]
        for name, color in zip(series, colors):
            g = fr[fr["series"] == name]
            if g.empty:
                continue
            ax.scatter(g["speed_kmh"], g["daf"], s=6, color=color, alpha=0.25, linewidths=0)
            pts = _band_points(g, band_order)
            if pts.empty:
                continue
            ax.fill_between(pts["speed"], pts["p05"], pts["p95"], color=color, alpha=0.2, linewidth=0)
            ax.plot(pts["speed"], pts["mean"], "-o", color=color, markersize=4, label=name)
        ax.set_xlabel("Speed [km/h]")
        ax.set_ylabel(DAF_LABELS[response])
        ax.axhline(1.0, color="0.6", linewidth=0.8, linestyle=":")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize="small")
    caption = (f"Dynamic amplification factor against vehicle speed at {_station_text(frame)}: samples (dots), "
               f"mean per speed band (line, drawn at the band's median speed) and 5-95 % percentile band "
               f"(shaded); {frame['sample'].nunique()} samples.")
    return _finish(fig, caption, path)


def plot_daf_vs_weight(samples: xr.Dataset, stations="governing", path=None) -> Figure:
    """DAF against the total gross weight of the event, coloured by event type.

    Parameters
    ----------
    samples : xarray.Dataset
        The study's samples, with ``total_weight`` [N] (plotted in kN) and, optionally,
        ``event_type`` (colour) and ``bridge`` (marker).
    stations : "governing", "all", float or dict
        Station per bridge (see the module docstring).
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
    """
    frame = _frame(samples, stations)
    if "total_weight" not in frame:
        raise ValueError("samples: no total_weight variable")
    if "event_type" not in frame:
        frame["event_type"] = "all events"
    frame["event_type"] = frame["event_type"].astype(str)
    present = list(frame["event_type"].unique())
    types = [t for t in EVENT_TYPES if t in present] + sorted(t for t in present if t not in EVENT_TYPES)
    colors = dict(zip(types, _colors(len(types))))
    series = _series(frame)
    markers = {s: _MARKERS[i % len(_MARKERS)] for i, s in enumerate(series)}
    responses = _responses(frame)
    fig, axes = _figure(len(responses))
    for ax, response in zip(axes, responses):
        fr = frame[frame["response"] == response]
        for s in series:
            for t in types:
                g = fr[(fr["series"] == s) & (fr["event_type"] == t)]
                if not g.empty:
                    ax.scatter(g["total_weight"] / 1e3, g["daf"], s=10, marker=markers[s], color=colors[t],
                               alpha=0.6, linewidths=0)
        ax.set_xlabel("Total gross weight of the event [kN]")
        ax.set_ylabel(DAF_LABELS[response])
        ax.axhline(1.0, color="0.6", linewidth=0.8, linestyle=":")
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], linestyle="", marker="o", color=colors[t], label=t.replace("_", " "))
               for t in types]
    if len(series) > 1:
        handles += [Line2D([], [], linestyle="", marker=markers[s], color="0.3", label=s) for s in series]
    axes[0].legend(handles=handles, fontsize="small")
    caption = (f"Dynamic amplification factor against the total gross weight of all vehicles of the event, "
               f"coloured by event type, at {_station_text(frame)}; {frame['sample'].nunique()} samples. "
               f"Heavy events govern design, so the DAF at the right of the plot matters most.")
    return _finish(fig, caption, path)


# --------------------------------------------------------------------------- time history

def representative_samples(samples: xr.Dataset, available=None, stations="governing",
                           response: str = "displacement") -> dict[str, int]:
    """One representative sample per bridge: the one whose DAF is closest to the median.

    Parameters
    ----------
    samples : xarray.Dataset
        The study's samples.
    available : sequence of int, optional
        Sample indices (the ``sample`` coordinate) to choose from, e.g. those whose time
        histories were kept (``keep_histories``); default all.
    stations : "governing", "all", float or dict
        Station per bridge at which the DAF is compared.
    response : {"displacement", "bending_moment"}
        Response whose DAF is compared.

    Returns
    -------
    dict
        ``{bridge: sample index}`` (``bridge`` is ``""`` without a ``bridge`` variable);
        a bridge without an available sample is left out.
    """
    frame = _frame(samples, stations)
    frame = frame[frame["response"] == response]
    out = {}
    for bridge, g in frame.groupby("bridge", sort=True):
        median = float(np.median(g["daf"]))
        cand = g if available is None else g[g["sample"].isin(list(available))]
        if cand.empty:
            continue
        out[bridge] = int(cand.loc[(cand["daf"] - median).abs().idxmin(), "sample"])
    return out


def plot_time_history(histories: xr.Dataset, sample=None, station=None, label: str | None = None,
                      path=None) -> Figure:
    """Dynamic against static displacement (and bending moment) of one event.

    Parameters
    ----------
    histories : xarray.Dataset
        ``displacement`` and ``static_displacement`` [m] (upward positive), optionally
        ``bending_moment`` and ``static_bending_moment`` [N m] (sagging positive), dims
        (time or step, station); or the output of
        :func:`bridgevbi.study.combine_histories` (dims (sample, step, station), with a
        ``time`` [s] variable), from which ``sample`` is selected.
    sample : int, optional
        The sample to plot from a Dataset with a ``sample`` dim (default the first).
    station : float, optional
        Station [m]; default that of the largest peak static displacement.
    label : str, optional
        Name of the bridge (or event) for the title and caption.
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Displacement [mm] and, if available, bending moment [kN m] against time [s].
    """
    h = histories
    for name in ("displacement", "static_displacement"):
        if name not in h.variables:
            raise ValueError(f"histories: no {name} variable")
    if "sample" in h.dims:
        h = h.isel(sample=0) if sample is None else h.sel(sample=sample)
        sample = int(h["sample"].values) if "sample" in h.variables else sample
    tdim = next(d for d in h["displacement"].dims if d != "station")
    if "time" in h.variables and h["time"].ndim == 1:
        t = np.asarray(h["time"].values, float)
    else:
        t = np.arange(h.sizes[tdim]) * float(h.attrs.get("time_step_s", 1.0))
    static_peak = np.abs(h["static_displacement"].transpose(tdim, "station").values)
    if station is None:
        with np.errstate(invalid="ignore"):
            peaks = np.nanmax(np.where(np.isfinite(static_peak), static_peak, -np.inf), axis=0)
        station = float(h["station"].values[int(np.argmax(peaks))])
    h = h.sel(station=float(station), method="nearest")
    station = float(h["station"].values)
    ok = np.isfinite(t) & np.isfinite(h["displacement"].values)  # drop the NaN padding of shorter events

    panels = [("displacement", "static_displacement", 1e3, "Displacement [mm]")]
    if ("bending_moment" in h.variables and "static_bending_moment" in h.variables
            and np.isfinite(h["bending_moment"].values[ok]).any()):
        panels.append(("bending_moment", "static_bending_moment", 1e-3, "Bending moment [kN m]"))
    fig = Figure(figsize=(7.5, 3.0 * len(panels)), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    dafs = []
    for ax, (dyn, sta, scale, ylabel) in zip(axes, panels):
        d = h[dyn].values[ok]
        s = h[sta].values[ok]
        daf = float(np.nanmax(np.abs(d)) / np.nanmax(np.abs(s)))
        dafs.append(f"DAF of {_RESPONSE_TEXT[dyn]} {daf:.3f}")
        ax.plot(t[ok], scale * s, color="0.35", linestyle="--", linewidth=1.2, label="static")
        ax.plot(t[ok], scale * d, color="C0", linewidth=1.0, label="dynamic")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small", loc="best")
    axes[-1].set_xlabel("Time [s]")
    who = " ".join(p for p in (label or "", f"sample {sample}" if sample is not None else "") if p)
    axes[0].set_title(f"{who + ': ' if who else ''}x = {station:g} m; {', '.join(dafs)}", fontsize="medium")
    caption = (f"Dynamic (solid) against static (dashed) response at x = {station:g} m of a representative "
               f"event{' on ' + label if label else ''}{f' (sample {sample})' if sample is not None else ''}: "
               f"{', '.join(dafs)}. Displacement upward positive; bending moment sagging positive.")
    return _finish(fig, caption, path)


# --------------------------------------------------------------------------- convergence

def plot_convergence(samples: xr.Dataset, stations="governing", confidence: float = 0.95,
                     shuffle_seed: int | None = None, path=None) -> Figure:
    """Running mean of the DAF and its confidence interval against the number of samples.

    Parameters
    ----------
    samples : xarray.Dataset
        The study's samples, in study order.
    stations : "governing", "all", float or dict
        Station per bridge (see the module docstring).
    confidence : float
        Level of the Student-t interval on the mean
        (:func:`bridgevbi.study.tables.running_statistics`).
    shuffle_seed : int, optional
        Permute the samples first (for a study whose order is structured, e.g. by road
        class, so that the running mean shows sampling error only).
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        Logarithmic sample axis; the legend gives the final mean and half width.
    """
    frame = _frame(samples, stations).sort_values("sample", kind="stable")
    series = _series(frame)
    colors = _colors(len(series))
    responses = _responses(frame)
    fig, axes = _figure(len(responses))
    finals = []
    for ax, response in zip(axes, responses):
        fr = frame[frame["response"] == response]
        lo, hi = [], []
        for name, color in zip(series, colors):
            x = fr.loc[fr["series"] == name, "daf"].to_numpy(float)
            if x.size == 0:
                continue
            rs = running_statistics(x, confidence=confidence, shuffle_seed=shuffle_seed)
            last = rs.iloc[-1]
            # the first few intervals are huge (t and s of 2 or 3 values); scale the axis
            # to n >= 10 so that the converged part, which the reader judges, stays visible
            tail = rs[rs["n"] >= min(10, max(2, x.size // 2))]
            lo.append(np.nanmin(tail[["mean", "ci_low"]].to_numpy()))
            hi.append(np.nanmax(tail[["mean", "ci_high"]].to_numpy()))
            ax.fill_between(rs["n"], rs["ci_low"], rs["ci_high"], color=color, alpha=0.2, linewidth=0)
            ax.plot(rs["n"], rs["mean"], color=color, linewidth=1.3,
                    label=f"{name}: {last['mean']:.3f} ± {last['half_width']:.3f} (n = {int(last['n'])})")
            finals.append(f"{name}, {_RESPONSE_TEXT[response]}: {last['mean']:.3f} ± {last['half_width']:.3f}")
        if lo and np.isfinite(lo).all() and np.isfinite(hi).all():
            pad = 0.1 * max(max(hi) - min(lo), 1e-3)
            ax.set_ylim(min(lo) - pad, max(hi) + pad)
        ax.set_xscale("log")
        ax.set_xlabel("Number of samples")
        ax.set_ylabel(f"Running mean {DAF_LABELS[response]}")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize="small")
    caption = (f"Running mean of the dynamic amplification factor (line) and its {100 * confidence:g} % "
               f"Student-t confidence interval (shaded) against the number of samples"
               f"{' (samples in random order)' if shuffle_seed is not None else ' (study order)'}. "
               f"Final: {'; '.join(finals)}. A flat line inside a narrow band means the study has enough "
               f"samples for the mean; the 95 % characteristic value needs many more.")
    return _finish(fig, caption, path)


# --------------------------------------------------------------------------- solve time

def plot_solve_time(samples: xr.Dataset, bins: int = 30, path=None) -> Figure:
    """Histogram of the wall time per sample.

    Parameters
    ----------
    samples : xarray.Dataset
        With ``solver_wall_time_s`` (time-integration kernel) and/or
        ``simulate_wall_time_s`` (whole ``bridgevbi.simulate`` call) [s].
    bins : int
        Number of bins, common to both histograms.
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
    """
    names = {"solver_wall_time_s": "solver kernel", "simulate_wall_time_s": "whole simulate() call"}
    data = {k: np.asarray(samples[k].values, float).ravel() for k in names if k in samples.variables}
    data = {k: v[np.isfinite(v)] for k, v in data.items()}
    data = {k: v for k, v in data.items() if v.size}
    if not data:
        raise ValueError("samples: neither solver_wall_time_s nor simulate_wall_time_s")
    everything = np.concatenate(list(data.values()))
    lo, hi = float(everything.min()), float(everything.max())
    edges = np.linspace(lo, hi if hi > lo else lo + 1e-3, int(bins) + 1)
    fig, (ax,) = _figure(1, width=6.0)
    parts = []
    for (k, v), color in zip(data.items(), ("C0", "C1")):
        ax.hist(v, bins=edges, color=color, alpha=0.45, label=f"{names[k]} (median {np.median(v):.3g} s)")
        ax.hist(v, bins=edges, color=color, histtype="step", linewidth=1.2)
        parts.append(f"{names[k]}: median {np.median(v):.3g} s, total {np.sum(v):.4g} s")
    ax.set_xlabel("Wall time per sample [s]")
    ax.set_ylabel("Number of samples")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    n = max(v.size for v in data.values())
    caption = (f"Wall time per sample of {n} samples ({'; '.join(parts)}). The difference between the "
               f"two is the event set-up and response recovery outside the solver kernel.")
    return _finish(fig, caption, path)


def plot_roughness_psd(realizations: dict, path=None) -> Figure:
    """Mean periodogram of each bridge's stored roughness realizations against ISO 8608.

    Parameters
    ----------
    realizations : dict
        ``{bridge: Dataset}`` of realization files (:mod:`bridgevbi.study.roughness`).
    path : str or path-like, optional
        Save the figure there.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per bridge: per class, the periodogram averaged over realizations and
        lanes (:func:`bridgevbi.study.roughness.periodogram`, log-binned), the class's
        geometric-mean PSD :math:`G_d(n_0)(n/n_0)^{-2}` and the class limits (factor 2).
    """
    from bridgevbi.study.roughness import class_psd, periodogram

    if not realizations:
        raise ValueError("realizations: expected at least one bridge")
    fig, axes = _figure(len(realizations), width=5.0)
    parts = []
    for ax, (bridge, ds) in zip(axes, realizations.items()):
        x = ds["x"].values
        dx = float(x[1] - x[0])
        classes = [str(c) for c in ds["road_class"].values]
        for letter, color in zip(classes, _colors(len(classes))):
            e = ds["elevation"].sel(road_class=letter).values
            n, g = periodogram(e, dx)
            edges = np.geomspace(max(n[0], 0.01), min(n[-1], 10.0), 40)
            idx = np.digitize(n, edges)
            centres, means = [], []
            for k in range(1, edges.size):
                sel = idx == k
                if sel.any():
                    centres.append(float(np.exp(np.mean(np.log(n[sel])))))
                    means.append(float(np.mean(g[sel])))
            ax.loglog(centres, means, "o", ms=3, color=color,
                      label=f"class {letter}: {e.shape[0]} x {e.shape[1]} profiles")
            ref = class_psd(letter, edges)
            ax.loglog(edges, ref, "-", color=color, lw=1.2)
            ax.fill_between(edges, ref / 2, ref * 2, color=color, alpha=0.12, lw=0)
            within = np.mean((np.asarray(means) >= class_psd(letter, np.asarray(centres)) / 2)
                             & (np.asarray(means) <= class_psd(letter, np.asarray(centres)) * 2))
            parts.append(f"{bridge} class {letter}: {100 * within:.0f} % of the bins within the class limits")
        ax.set_xlabel("Spatial frequency n [cycles/m]")
        ax.set_ylabel("Displacement PSD G_d(n) [m^3]")
        ax.set_title(f"{bridge}: {x[-1] - x[0]:.0f} m of road, dx = {dx:g} m", fontsize="medium")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize="small")
    caption = ("Road roughness realizations of the study: the periodogram (Hann window) averaged over "
               "realizations and lanes, in logarithmic bins (dots), against the ISO 8608 class "
               "mean G_d(n_0)(n/n_0)^-2 (line) and the class limits, a factor 2 either side (band). "
               "The lowest bins, at wavelengths comparable to the road length and near the band's lower "
               "limit (0.01 cycles/m), fall below the line: the window and the finite length smear the "
               "band edge. " + "; ".join(parts) + ".")
    return _finish(fig, caption, path)
