"""Tables of a Monte Carlo study (bridgevbi.study.tables): statistics against numpy/scipy
computed here, the multiple-presence arithmetic of 002's Table 2, the code comparison's
structure, and the CSV/Markdown files."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from scipy import stats

from bridgevbi import ScenarioError
from bridgevbi.study.codes import CODE_PROVISIONS, jtg_d60_daf
from bridgevbi.study.tables import (
    code_comparison,
    daf_frame,
    daf_summary,
    format_number,
    governing_stations,
    headline_markdown,
    headline_table,
    markdown_table,
    multiple_presence,
    order_statistic_min_samples,
    quantile_interval,
    running_statistics,
    speed_band_labels,
    write_table,
)

EVENT_TYPES = ["single", "following", "side_by_side", "opposing"]


def synthetic_samples(n=600, seed=1) -> xr.Dataset:
    """A two-bridge study with normal DAFs of known mean: 1.05 + 0.10 (road B) + 0.20
    (road C), σ = 0.05; bridge ``ss20`` has station 10 m, ``cont3x40`` stations 20 and
    60 m (NaN at the other bridge's stations, as combine_chunks gives); 20 m governs."""
    rng = np.random.default_rng(seed)
    bridge = rng.choice(["ss20", "cont3x40"], n)
    road = rng.choice(list("ABC"), n)
    event = rng.choice(EVENT_TYPES, n, p=[0.5, 0.2, 0.2, 0.1])
    speed = rng.choice([40.0, 60.0, 80.0, 100.0], n)
    mean = 1.05 + 0.10 * (road == "B") + 0.20 * (road == "C")
    dd = mean[:, None] + 0.05 * rng.standard_normal((n, 3))
    dm = dd - 0.02
    on = np.zeros((n, 3), bool)
    on[bridge == "ss20", 0] = True
    on[bridge == "cont3x40", 1:] = True
    dd[~on] = np.nan
    dm[~on] = np.nan
    static = np.where(on, rng.uniform(1e-3, 2e-3, (n, 3)) * np.array([1.0, 3.0, 1.0]), np.nan)
    return xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), dd),
            "daf_bending_moment": (("sample", "station"), dm),
            "peak_static_displacement": (("sample", "station"), static),
            "peak_static_bending_moment": (("sample", "station"), 1e6 * static),
            # the peaks consistent with the DAFs, as summarize_event gives them
            "peak_displacement": (("sample", "station"), dd * static),
            "peak_bending_moment": (("sample", "station"), dm * 1e6 * static),
            "total_weight": ("sample", rng.uniform(1e5, 6e5, n), {"units": "N"}),
            "mean_speed": ("sample", speed / 3.6 + rng.normal(0, 0.2, n), {"units": "m s-1"}),
            "speed_kmh": ("sample", speed),
            "bridge": ("sample", bridge),
            "road_class": ("sample", road),
            "event_type": ("sample", event),
            "seed": ("sample", np.arange(n)),
            "n_vehicles": ("sample", np.where(event == "single", 1, 2)),
            "solver_wall_time_s": ("sample", rng.gamma(4.0, 0.01, n), {"units": "s"}),
            "simulate_wall_time_s": ("sample", rng.gamma(4.0, 0.012, n), {"units": "s"}),
        },
        coords={"sample": np.arange(n), "station": [10.0, 20.0, 60.0]},
    )


@pytest.fixture(scope="module")
def samples():
    return synthetic_samples()


@pytest.fixture(scope="module")
def summary(samples):
    return daf_summary(samples)


def _values(samples, bridge, station, var="daf_displacement", **where):
    ok = samples.bridge.values == bridge
    for k, v in where.items():
        ok &= samples[k].values == v
    return samples[var].sel(station=station).values[ok]


def test_long_frame_drops_other_bridges_stations(samples):
    f = daf_frame(samples)
    ss = f[(f.bridge == "ss20")]
    assert set(ss.station) == {10.0}
    assert (f.bridge == "cont3x40").sum() == 2 * 2 * (samples.bridge.values == "cont3x40").sum()
    assert set(f.response) == {"displacement", "bending_moment"}
    # four designed speeds: "auto" groups by the exact speeds
    assert f.attrs["speed_bands"] == ["40", "60", "80", "100"]
    assert f.peak_static.notna().all()


