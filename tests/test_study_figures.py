"""Figures of a Monte Carlo study (bridgevbi.study.figures): the plotted data against the
samples, every station in a panel of its own bridge and response, one legend per panel,
axis labels with units, captions, PNG files written atomically, and studies of one or two
samples."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from test_study_tables import synthetic_samples

from bridgevbi.study.figures import (
    figure_caption,
    plot_convergence,
    plot_daf_by_road_class,
    plot_daf_vs_speed,
    plot_daf_vs_weight,
    plot_dynamic_increment,
    plot_roughness_psd,
    plot_solve_time,
    plot_time_history,
    representative_samples,
    resimulate_sample,
    vehicle_deck_times,
    write_caption,
)
from bridgevbi.study.tables import running_statistics


@pytest.fixture(scope="module")
def samples():
    return synthetic_samples(n=300, seed=2)


def _png_ok(path):
    assert path.is_file() and path.stat().st_size > 5000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(path.parent.glob(f".{path.name}.*"))  # no temporary file left


def _labels(fig):
    return [(ax.get_xlabel(), ax.get_ylabel()) for ax in fig.axes]


def _titles(fig):
    return [ax.get_title() for ax in fig.axes]


def _legend(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def _histories(sample=7):
    """A combine_histories-like Dataset: one event, 2 s on the deck, 1 s of free vibration,
    a 4 Hz oscillation of 10 % about the static response; NaN padding at the end."""
    t = np.arange(0.0, 3.2, 0.01)
    x = np.array([5.0, 10.0, 15.0])
    shape = np.sin(np.pi * x / 20.0)
    static = -1e-3 * np.sin(np.pi * np.clip(t / 2.0, 0.0, 1.0))[:, None] * shape
    dyn = static * (1.0 + 0.1 * np.sin(2 * np.pi * 4.0 * t))[:, None]
    ds = xr.Dataset(
        {
            "displacement": (("step", "station"), dyn),
            "static_displacement": (("step", "station"), static),
            "bending_moment": (("step", "station"), -1e9 * dyn),
            "static_bending_moment": (("step", "station"), -1e9 * static),
            "time": ("step", t),
        },
        coords={"station": x, "step": np.arange(t.size)},
    )
    ds = ds.where(ds.step < 300)  # the NaN padding of a shorter event
    return ds.expand_dims(sample=[sample])


def test_daf_by_road_class(samples, tmp_path):
    path = tmp_path / "figures" / "daf_by_road_class.png"
    fig = plot_daf_by_road_class(samples, path=path)
    assert isinstance(fig, Figure)
    # one panel per bridge (rows, alphabetical) and response (columns)
    assert _titles(fig) == [
        "cont3x40: displacement",
        "cont3x40: bending moment",
        "ss20: displacement",
        "ss20: bending moment",
    ]
    assert _labels(fig)[:2] == [
        ("Road roughness class (ISO 8608)", "DAF of displacement [-]"),
        ("Road roughness class (ISO 8608)", "DAF of bending moment [-]"),
    ]
    cont, ss = fig.axes[0], fig.axes[2]
    assert [t.get_text() for t in ss.get_xticklabels()] == ["A", "B", "C"]
    # every station of the bridge: both of cont3x40 (not only the governing 20 m), in its legend only
    assert _legend(cont) == ["x = 20 m", "x = 60 m"] and _legend(ss) == ["x = 10 m"]
    medians = [line for line in ss.lines if line.get_linewidth() == 1.8]
    assert len(medians) == 3
    x = samples.daf_displacement.sel(station=10.0).values
    bridge, road = samples.bridge.values, samples.road_class.values
    expect = [np.median(x[(bridge == "ss20") & (road == c)]) for c in "ABC"]
    np.testing.assert_allclose([float(m.get_ydata()[0]) for m in medians], expect, rtol=1e-12)
    # the number of samples above each box
    counts = sorted(int(t.get_text().removeprefix("n=")) for t in ss.texts)
    assert counts == sorted(int(((bridge == "ss20") & (road == c)).sum()) for c in "ABC")
    cap = figure_caption(fig)
    assert "road roughness class" in cap and "ss20 x = 10 m" in cap and "cont3x40 x = 20, 60 m" in cap
    _png_ok(path)
    with pytest.raises(ValueError, match="road_class"):
        plot_daf_by_road_class(samples.drop_vars("road_class"))


def test_daf_vs_speed(samples, tmp_path):
    path = tmp_path / "speed.png"
    fig = plot_daf_vs_speed(samples, path=path)
    assert _labels(fig)[0] == ("Speed [km/h]", "DAF of displacement [-]")
    assert _labels(fig)[1] == ("Speed [km/h]", "DAF of bending moment [-]")
    ss = fig.axes[2]
    assert _legend(ss) == ["x = 10 m", "5-95 % (bands of n >= 20)"]
    bars = [line for line in ss.lines if line.get_linewidth() == 2.2]
    assert len(bars) == 4  # one mean bar per designed speed
    x = samples.daf_displacement.sel(station=10.0).values
    on = samples.bridge.values == "ss20"
    for speed, bar in zip((40.0, 60.0, 80.0, 100.0), bars):
        ok = on & (samples.speed_kmh.values == speed)
        assert float(bar.get_ydata()[0]) == pytest.approx(np.mean(x[ok]), rel=1e-12)
        # a designed speed: the bar spans +-1 km/h about it
        np.testing.assert_allclose(bar.get_xdata(), [speed - 1.0, speed + 1.0])
    assert "5-95 % percentile range" in figure_caption(fig)
    _png_ok(path)
    # sampled speeds: bands; each bar covers the speeds of its band's samples
    fig = plot_daf_vs_speed(samples.drop_vars("speed_kmh"), stations={"ss20": 10.0, "cont3x40": 60.0})
    assert figure_caption(fig).count("x = 60 m") == 1
    ss = fig.axes[2]
    v = 3.6 * samples.mean_speed.values[on]
    for bar in (line for line in ss.lines if line.get_linewidth() == 2.2):
        lo, hi = bar.get_xdata()
        inside = v[(v >= lo) & (v <= hi)]
        assert inside.size and inside.min() == pytest.approx(lo) and inside.max() == pytest.approx(hi)


def test_daf_vs_weight_rings_the_heavy_events(samples, tmp_path):
    path = tmp_path / "weight.png"
    fig = plot_daf_vs_weight(samples, path=path)
    # one panel per bridge and station (rows) and response (columns)
    assert _titles(fig)[::2] == [
        "cont3x40: displacement, x = 20 m",
        "cont3x40: displacement, x = 60 m",
        "ss20: displacement, x = 10 m",
    ]
    assert _labels(fig)[0] == ("Total gross weight of the event [kN]", "DAF of displacement [-]")
    ax = fig.axes[4]
    filled = [c for c in ax.collections if isinstance(c, PathCollection) and len(c.get_facecolors())]
    rings = [c for c in ax.collections if isinstance(c, PathCollection) and not len(c.get_facecolors())]
    on = samples.bridge.values == "ss20"
    points = np.concatenate([c.get_offsets() for c in filled])
    np.testing.assert_allclose(np.sort(points[:, 0]), np.sort(samples.total_weight.values[on] / 1e3))
    static = samples.peak_static_displacement.sel(station=10.0).values[on]
    heavy = static >= np.quantile(static, 0.9)
    (ring,) = rings
    np.testing.assert_allclose(
        np.sort(ring.get_offsets()[:, 0]), np.sort(samples.total_weight.values[on][heavy] / 1e3)
    )
    assert _legend(ax) == ["single", "following", "side by side", "opposing", f"heavy event ({heavy.sum()})"]
    assert "top 10 %" in figure_caption(fig)
    _png_ok(path)


def test_dynamic_increment_in_physical_units(samples, tmp_path):
    path = tmp_path / "increment.png"
    fig = plot_dynamic_increment(samples, path=path)
    assert _labels(fig)[:2] == [
        ("max|static| [mm]", "max|dynamic| - max|static| [mm]"),
        ("max|static| [kN m]", "max|dynamic| - max|static| [kN m]"),
    ]
    ax = fig.axes[5]  # ss20, x = 10 m, bending moment
    on = samples.bridge.values == "ss20"
    static = samples.peak_static_bending_moment.sel(station=10.0).values[on]
    dyn = samples.peak_bending_moment.sel(station=10.0).values[on]
    pts = np.concatenate([c.get_offsets() for c in ax.collections])
    assert len(pts) == on.sum()
    order = np.argsort(pts[:, 0])
    np.testing.assert_allclose(pts[order, 0], np.sort(static) / 1e3, rtol=1e-12)
    np.testing.assert_allclose(pts[order, 1], ((dyn - static) / 1e3)[np.argsort(static)], rtol=1e-9)
    assert _legend(ax)[1] == "heavy events (" + str(int((static >= np.quantile(static, 0.9)).sum())) + ")"
    assert "mm for displacement, kN m for bending moment" in figure_caption(fig)
    _png_ok(path)


def test_representative_sample_is_the_median_heavy_event(samples):
    rep = representative_samples(samples)
    assert set(rep) == {"ss20", "cont3x40"}
    on = samples.bridge.values == "ss20"
    static = samples.peak_static_displacement.sel(station=10.0).values
    x = samples.daf_displacement.sel(station=10.0).values
    heavy = np.flatnonzero(on & (static >= np.quantile(static[on], 0.9)))
    best = heavy[np.argmin(np.abs(x[heavy] - np.median(x[heavy])))]
    assert rep["ss20"] == best
    assert rep == representative_samples(samples, available=samples.sample.values)
    assert "ss20" not in representative_samples(samples, available=[i for i in range(300) if i not in heavy])


def test_time_history(tmp_path):
    path = tmp_path / "history.png"
    fig = plot_time_history(_histories(), label="ss20", road_class="B", deck_times=[(0.0, 2.0)], path=path)
    assert _labels(fig) == [("", "Displacement [mm]"), ("Time [s]", "Bending moment [kN m]")]
    ax = fig.axes[0]
    dyn = next(line for line in ax.lines if line.get_label() == "dynamic")
    assert np.nanmax(dyn.get_xdata()) < 3.0  # NaN padding dropped
    assert np.min(dyn.get_ydata()) == pytest.approx(-1.1, abs=0.02)  # 1 mm static, +10 %: x = 10 m chosen
    title = ax.get_title()
    assert "x = 10 m" in title and "sample 7" in title and "road class B" in title
    enters = next(line for line in ax.lines if line.get_label() == "vehicle enters the deck")
    assert list(enters.get_xdata()) == [0.0]
    assert _legend(ax) == ["static", "dynamic", "vehicle enters the deck", "vehicle leaves the deck"]
    cap = figure_caption(fig)
    assert "representative event on ss20 (sample 7), road class B" in cap and "DAF of displacement 1.0" in cap
    _png_ok(path)
    cap_path = write_caption(fig, tmp_path / "history.rst")
    assert cap_path.read_text() == cap + "\n"
    # a single event without sample dim, displacement only, at a given station
    one = _histories().isel(sample=0)[["displacement", "static_displacement", "time"]]
    fig = plot_time_history(one, station=5.0)
    assert len(fig.axes) == 1 and "x = 5 m" in fig.axes[0].get_title()


def _mini_study(tmp_path):
    """Two solved samples of a 10 m beam (one and two vehicles, class A road) through the
    study runner: the design, samples.nc and the seed rule of a real study."""
    from bridgevbi.study.runner import run_samples

    bridge = {"spans": [10.0], "flexural_rigidity": 5e9, "mass_per_length": 6000.0, "modes": 3}
    road = {"roughness": "A", "approach_length": 5.0}
    vehicle = {"model": "M1", "speed": 15.0, "position": -5.0}
    scenarios = [
        {
            "bridge": bridge,
            "road": road,
            "vehicles": [vehicle],
            "solver": {"time_step": 0.005},
            "output": {"stations": [5.0], "vehicle_response": False},
        },
        {
            "bridge": bridge,
            "road": road,
            "vehicles": [vehicle, {**vehicle, "position": -12.0}],
            "solver": {"time_step": 0.005},
            "output": {"stations": [5.0], "vehicle_response": False},
        },
    ]
    metadata = [{"bridge": "b10", "road_class": "A"}, {"bridge": "b10", "road_class": "A"}]
    root = np.random.SeedSequence(77).spawn(2)[1]
    samples = run_samples(scenarios, tmp_path / "chunks", metadata=metadata, seed=root)
    return {"scenarios": scenarios, "metadata": metadata}, samples


def test_resimulated_sample_matches_the_study_and_marks_the_vehicles(tmp_path):
    """The representative event is simulated again from the design with the sample's seed:
    its peaks equal samples.nc (1e-9 relative: the same computation); a changed sample is
    refused.  Entry and exit times from the axle positions: a vehicle at 15 m/s whose
    front axle starts 5 m before a 10 m deck enters after 5/15 s."""
    design, samples = _mini_study(tmp_path)
    event = resimulate_sample(design, samples, 1)
    np.testing.assert_allclose(
        np.abs(event.displacement.values).max(axis=0),
        samples.peak_displacement.sel(sample=1).values,
        rtol=1e-9,
    )
    assert json.loads(event.attrs["sample_metadata"])["road_class"] == "A"
    times = vehicle_deck_times(event)
    assert len(times) == 2
    assert times[0][0] == pytest.approx(5.0 / 15.0, abs=0.0051)  # within one time step
    assert times[1][0] == pytest.approx(12.0 / 15.0, abs=0.0051)
    assert times[0][1] > times[0][0] + 10.0 / 15.0
    fig = plot_time_history(event, sample=1, label="b10", path=tmp_path / "h.png")
    assert "road class A" in fig.axes[0].get_title()
    tampered = samples.copy(deep=True)
    tampered["peak_displacement"][1] *= 1.0 + 1e-6
    with pytest.raises(RuntimeError, match="sample 1"):
        resimulate_sample(design, tampered, 1)


def test_convergence(samples, tmp_path):
    path = tmp_path / "convergence.png"
    fig = plot_convergence(samples, path=path)
    assert _labels(fig)[0] == ("Number of samples", "Running mean DAF of displacement [-]")
    ax = fig.axes[2]  # ss20, displacement
    assert ax.get_xscale() == "log"
    (line,) = ax.lines
    x = samples.daf_displacement.sel(station=10.0).values[samples.bridge.values == "ss20"]
    np.testing.assert_allclose(line.get_ydata(), running_statistics(x)["mean"])
    assert f"n = {x.size}" in line.get_label() and line.get_label().startswith("x = 10 m")
    assert len(fig.axes[0].lines) == 2  # cont3x40: both stations
    lo, hi = ax.get_ylim()
    assert hi - lo < 0.5  # scaled to the converged part, not to the huge first intervals
    assert "95 % Student-t confidence interval" in figure_caption(fig)
    _png_ok(path)
    shuffled = plot_convergence(samples, shuffle_seed=0)
    assert "random order" in figure_caption(shuffled)


def test_solve_time(samples, tmp_path):
    path = tmp_path / "solve_time.png"
    slow = samples.copy(deep=True)
    slow["solver_wall_time_s"][0] = 100.0  # a compile outlier
    fig = plot_solve_time(slow, path=path)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel()) == (
        "Wall time per sample [s] (logarithmic)",
        "Number of samples",
    )
    assert ax.get_xscale() == "log"
    heights = [p.get_height() for p in ax.patches if isinstance(p, Rectangle)]
    assert sum(heights) == 2 * samples.sizes["sample"]  # two filled histograms (solver, simulate)
    # the bulk is spread over many bins, not piled into one by the outlier
    assert max(heights) < 0.3 * samples.sizes["sample"]
    assert "solver kernel: median" in figure_caption(fig) and "1 sample(s) slower" in figure_caption(fig)
    _png_ok(path)
    only = plot_solve_time(samples.drop_vars("simulate_wall_time_s"))
    assert "simulate()" not in figure_caption(only)
    with pytest.raises(ValueError, match="solver_wall_time_s"):
        plot_solve_time(samples.drop_vars(["simulate_wall_time_s", "solver_wall_time_s"]))


@pytest.mark.parametrize("n", [1, 2])
@pytest.mark.parametrize(
    "plot",
    [
        plot_daf_by_road_class,
        plot_daf_vs_speed,
        plot_daf_vs_weight,
        plot_dynamic_increment,
        plot_convergence,
        plot_solve_time,
    ],
)
def test_every_figure_of_a_one_or_two_sample_study(plot, n, tmp_path):
    """One bridge, one station, 1 or 2 samples: every figure is drawn; a panel whose
    statistic needs more samples says so (the convergence figure used to stop with
    "zero-size array to reduction operation fmin")."""
    ds = synthetic_samples(n=40, seed=3)
    ds = ds.isel(sample=np.flatnonzero(ds.bridge.values == "ss20")[:n], station=[0])
    fig = plot(ds, path=tmp_path / "f.png")
    _png_ok(tmp_path / "f.png")
    assert figure_caption(fig)
    if plot is plot_convergence and n == 1:
        texts = [t.get_text() for ax in fig.axes for t in ax.texts]
        assert texts and all("not enough samples" in t for t in texts)
    if plot is plot_convergence and n == 2:
        assert all(len(ax.lines) == 1 for ax in fig.axes)


def test_roughness_psd_of_one_realization(tmp_path):
    from bridgevbi.study.roughness import realizations

    ds = realizations(3, 0, ["A"], 1, 1, -50.0, 70.0)
    fig = plot_roughness_psd({"one": ds}, path=tmp_path / "psd.png")
    _png_ok(tmp_path / "psd.png")
    assert _legend(fig.axes[0]) == ["class A: 1 x 1 profiles"]
    assert "Welch" in figure_caption(fig)
