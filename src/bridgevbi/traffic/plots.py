"""Figures of random traffic: a TVDUM Fig. 8-like sample and automaton space–time diagrams.

* :func:`plot_traffic_sample` — the gross weight [kN] of every vehicle of a traffic table
  against its position [m], one stem per vehicle coloured by vehicle model (class), one
  marker per lane and direction; the form of Fig. 8 of Li et al. (2018, TVDUM), which shows
  samples of about 100 vehicles over about 3000 m (general) and 1500 m (busy operation).
* :func:`plot_space_time` — the classic cellular-automaton space–time diagram (Nagel &
  Schreckenberg 1992, Fig. 1): each row is the road at one time (time increasing
  downwards), each vehicle a mark at its position coloured by its speed, so that jams show
  as stripes moving backwards against the traffic.

The figures are built with the object-oriented matplotlib API on the Agg canvas (no
``pyplot`` state, no display needed); each function returns the
:class:`matplotlib.figure.Figure` and, given ``path``, saves it there atomically (a
temporary file beside it renamed onto it), in the format of the path's suffix.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from bridgevbi.errors import ScenarioError
from bridgevbi.io import write_atomic

_MARKERS = ("o", "s", "^", "v", "D", "P", "X", "*")


def save_figure(fig: Figure, path, dpi: int = 150) -> Path:
    """Save ``fig`` to ``path`` via a temporary file and an atomic rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fmt = path.suffix.lstrip(".").lower() or "png"
    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    return write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=dpi), suffix=f".{fmt}")


def _new_axes(ax, figsize):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.add_subplot()


def _need(table, columns, key):
    if not isinstance(table, pd.DataFrame):
        raise ScenarioError(key, "expected a pandas DataFrame")
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise ScenarioError(key, f"missing columns {missing}")