def _order_statistic_interval(x, q, c):
    """Reference: scipy's order-statistic interval on the q-quantile (quantile_test)."""
    ci = stats.quantile_test(x, q=float(np.quantile(x, q)), p=q).confidence_interval(c)
    return float(ci.low), float(ci.high)


def test_group_statistics_equal_numpy_and_scipy(samples, summary):
    x = _values(samples, "ss20", 10.0, road_class="B")
    row = summary[
        (summary.bridge == "ss20")
        & (summary.station == 10.0)
        & (summary.response == "displacement")
        & (summary.road_class == "B")
        & (summary.speed_band == "all")
        & (summary.event_type == "all")
        & (summary.traffic == "all")
        if "traffic" in summary
        else (summary.bridge == "ss20")
        & (summary.station == 10.0)
        & (summary.response == "displacement")
        & (summary.road_class == "B")
        & (summary.speed_band == "all")
        & (summary.event_type == "all")
    ]
    assert len(row) == 1
    r = row.iloc[0]
    n = x.size
    assert r.n == n >= 80  # the upper order-statistic bound exists from n = 72
    assert r["mean"] == pytest.approx(np.mean(x), rel=1e-12)
    assert r["std"] == pytest.approx(np.std(x, ddof=1), rel=1e-12)
    for col, p in (("p05", 5), ("p50", 50), ("p95", 95)):
        assert r[col] == pytest.approx(np.percentile(x, p), rel=1e-12)
    lo, hi = stats.t.interval(0.95, n - 1, loc=np.mean(x), scale=stats.sem(x))
    assert (r.mean_ci_low, r.mean_ci_high) == pytest.approx((lo, hi), rel=1e-12)
    assert r.characteristic == pytest.approx(np.quantile(x, 0.95), rel=1e-12)
    assert r.characteristic_normal == pytest.approx(
        np.mean(x) + 1.6448536269514722 * np.std(x, ddof=1), rel=1e-12
    )
    # the order-statistic interval: sample values, as scipy.stats.quantile_test chooses them
    assert (r.characteristic_ci_low, r.characteristic_ci_high) == _order_statistic_interval(x, 0.95, 0.95)
    for n_small in (2, 20, 59, 71, 72, 73, 150):
        for q, c in ((0.95, 0.95), (0.5, 0.9), (0.9, 0.99)):
            y = np.random.default_rng(n_small).normal(size=n_small)
            np.testing.assert_equal(quantile_interval(y, q, c), _order_statistic_interval(y, q, c))
    assert r.characteristic_ci_low < r.characteristic < r.characteristic_ci_high


def test_no_interval_for_small_groups(samples, summary):
    """Groups of 2 to 19 DAFs get no interval (the code before gave t-intervals of any
    n >= 2, e.g. [-2.0, 4.8] for skewed groups of 2); from 20 they do."""
    small = summary[(summary.n >= 2) & (summary.n < 20)]
    assert len(small) > 20
    assert (
        small[["mean_ci_low", "mean_ci_high", "characteristic_ci_low", "characteristic_ci_high"]]
        .isna()
        .all()
        .all()
    )
    large = summary[summary.n >= 20]
    assert large[["mean_ci_low", "mean_ci_high", "characteristic_ci_low"]].notna().all().all()
    # upper bound of the 95 % quantile at 95 % confidence: from n = 72 (0.95^72 < 0.025 < 0.95^71)
    assert order_statistic_min_samples(0.95, 0.95) == (2, 72)
    assert 0.95**72 <= 0.025 < 0.95**71
    assert large.loc[large.n < 72, "characteristic_ci_high"].isna().all()
    assert large.loc[large.n >= 72, "characteristic_ci_high"].notna().all()
    heavy_small = summary[summary.n_heavy < 20]
    assert heavy_small[["heavy_mean_ci_low", "heavy_mean_ci_high"]].isna().all().all()
    md = markdown_table(headline_markdown(daf_summary(samples.isel(sample=slice(0, 12)))))
    assert "(no interval: n < 20)" in md


