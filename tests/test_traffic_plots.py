"""Tests of the traffic figures (bridgevbi.traffic.plots): artists, labels with units, and
non-empty image files written atomically (no temporary file left beside them)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.figure import Figure

from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.automaton import simulate_automaton
from bridgevbi.traffic.plots import plot_space_time, plot_traffic_sample


@pytest.fixture(scope="module")
def table():
    """100 vehicles of M1–M7 in two lanes, like a TVDUM Fig. 8 sample (built here)."""
    rng = np.random.default_rng(0)
    n = 100
    return pd.DataFrame(
        {
            "vehicle_id": np.arange(n),
            "model": rng.choice([f"M{k}" for k in range(1, 8)], n),
            "gross_weight_kN": np.exp(rng.normal(np.log(150.0), 0.6, n)),
            "position_m": -np.cumsum(rng.gamma(12.9, 2.3, n)),
            "lane": rng.integers(0, 2, n),
            "direction": 1,
        }
    )


def _png_ok(path):
    assert path.is_file() and path.stat().st_size > 5000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(path.parent.glob(f".{path.name}.*"))  # no temporary file left


def test_traffic_sample(table, tmp_path):
    path = tmp_path / "fig" / "sample.png"
    fig = plot_traffic_sample(table, path=path)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "Position [m]"
    assert ax.get_ylabel() == "Gross vehicle weight [kN]"
    assert ax.get_title().startswith("100 vehicles over")
    # one stem per vehicle (a LineCollection per model) and one marker per vehicle
    stems = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(stems) == table.model.nunique()
    assert sum(len(c.get_segments()) for c in stems) == len(table)
    marks = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert sum(len(c.get_offsets()) for c in marks) == len(table)
    tops = np.sort(np.concatenate([c.get_offsets()[:, 1] for c in marks]))
    np.testing.assert_allclose(tops, np.sort(table.gross_weight_kN))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:7] == [f"M{k}" for k in range(1, 8)]
    assert "direction +1, lane 0" in labels and "direction +1, lane 1" in labels
    _png_ok(path)


def test_traffic_sample_into_axes_and_errors(table):
    fig = Figure()
    ax = fig.add_subplot()
    assert plot_traffic_sample(table[table.lane == 0], ax=ax) is fig
    with pytest.raises(ScenarioError) as err:
        plot_traffic_sample(table.drop(columns="gross_weight_kN"))
    assert err.value.key == "table" and "gross_weight_kN" in str(err.value)


def test_space_time(tmp_path):
    traj = simulate_automaton(
        {"road_length": 750, "density": 35, "steps": 200, "seed": 1, "directions": [1, -1]}
    ).trajectories
    path = tmp_path / "space_time.png"
    fig = plot_space_time(traj, direction=-1, lane=1, path=path)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "Position along the road [m]"
    assert ax.get_ylabel() == "Time [s]"
    assert "direction -1, lane 1" in ax.get_title()
    assert fig.axes[1].get_ylabel() == "Speed [m/s]"  # the colour bar
    marks = ax.collections[0]
    sel = traj[(traj.direction == -1) & (traj.lane == 1)]
    assert len(marks.get_offsets()) == len(sel)
    xy = marks.get_offsets()
    assert xy[:, 0].min() >= 0 and xy[:, 0].max() < traj.attrs["road_length"]
    assert ax.get_ylim()[0] > ax.get_ylim()[1]  # time runs downwards
    _png_ok(path)
    # thinned to whole time rows when there are too many marks
    fig = plot_space_time(traj, max_points=1000)
    times = np.unique(fig.axes[0].collections[0].get_offsets()[:, 1])
    assert len(fig.axes[0].collections[0].get_offsets()) <= 2000 and len(times) < 201
    with pytest.raises(ScenarioError) as err:
        plot_space_time(traj, lane=5)
    assert err.value.key == "lane"