def plot_traffic_sample(
    table: pd.DataFrame,
    ax=None,
    path=None,
    *,
    x: str = "position_m",
    color_by: str = "model",
    title: str | None = None,
) -> Figure:
    """Vehicle weight against position, coloured by model, like TVDUM Fig. 8.

    Parameters
    ----------
    table : pandas.DataFrame
        Traffic table with columns ``model`` (or ``color_by``), ``gross_weight_kN`` [kN],
        ``position_m`` [m] (or ``x``), ``lane`` and ``direction``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default a new figure.
    path : str or Path, optional
        Save the figure there (format from the suffix, e.g. ``.png``, ``.pdf``).
    x : str
        Column on the horizontal axis [m].
    color_by : str
        Column whose values get one colour each (``model`` or ``class``).
    title : str, optional
        Default: "<n> vehicles over <range> m".

    Returns
    -------
    matplotlib.figure.Figure
    """
    _need(table, [x, "gross_weight_kN", color_by, "lane", "direction"], "table")
    fig, ax = _new_axes(ax, (9.0, 3.6))
    pos = table[x].to_numpy(dtype=float)
    weight = table["gross_weight_kN"].to_numpy(dtype=float)
    groups = table[color_by].astype(str).to_numpy()
    names = sorted(set(groups), key=lambda s: (len(s), s))  # M1 < M2 < … < M10
    cmap = matplotlib.colormaps["tab10"]
    colours = {name: cmap(k % 10) for k, name in enumerate(names)}
    streams = sorted(
        set(zip(table["direction"].astype(int), table["lane"].astype(int))), key=lambda dl: (-dl[0], dl[1])
    )
    marker = {dl: _MARKERS[k % len(_MARKERS)] for k, dl in enumerate(streams)}
    for name in names:
        sel = groups == name
        ax.vlines(pos[sel], 0.0, weight[sel], colors=[colours[name]], linewidth=1.2)
    for dl in streams:
        sel = (table["direction"].astype(int).to_numpy() == dl[0]) & (
            table["lane"].astype(int).to_numpy() == dl[1]
        )
        ax.scatter(
            pos[sel],
            weight[sel],
            c=[colours[g] for g in groups[sel]],
            marker=marker[dl],
            s=18,
            zorder=3,
            edgecolors="none",
        )
    handles = [Line2D([], [], color=colours[n], marker="o", linestyle="-", label=n) for n in names]
    if len(streams) > 1:
        handles += [
            Line2D(
                [],
                [],
                color="0.3",
                marker=marker[dl],
                linestyle="none",
                label=f"direction {dl[0]:+d}, lane {dl[1]}",
            )
            for dl in streams
        ]
    ax.legend(handles=handles, fontsize="small", loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    ax.set_xlabel("Position [m]" if x == "position_m" else f"{x} [m]")
    ax.set_ylabel("Gross vehicle weight [kN]")
    ax.set_ylim(0.0, max(float(np.nanmax(weight, initial=1.0)) * 1.25, 1.0))
    span = float(np.ptp(pos)) if pos.size else 0.0
    ax.set_title(title if title is not None else f"{len(table)} vehicles over {span:.0f} m")
    ax.grid(True, axis="y", alpha=0.3)
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_space_time(
    trajectories: pd.DataFrame,
    direction: int = 1,
    lane: int = 0,
    ax=None,
    path=None,
    *,
    time_range=None,
    road_length=None,
    max_points: int = 400_000,
) -> Figure:
    """Space–time diagram of one lane of the cellular automaton.

    Parameters
    ----------
    trajectories : pandas.DataFrame
        Automaton output (``time_s``, ``direction``, ``lane``, ``position_m``,
        ``speed_mps``), e.g. ``simulate_automaton(...).trajectories``, or smoothed ones.
    direction, lane : int
        Which lane of which direction.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; default a new figure.
    path : str or Path, optional
        Save the figure there.
    time_range : (float, float), optional
        Times shown [s]; default all (thinned in time to at most ``max_points`` marks).
    road_length : float, optional
        Ring length [m] for wrapping the positions; default ``attrs["road_length"]``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _need(trajectories, ["time_s", "direction", "lane", "position_m", "speed_mps"], "trajectories")
    L = road_length if road_length is not None else trajectories.attrs.get("road_length")
    if L is None or not np.isfinite(L) or L <= 0:
        raise ScenarioError("road_length", "give the ring length [m] (or automaton trajectories)")
    sel = trajectories[(trajectories["direction"] == direction) & (trajectories["lane"] == lane)]
    if time_range is not None:
        sel = sel[(sel["time_s"] >= time_range[0]) & (sel["time_s"] <= time_range[1])]
    if sel.empty:
        raise ScenarioError(
            "lane",
            f"no vehicle in direction {direction}, lane {lane}"
            + (f" during {time_range}" if time_range is not None else ""),
        )
    times = np.unique(sel["time_s"].to_numpy())
    stride = max(1, int(np.ceil(len(sel) / max_points)))
    if stride > 1:  # keep whole rows (every stride-th time), so the diagram stays readable
        sel = sel[np.isin(sel["time_s"].to_numpy(), times[::stride])]
    fig, ax = _new_axes(ax, (7.0, 6.0))
    s = np.mod(sel["position_m"].to_numpy(dtype=float), float(L))
    t = sel["time_s"].to_numpy(dtype=float)
    v = sel["speed_mps"].to_numpy(dtype=float)
    marks = ax.scatter(
        s,
        t,
        c=v,
        s=2.0,
        marker="s",
        cmap="viridis",
        vmin=0.0,
        vmax=max(float(np.nanmax(v, initial=1.0)), 1e-9),
        edgecolors="none",
        rasterized=True,
    )
    fig.colorbar(marks, ax=ax, label="Speed [m/s]")
    ax.set_xlim(0.0, float(L))
    ax.set_ylim(float(t.max()), float(t.min()))  # time runs downwards
    ax.set_xlabel("Position along the road [m]")
    ax.set_ylabel("Time [s]")
    ax.set_title(f"Space–time diagram, direction {direction:+d}, lane {lane}")
    if path is not None:
        save_figure(fig, path)
    return fig