def test_quantile_interval_covers_the_true_quantile():
    """400 groups of 100 normal DAFs (mu = 1.1, sigma = 0.05): the order-statistic interval
    covers the true 95 % quantile mu + 1.6449 sigma in a fraction p of the groups, p the
    exact binomial coverage of the chosen order statistics (>= 0.95 by construction; for
    n = 100 it is P(89 <= K <= 98), K ~ B(100, 0.95)).  The count is binomial(400, p):
    within 3.5 standard deviations (about 15) of 400 p."""
    rng = np.random.default_rng(np.random.SeedSequence(8608))
    groups, size = 400, 100
    daf = rng.normal(1.1, 0.05, groups * size)
    ds = xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), daf[:, None]),
            "replicate": ("sample", np.repeat(np.arange(groups), size)),
        },
        coords={"station": [5.0]},
    )
    df = daf_summary(ds, by=("replicate", "response"), margins=False)
    assert len(df) == groups
    true_q = 1.1 + 0.05 * stats.norm.ppf(0.95)
    covered = int(((df.characteristic_ci_low <= true_q) & (true_q <= df.characteristic_ci_high)).sum())
    # the order statistics chosen for n = 100, from one group: their ranks l, u (1-based)
    x = np.sort(daf[:size])
    l = int(np.flatnonzero(x == df.characteristic_ci_low.iloc[0])[0]) + 1
    u = int(np.flatnonzero(x == df.characteristic_ci_high.iloc[0])[0]) + 1
    p = stats.binom.cdf(u - 1, size, 0.95) - stats.binom.cdf(l - 1, size, 0.95)
    assert p >= 0.95
    assert abs(covered - groups * p) <= 3.5 * math.sqrt(groups * p * (1 - p)), (covered, p)


def test_heavy_events_and_dynamic_increment():
    """DAF = 1 + 0.2 mm / static: the smaller the static effect, the larger the DAF, while
    the dynamic increment max|dyn| - max|static| is 0.2 mm for every event.  The heavy
    events (static >= its 0.9 quantile) have the DAFs of the largest static effects,
    computed here with numpy; the increment obeys peak_dynamic = DAF x peak_static."""
    rng = np.random.default_rng(np.random.SeedSequence(31))
    n = 200
    static = rng.uniform(0.5e-3, 4e-3, (n, 1))
    daf = 1.0 + 0.2e-3 / static
    ds = xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), daf),
            "peak_static_displacement": (("sample", "station"), static),
            "peak_displacement": (("sample", "station"), daf * static),
            "daf_bending_moment": (("sample", "station"), daf),
            "peak_static_bending_moment": (("sample", "station"), 1e6 * static),
            "peak_bending_moment": (("sample", "station"), 1e6 * daf * static),
        },
        coords={"station": [20.0]},
    )
    df = daf_summary(ds, margins=False)
    heavy = static[:, 0] >= np.quantile(static[:, 0], 0.9)
    assert heavy.sum() == 20
    for response, scale, unit in (("displacement", 1e3, "mm"), ("bending_moment", 1e3, "kN m")):
        r = df[df.response == response].iloc[0]
        assert r.n_heavy == 20 and r.unit == unit
        assert r.heavy_mean == pytest.approx(np.mean(daf[heavy, 0]), rel=1e-12)
        assert r.heavy_mean < r["mean"] - 0.05  # the ratio is inflated by small static effects
        assert r.dynamic_increment_mean == pytest.approx(
            0.2, rel=1e-9
        )  # 0.2 mm, 0.2 kN m (= 1e6 x 0.2e-3 N m)
        assert r.heavy_dynamic_increment_mean == pytest.approx(0.2, rel=1e-9)
        assert r.static_mean == pytest.approx(scale * np.mean(static), rel=1e-12)
        assert r.heavy_static_threshold == pytest.approx(scale * np.quantile(static, 0.9), rel=1e-12)
        assert r.heavy_mean_ci_low < r.heavy_mean < r.heavy_mean_ci_high  # n_heavy = 20: an interval
    top5 = daf_summary(ds, margins=False, heavy_event_quantile=0.95)
    assert (top5.n_heavy == 10).all()
    with pytest.raises(ScenarioError, match="heavy_event_quantile"):
        daf_summary(ds, heavy_event_quantile=1.0)


def test_margins_pool_the_non_structural_keys(samples, summary):
    top = summary[
        (summary.road_class == "all") & (summary.speed_band == "all") & (summary.event_type == "all")
    ]
    # one headline row per bridge, station and response: 1 + 2 stations, 2 responses
    assert len(top) == 6
    r = top[(top.bridge == "cont3x40") & (top.station == 20.0) & (top.response == "bending_moment")].iloc[0]
    x = _values(samples, "cont3x40", 20.0, "daf_bending_moment")
    assert r.n == x.size
    assert r.characteristic == pytest.approx(np.quantile(x, 0.95), rel=1e-12)
    by_class = summary[
        (summary.bridge == "ss20")
        & (summary.response == "displacement")
        & (summary.speed_band == "all")
        & (summary.event_type == "all")
    ]
    assert list(by_class.road_class) == ["A", "B", "C", "all"]
    np.testing.assert_allclose(by_class["mean"].iloc[:3], [1.05, 1.15, 1.25], atol=0.012)
    # displacement before bending moment, and speeds in speed order
    assert summary.response.iloc[0] == "displacement"
    assert list(dict.fromkeys(summary.speed_band)) == ["40", "60", "80", "100", "all"]


def test_mean_interval_covers_the_true_mean():
    """200 groups of 30 normal DAFs (μ = 1.1, σ = 0.05): about 95 % of the t intervals
    cover μ (binomial: 190 ± 3 σ_binomial = 190 ± 9)."""
    rng = np.random.default_rng(11)
    groups, size = 200, 30
    daf = rng.normal(1.1, 0.05, groups * size)
    ds = xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), daf[:, None]),
            "replicate": ("sample", np.repeat(np.arange(groups), size)),
        },
        coords={"station": [5.0]},
    )
    df = daf_summary(ds, by=("replicate", "response"), margins=False)
    assert len(df) == groups and (df.n == size).all()
    covered = ((df.mean_ci_low <= 1.1) & (1.1 <= df.mean_ci_high)).sum()
    assert 181 <= covered <= 199
    # n = 30 < 72: the order-statistic interval has a lower bound only
    assert df.characteristic_ci_low.notna().all() and df.characteristic_ci_high.isna().all()
    # the 95 % quantile of N(1.1, 0.05) is 1.1822; the mean of the group estimates is near it
    assert df.characteristic.mean() == pytest.approx(1.1 + 0.05 * 1.6449, abs=0.01)


def test_missing_keys_and_responses_are_skipped():
    rng = np.random.default_rng(0)
    n = 40
    ds = xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), rng.normal(1.1, 0.05, (n, 1))),
            "mean_speed": ("sample", rng.uniform(10.0, 30.0, n)),
            "road_class": ("sample", np.array(["A", "B"] * (n // 2))),
        },
        coords={"station": [7.5]},
    )
    ds["mean_speed"][0] = np.nan
    df = daf_summary(ds, speed_bands=(0, 50, 80, math.inf), margins=False)
    assert df.attrs["skipped_keys"] == ["bridge", "traffic", "event_type"]
    assert list(df.columns[:4]) == ["station", "response", "road_class", "speed_band"]
    assert set(df.response) == {"displacement"}
    # speeds from mean_speed [m/s] x 3.6; lower band edge included; NaN speed -> "unknown"
    f = daf_frame(ds, speed_bands=(0, 50, 80, math.inf))
    kmh = 3.6 * ds.mean_speed.values
    expect = np.where(
        np.isnan(kmh), "unknown", np.where(kmh < 50, "0-50", np.where(kmh < 80, "50-80", ">=80"))
    )
    np.testing.assert_array_equal(f.speed_band.to_numpy(str), expect)
    assert df.n.sum() == n
    assert speed_band_labels([0, 30, 50, math.inf]) == ["0-30", "30-50", ">=50"]
    assert (
        daf_frame(ds.assign(speed_kmh=("sample", np.full(n, 50.0))), (0, 50, 70)).speed_band.eq("50-70").all()
    )


# --------------------------------------------------------------------------- multiple presence

#: 002 Table 2: speed [km/h]: (single disp, single moment, two-vehicle disp, two-vehicle
#: moment, % reduction as printed).
TABLE_2 = {
    20: (1.09, 1.08, 1.03, 1.00, 6),
    30: (1.14, 1.11, 1.08, 1.1, 5.3),
    40: (1.42, 1.25, 1.25, 1.16, 12),
    50: (1.53, 1.48, 1.29, 1.28, 15.6),
    60: (1.15, 1.12, 1.14, 1.12, 0.9),
    70: (1.13, 1.08, 1.06, 1.06, 6.2),
    80: (1.06, 1.02, 1.05, 1.05, 0.95),
    90: (1.15, 1.10, 1.17, 1.15, -1.8),
    100: (1.17, 1.14, 1.19, 1.17, -1.7),
}


def table_2_samples():
    """Two single and two side-by-side events per speed whose mean DAFs are 002's values
    (±0.01 about them), plus one following event at 50 km/h."""
    rows = []
    for v, (sd, sm, td, tm, _) in TABLE_2.items():
        for e in (-0.01, 0.01):
            rows.append((v, "single", sd + e, sm + e))
            rows.append((v, "side_by_side", td - e, tm - e))
    rows.append((50, "following", 1.40, 1.35))
    speed, kind, dd, dm = map(np.array, zip(*rows))
    return xr.Dataset(
        {
            "daf_displacement": (("sample", "station"), dd[:, None]),
            "daf_bending_moment": (("sample", "station"), dm[:, None]),
            "speed_kmh": ("sample", speed.astype(float)),
            "event_type": ("sample", kind),
            "n_vehicles": ("sample", np.where(kind == "single", 1, 2)),
        },
        coords={"station": [20.0]},
    )


def test_multiple_presence_reproduces_table_2():
    df = multiple_presence(table_2_samples())
    side = df[(df.comparison == "side_by_side") & (df.speed_band != "all")]
    assert list(side.speed_band) == [str(v) for v in TABLE_2]
    for (_, r), (v, (sd, sm, td, tm, printed)) in zip(side.iterrows(), TABLE_2.items()):
        assert (r.n_single, r.n_multi) == (2, 2)
        assert r.single_daf_displacement == pytest.approx(sd, abs=1e-12)
        assert r.multi_daf_bending_moment == pytest.approx(tm, abs=1e-12)
        assert r.reduction_displacement_pct == pytest.approx(100 * (sd - td) / sd, rel=1e-9)
        assert r.reduction_bending_moment_pct == pytest.approx(100 * (sm - tm) / sm, rel=1e-9)
        # 002 printed (rounded) the displacement reduction
        assert abs(r.reduction_displacement_pct - printed) < 0.6, v
    at50 = side[side.speed_band == "50"].iloc[0]
    assert round(at50.reduction_displacement_pct, 1) == 15.7  # (1.53 - 1.29) / 1.53
    assert round(at50.reduction_bending_moment_pct, 1) == 13.5
    # "multiple" pools every non-single event: at 50 km/h the following event joins in
    multi50 = df[(df.comparison == "multiple") & (df.speed_band == "50")].iloc[0]
    assert multi50.n_multi == 3
    assert multi50.multi_daf_displacement == pytest.approx((2 * 1.29 + 1.40) / 3)
    fol = df[df.comparison == "following"]
    assert list(fol.speed_band) == ["50", "all"]  # only where both kinds exist, plus the total
    total = df[(df.comparison == "side_by_side") & (df.speed_band == "all")].iloc[0]
    assert total.n_single == 18
    assert total.single_daf_displacement == pytest.approx(np.mean([t[0] for t in TABLE_2.values()]))
    assert list(df.comparison.drop_duplicates()) == ["multiple", "following", "side_by_side"]


def test_multiple_presence_without_event_type_uses_n_vehicles():
    ds = table_2_samples().drop_vars("event_type")
    df = multiple_presence(ds, speed_bands=(0, 55, 200), totals=False)
    assert list(df.comparison.unique()) == ["multiple"]
    assert list(df.speed_band) == ["0-55", "55-200"]
    assert df.n_single.tolist() == [8, 10] and df.n_multi.tolist() == [9, 10]
    with pytest.raises(ValueError, match="event_type nor n_vehicles"):
        multiple_presence(ds.drop_vars("n_vehicles"))


# --------------------------------------------------------------------------- codes


def test_code_comparison_structure(samples):
    freqs = {"ss20": 5.0, "cont3x40": 2.5}
    df = code_comparison(samples, freqs, n_axles=3)
    assert list(df.columns) == [
        "bridge",
        "station",
        "response",
        "fundamental_frequency_hz",
        "n",
        "code",
        "formula",
        "source",
        "inputs",
        "code_daf",
        "simulated_daf",
        "simulated_ci_low",
        "simulated_ci_high",
        "ratio",
        "n_heavy",
        "heavy_mean_daf",
        "heavy_ratio",
    ]
    # every station (10 m on ss20, 20 and 60 m on cont3x40) and response, every provision for each
    assert len(df) == 3 * 2 * len(CODE_PROVISIONS)
    assert set(df[df.bridge == "cont3x40"].station) == {20.0, 60.0}
    assert governing_stations(samples)[("cont3x40", "displacement")] == 20.0
    governing = code_comparison(samples, freqs, stations="governing")
    assert len(governing) == 2 * 2 * len(CODE_PROVISIONS) and set(
        governing[governing.bridge == "cont3x40"].station
    ) == {20.0}
    r = df[(df.bridge == "ss20") & (df.response == "displacement") & (df.code == "JTG D60-2015")].iloc[0]
    assert r.code_daf == pytest.approx(jtg_d60_daf(5.0))
    assert r.simulated_daf == pytest.approx(np.quantile(_values(samples, "ss20", 10.0), 0.95), rel=1e-12)
    np.testing.assert_allclose(df.ratio, df.simulated_daf / df.code_daf, rtol=1e-12)
    assert (df.simulated_ci_low <= df.simulated_daf).all()
    assert (df.formula.str.len() > 10).all() and (df.source.str.len() > 10).all()
    x60 = _values(samples, "cont3x40", 60.0, "daf_bending_moment")
    s60 = _values(samples, "cont3x40", 60.0, "peak_static_bending_moment")
    r60 = df[(df.station == 60.0) & (df.response == "bending_moment") & (df.code == "AASHTO LRFD")].iloc[0]
    assert r60.heavy_mean_daf == pytest.approx(np.mean(x60[s60 >= np.quantile(s60, 0.9)]), rel=1e-12)
    assert r60.heavy_ratio == pytest.approx(r60.heavy_mean_daf / 1.33, rel=1e-12)
    one = code_comparison(samples, freqs, stations={"cont3x40": 60.0}, provisions=["AASHTO LRFD"])
    assert len(one) == 2 and set(one.station) == {60.0}
    with pytest.raises(ValueError, match="cont3x40"):
        code_comparison(samples, {"ss20": 5.0})


def test_code_comparison_single_bridge_study(samples):
    one = samples.drop_vars("bridge").isel(station=[0])
    df = code_comparison(one, {"my bridge": 4.0})
    assert "bridge" not in df and len(df) == 2 * len(CODE_PROVISIONS)


# --------------------------------------------------------------------------- running statistics


def test_running_statistics_match_direct_computation():
    rng = np.random.default_rng(5)
    x = rng.normal(1.12, 0.04, 60)
    x[7] = np.nan
    rs = running_statistics(x)
    clean = x[np.isfinite(x)]
    assert len(rs) == clean.size and rs.n.tolist() == list(range(1, clean.size + 1))
    assert np.isnan(rs["std"].iloc[0]) and np.isnan(rs.ci_low.iloc[0])
    for k in (2, 3, 10, 59):
        y = clean[:k]
        r = rs.iloc[k - 1]
        assert r["mean"] == pytest.approx(np.mean(y), rel=1e-13)
        assert r["std"] == pytest.approx(np.std(y, ddof=1), rel=1e-9)
        lo, hi = stats.t.interval(0.95, k - 1, loc=np.mean(y), scale=stats.sem(y))
        assert (r.ci_low, r.ci_high) == pytest.approx((lo, hi), rel=1e-9)
        assert r.relative_half_width == pytest.approx((hi - lo) / 2 / np.mean(y), rel=1e-9)
    shuffled = running_statistics(x, shuffle_seed=2)
    assert shuffled["mean"].iloc[-1] == pytest.approx(rs["mean"].iloc[-1], rel=1e-12)
    assert not np.allclose(shuffled["mean"].iloc[:10], rs["mean"].iloc[:10])
    assert running_statistics([]).empty


# --------------------------------------------------------------------------- writing


def test_format_number():
    assert format_number(1.23456) == "1.235"
    assert format_number(15.6862745) == "15.69"
    assert format_number(-0.974721) == "-0.9747"
    assert format_number(12345.6) == "12350"
    assert format_number(20.0) == "20"
    assert format_number(2.5e7) == "2.500e+07"
    assert format_number(1.5e-5) == "1.500e-05"
    assert format_number(np.int64(303)) == "303"
    assert format_number(float("nan")) == "" and format_number(None) == ""
    assert format_number("A") == "A" and format_number(0.0) == "0"


def test_write_table_csv_and_markdown(tmp_path):
    df = pd.DataFrame(
        {
            "bridge": ["ss20", "a|b"],
            "station": [10.0, 20.0],
            "n": [12, 3],
            "mean": [1.23456789, float("nan")],
            "reduction_pct": [15.6862745, -0.974721],
        }
    )
    df.attrs["notes"] = ["DAF [-]; station [m]."]
    csv, md = write_table(df, tmp_path / "tables" / "demo")
    assert (csv.name, md.name) == ("demo.csv", "demo.md")
    back = pd.read_csv(csv)
    assert list(back.columns) == list(df.columns)
    assert back["mean"].iloc[0] == 1.23457 and np.isnan(back["mean"].iloc[1])  # 6 significant digits
    assert back["n"].tolist() == [12, 3] and back["bridge"].tolist() == ["ss20", "a|b"]
    lines = md.read_text().splitlines()
    assert lines[0].startswith("| bridge") and lines[0].endswith("reduction_pct |")
    assert set(lines[1]) <= set("|-: ") and lines[1].count("|") == 6
    assert lines[1].split("|")[1].strip().startswith(":") and lines[1].split("|")[3].strip().endswith(":")
    assert "1.235" in lines[2] and "15.69" in lines[2] and "a\\|b" in lines[3] and "-0.9747" in lines[3]
    assert lines[-1] == "- DAF [-]; station [m]."
    assert all(len(line) == len(lines[0]) for line in lines[:4])  # columns padded to a common width
    assert not [p for p in csv.parent.iterdir() if p.name.startswith(".")]  # no temporary file left
    # a suffix given is dropped; a rewrite replaces the files
    csv2, md2 = write_table(df.iloc[:1], tmp_path / "tables" / "demo.csv", title="Demo")
    assert csv2 == csv and md2.read_text().startswith("# Demo\n\n| bridge")
    assert len(pd.read_csv(csv)) == 1
    assert markdown_table(df).count("\n") == 4


def test_written_summary_round_trips(samples, summary, tmp_path):
    csv, md = write_table(summary, tmp_path / "daf_summary")
    back = pd.read_csv(csv, dtype={"speed_band": str})
    assert len(back) == len(summary)
    np.testing.assert_allclose(back["mean"], summary["mean"], rtol=1e-5)
    assert "characteristic = empirical 0.95 quantile" in md.read_text()


# --------------------------------------------------------------------------- tiny studies


@pytest.mark.parametrize("n", [1, 2])
def test_every_table_of_a_one_or_two_sample_study(n, tmp_path):
    """A study of 1 or 2 samples (one bridge, one station) gives every table, without
    intervals, and the files read back with a plain pandas.read_csv."""
    ds = synthetic_samples(n=40, seed=3)
    ds = ds.isel(sample=np.flatnonzero(ds.bridge.values == "ss20")[:n], station=[0])
    assert ds.sizes["sample"] == n
    x = ds.daf_displacement.values[:, 0]
    summary = daf_summary(ds)
    top = headline_table(summary)
    assert len(top) == 2 and (top.n == n).all()
    r = top[top.response == "displacement"].iloc[0]
    assert r["mean"] == pytest.approx(np.mean(x), rel=1e-12) and r.n_heavy == 1
    assert (
        top[["mean_ci_low", "mean_ci_high", "characteristic_ci_low", "characteristic_ci_high"]]
        .isna()
        .all()
        .all()
    )
    mp = multiple_presence(ds)
    cc = code_comparison(ds, {"ss20": 5.0})
    assert len(cc) == 2 * len(CODE_PROVISIONS) and cc.simulated_ci_low.isna().all()
    assert (cc.n_heavy == 1).all()
    for name, df, md_df in (
        ("daf_summary", summary, headline_markdown(summary)),
        ("multiple_presence", mp, None),
        ("code_comparison", cc, None),
    ):
        csv, md = write_table(df, tmp_path / name, markdown=md_df, metadata={"samples": "samples.nc", "n": n})
        back = pd.read_csv(csv)
        assert list(back.columns) == list(df.columns) and len(back) == len(df)
        text = md.read_text()
        assert text.startswith("| ") and text.endswith(f"Provenance:\n\n- samples: samples.nc\n- n: {n}\n")
    assert "(no interval: n < 20)" in (tmp_path / "daf_summary.md").read_text()
    if mp.empty:
        assert "No group has both" in (tmp_path / "multiple_presence.md").read_text()
