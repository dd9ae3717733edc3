"""Monte Carlo traffic sampler: distributions, seeding, no overlap, TVDUM Fig. 8 / Table 4.

KS tests use large samples with FIXED seeds, so they are deterministic; the threshold
p > 0.001 would fail by chance with probability 0.1 % for another seed, and the sample sizes
(3000–20000) give the test the power to see a wrong unit or parameterisation (a 5 % shift
in a mean is rejected with p < 1e-6 at these sizes).  The references are built here from
the configured numbers with scipy.stats, not taken from the sampler.
"""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
import scipy.stats as st

from bridgevbi import ScenarioError
from bridgevbi.traffic.sampler import fit_empty_loaded, lightest_weight_kN, sample_traffic
from bridgevbi.vehicles.database import load_vehicle_database, vehicle_from_database

CLASSES = ["M1", "M2", "M3", "M4", "M5", "M6", "M7"]
DB = load_vehicle_database()
LENGTH = {m: sum(DB[m]["parameters"]["axle_spacings"]) for m in DB}
P_MIN = 1e-3
G = 9.81


def lognormal_from_moments(mean, sd):
    s = math.sqrt(math.log(1 + (sd / mean) ** 2))
    return st.lognorm(s=s, scale=mean / math.sqrt(1 + (sd / mean) ** 2))


def truncated_cdf(frozen, lo, hi):
    a, b = frozen.cdf(lo), frozen.cdf(hi)
    return lambda x: (frozen.cdf(np.clip(x, lo, hi)) - a) / (b - a)


def representable_minimum_kN(model):
    """Lightest gross weight accepted by the database builder, by bisection on the
    ``gross_weight`` override (independent of the sampler's closed form)."""
    lo, hi = 1.0, sum(DB[model]["parameters"]["axle_loads"])
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        try:
            vehicle_from_database(model, {"gross_weight": mid})
            hi = mid
        except ScenarioError:
            lo = mid
    return hi / 1e3


def lane_gaps(df):
    """Clear gaps rear axle -> next front axle at the deck entry (equal speeds)."""
    df = df.sort_values("entry_time_s")
    t, v = df.entry_time_s.to_numpy(), df.speed_mps.to_numpy()
    L = np.array([LENGTH[m] for m in df.model])
    return v[:-1] * np.diff(t) - L[:-1]


def test_lightest_weight_matches_the_builder():
    for m in CLASSES:
        assert lightest_weight_kN(DB[m]) == pytest.approx(representable_minimum_kN(m), rel=1e-9)


def test_tvdum_weights_follow_the_truncated_lognormal_per_class():
    df = sample_traffic({"n_vehicles": 21000, "weight": {"model": "tvdum_table2"}}, seed=20240501)
    ref = lognormal_from_moments(166.7, 81.6)
    for m in CLASSES:
        w = df.gross_weight_kN[df.model == m].to_numpy()
        assert w.size > 2500
        lo = 1.2 * representable_minimum_kN(m)
        assert w.min() >= lo and w.max() <= 1000.0
        assert st.kstest(w, truncated_cdf(ref, lo, 1000.0)).pvalue > P_MIN
    # axle loads: the class's fractions times the weight
    for row in df.head(200).itertuples():
        base = np.array(DB[row.model]["parameters"]["axle_loads"])
        np.testing.assert_allclose(row.axle_loads_kN, base / base.sum() * row.gross_weight_kN, rtol=1e-12)
        assert sum(row.axle_loads_kN) == pytest.approx(row.gross_weight_kN, rel=1e-12)
        assert row.axle_spacings_m == DB[row.model]["parameters"]["axle_spacings"]
    # a wrong reading is rejected: log-space mu = 1.667 of W in 10 kN
    w = df.gross_weight_kN[df.model == "M3"].to_numpy()
    wrong = st.lognorm(s=0.816, scale=10 * math.exp(1.667))
    assert st.kstest(w, truncated_cdf(wrong, 1.2 * representable_minimum_kN("M3"), 1000.0)).pvalue < 1e-6


def test_per_class_weight_and_database_weight():
    cfg = {
        "n_vehicles": 6000,
        "classes": {"M1": 1, "M7": 1},
        "weight": {
            "model": "tvdum_table2",
            "per_class": {"M7": {"mu": math.log(400.0), "sigma": 0.15}},
            "max": 700.0,
        },
    }
    df = sample_traffic(cfg, seed=7)
    w7 = df.gross_weight_kN[df.model == "M7"].to_numpy()
    ref7 = st.lognorm(s=0.15, scale=400.0)
    assert st.kstest(w7, truncated_cdf(ref7, 1.2 * representable_minimum_kN("M7"), 700.0)).pvalue > P_MIN
    w1 = df.gross_weight_kN[df.model == "M1"].to_numpy()
    ref1 = lognormal_from_moments(166.7, 81.6)
    assert st.kstest(w1, truncated_cdf(ref1, 1.2 * representable_minimum_kN("M1"), 700.0)).pvalue > P_MIN
    df = sample_traffic({"n_vehicles": 50, "weight": {"model": "database"}}, seed=1)
    for row in df.itertuples():
        assert row.axle_loads_kN == pytest.approx(
            [v / 1e3 for v in DB[row.model]["parameters"]["axle_loads"]], rel=1e-15
        )


# Empty (tare) and legal gross weights [kg] typed in from the sources (not read from the
# database): legal = the gross-mass limits of the Chinese over-limit regulation (MoT Order
# 2016 No. 62, Art. 3); tare = the assumptions recorded in database.yaml.
TARE_LEGAL_KG = {
    "M1": (7000, 18000),
    "M2": (10000, 25000),
    "M3": (12500, 31000),
    "M4": (12000, 27000),
    "M5": (14000, 36000),
    "M6": (15000, 43000),
    "M7": (16500, 49000),
    "car": (1300, 1800),
    "van": (2500, 4870),
}


def empty_loaded_cdf(tare, legal, p=0.3, empty=(2.0, 8.0), loaded=(8.0, 2.0)):
    """CDF of W = tare + (legal - tare) X, X ~ p Beta(empty) + (1 - p) Beta(loaded)."""

    def cdf(w):
        x = (np.asarray(w, float) - tare) / (legal - tare)
        return p * st.beta(*empty).cdf(x) + (1 - p) * st.beta(*loaded).cdf(x)

    return cdf


def test_default_weights_are_per_class_between_tare_and_legal():
    """The default model: every class between its own empty and legal weight, distributed as
    the empty/loaded beta mixture (KS against the mixture built here with scipy); the
    one-distribution TVDUM reading is rejected for the heavy classes, and the near-empty
    six-axle trucks it makes common (issue: M7 at 150 kN, 30 % of its loaded weight) become
    rare."""
    df = sample_traffic({"n_vehicles": 21000}, seed=20240502)
    for m in CLASSES:
        tare, legal = (G * v / 1e3 for v in TARE_LEGAL_KG[m])
        rows = df[df.model == m]
        w = rows.gross_weight_kN.to_numpy()
        assert w.size > 2500
        assert tare <= w.min() and w.max() <= legal
        assert st.kstest(w, empty_loaded_cdf(tare, legal)).pvalue > P_MIN
        np.testing.assert_allclose(rows.loaded_fraction, w / legal, rtol=1e-12)
        if m in ("M5", "M6", "M7"):
            tvdum = truncated_cdf(
                lognormal_from_moments(166.7, 81.6), 1.2 * representable_minimum_kN(m), 1000.0
            )
            assert st.kstest(w, tvdum).pvalue < 1e-6
    m7 = df[df.model == "M7"].loaded_fraction.to_numpy()
    # P(X < (0.35 W_l - W_e) / (W_l - W_e)) of the mixture: 0.3 %; 1 % leaves 8 standard errors
    assert np.mean(m7 < 0.35) < 0.01
    old = sample_traffic({"n_vehicles": 21000, "weight": {"model": "tvdum_table2"}}, seed=20240502)
    assert np.mean(old[old.model == "M7"].loaded_fraction < 0.35) > 0.4  # 53 % under the TVDUM reading


def test_per_class_weights_and_their_fit_to_measured_weights():
    """per_class replaces a class's bounds and mixture; fit_empty_loaded recovers it from
    4000 weights.  Tolerances: the fitted CDF within 0.03 of the true one everywhere (the
    Dvoretzky-Kiefer-Wolfowitz band of an empirical CDF of 4000 samples at 99.9 % is
    sqrt(ln(2/0.001) / 8000) = 0.031, and a maximum-likelihood fit lies closer than the
    empirical CDF), the empty share within 0.04 (5 standard errors of a share of 4000)."""
    spec = {
        "tare": 150.0,
        "legal": 420.0,
        "empty_share": 0.4,
        "empty_beta": [3.0, 9.0],
        "loaded_beta": [10.0, 3.0],
    }
    df = sample_traffic(
        {"n_vehicles": 4000, "classes": {"M6": 1}, "weight": {"per_class": {"M6": spec}}}, seed=31
    )
    w = df.gross_weight_kN.to_numpy()
    true = empty_loaded_cdf(150.0, 420.0, 0.4, (3.0, 9.0), (10.0, 3.0))
    assert st.kstest(w, true).pvalue > P_MIN
    np.testing.assert_allclose(df.loaded_fraction, w / 420.0, rtol=1e-12)
    fit = fit_empty_loaded(df)["M6"]
    assert fit["tare"] <= w.min() and fit["legal"] >= w.max()
    x = np.linspace(150.0, 420.0, 541)
    est = empty_loaded_cdf(
        fit["tare"], fit["legal"], fit["empty_share"], fit["empty_beta"], fit["loaded_beta"]
    )
    assert np.max(np.abs(est(x) - true(x))) < 0.03
    assert abs(fit["empty_share"] - 0.4) < 0.04
    # the fit is a valid per_class entry
    again = sample_traffic(
        {"n_vehicles": 50, "classes": {"M6": 1}, "weight": {"per_class": {"M6": fit}}}, seed=1
    )
    assert again.gross_weight_kN.between(fit["tare"], fit["legal"]).all()


def test_gaps_follow_the_tvdum_distributions():
    busy = sample_traffic({"operation": "busy", "n_vehicles": 5000}, seed=11)
    gaps = lane_gaps(busy)
    assert gaps.min() > 0
    assert st.kstest(gaps, st.gamma(a=12.907, scale=1 / 7.235).cdf).pvalue > P_MIN
    general = sample_traffic({"operation": "general", "n_vehicles": 5000}, seed=12)
    gaps = lane_gaps(general)
    assert st.kstest(gaps, st.lognorm(s=0.111, scale=math.exp(4.827) / 10).cdf).pvalue > P_MIN
    # configured alternatives: gamma by mean, lognormal by mean/sd, fixed
    df = sample_traffic(
        {"n_vehicles": 4000, "spacing": {"distribution": "gamma", "shape": 4.0, "mean": 20.0}}, seed=13
    )
    assert st.kstest(lane_gaps(df), st.gamma(a=4.0, scale=5.0).cdf).pvalue > P_MIN
    df = sample_traffic(
        {"n_vehicles": 4000, "spacing": {"distribution": "lognormal", "mean": 15.0, "sd": 6.0}}, seed=14
    )
    assert st.kstest(lane_gaps(df), lognormal_from_moments(15.0, 6.0).cdf).pvalue > P_MIN
    df = sample_traffic({"n_vehicles": 30, "spacing": {"distribution": "fixed", "value": 7.5}}, seed=15)
    np.testing.assert_allclose(lane_gaps(df), 7.5, rtol=1e-9)


def pair_gap(lead, follow, s):
    """Clear gap [m] when the follower's front axle is at s (m from the deck entry)."""
    t = follow.entry_time_s + s / follow.speed_mps
    return lead.speed_mps * (t - lead.entry_time_s) - LENGTH[lead.model] - s


def test_speeds_follow_the_distribution_and_vehicles_never_overlap():
    zone = [-150.0, 350.0]
    cfg = {
        "n_vehicles": 4000,
        "no_overlap_zone": zone,
        "operation": "busy",
        "speed": {"distribution": "normal", "mean": 20.0, "sd": 3.0, "min": 12.0, "max": 28.0},
    }
    df = sample_traffic(cfg, seed=21)
    v = df.speed_mps.to_numpy()
    ref = st.truncnorm(a=(12 - 20) / 3, b=(28 - 20) / 3, loc=20.0, scale=3.0)
    assert st.kstest(v, ref.cdf).pvalue > P_MIN
    rows = list(df.sort_values("entry_time_s").itertuples())
    # the sampled gap is each pair's smallest gap in the zone (ends of a linear function)
    gmin = np.array(
        [min(pair_gap(a, b, zone[0]), pair_gap(a, b, zone[1])) for a, b in itertools.pairwise(rows)]
    )
    assert gmin.min() > 0
    assert st.kstest(gmin, st.gamma(a=12.907, scale=1 / 7.235).cdf).pvalue > P_MIN
    # brute force: at many instants, every vehicle whose front axle is in the zone is clear
    # of the one ahead of it (no overtaking, no overlap)
    t_e, sp = df.entry_time_s.to_numpy(), df.speed_mps.to_numpy()
    L = np.array([LENGTH[m] for m in df.model])
    order = np.argsort(t_e)
    for t in np.linspace(t_e.min(), t_e.max(), 400):
        s = sp[order] * (t - t_e[order])  # front axle, from the deck entry
        inz = (s >= zone[0]) & (s <= zone[1])
        idx = np.nonzero(inz)[0]
        idx = idx[idx > 0]
        gap = s[idx - 1] - L[order][idx - 1] - s[idx]
        assert np.all(gap >= -1e-9)
    # uniform and lognormal speeds
    df = sample_traffic(
        {"n_vehicles": 3000, "speed": {"distribution": "uniform", "min": 15.0, "max": 25.0}}, seed=22
    )
    assert st.kstest(df.speed_mps, st.uniform(15.0, 10.0).cdf).pvalue > P_MIN
    df = sample_traffic(
        {"n_vehicles": 3000, "speed": {"distribution": "lognormal", "mu": math.log(22.0), "sigma": 0.1}},
        seed=23,
    )
    assert st.kstest(df.speed_mps, truncated_cdf(st.lognorm(s=0.1, scale=22.0), 1.0, 50.0)).pvalue > P_MIN


def test_seeds_reproduce_and_lanes_are_independent():
    cfg = {
        "n_vehicles": 200,
        "lanes": [{"lane": 0}, {"lane": 1, "direction": -1, "operation": "busy"}, {"lane": 2}],
    }
    a, b = sample_traffic(cfg, seed=5), sample_traffic(cfg, seed=5)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    c = sample_traffic(cfg, seed=6)
    assert not np.array_equal(a.gross_weight_kN.to_numpy(), c.gross_weight_kN.to_numpy())
    assert not np.array_equal(a.entry_time_s.to_numpy(), c.entry_time_s.to_numpy())
    assert sample_traffic({**cfg, "seed": 5}).equals(a)  # config seed = argument seed

    def lane(df, k):
        return df[df.lane == k].drop(columns="vehicle_id").reset_index(drop=True)

    alone = sample_traffic(
        {"n_vehicles": 200, "lanes": [{"lane": 1, "direction": -1, "operation": "busy"}]}, seed=5
    )
    pd.testing.assert_frame_equal(lane(a, 1), lane(alone, 1), check_exact=True)
    shuffled = sample_traffic({**cfg, "lanes": cfg["lanes"][::-1]}, seed=5)
    pd.testing.assert_frame_equal(shuffled, a, check_exact=True)
    # a duration gives the same first vehicles as a count
    d = sample_traffic({"duration": 120.0}, seed=5)
    n = sample_traffic({"n_vehicles": 400}, seed=5)
    assert d.entry_time_s.max() < 120.0 <= n.entry_time_s.iloc[len(d)]
    pd.testing.assert_frame_equal(d, n.iloc[: len(d)], check_exact=True)
    assert d.attrs["stream_duration_s"] == 120.0


def test_directions_positions_and_entry_times():
    df = sample_traffic(
        {
            "n_vehicles": 50,
            "bridge_length": 40.0,
            "lanes": [{"lane": 0, "direction": 1}, {"lane": 1, "direction": -1}],
        },
        seed=3,
    )
    fwd, rev = df[df.direction == 1], df[df.direction == -1]
    np.testing.assert_allclose(fwd.position_m, -fwd.speed_mps * fwd.entry_time_s, rtol=1e-15)
    np.testing.assert_allclose(rev.position_m, 40.0 + rev.speed_mps * rev.entry_time_s, rtol=1e-15)
    assert np.all(df.entry_time_s >= 0) and np.all(np.diff(df.entry_time_s) >= 0)
    assert list(df.vehicle_id) == list(range(len(df)))
    assert set(df.lane[df.direction == -1]) == {1}


def test_tvdum_defaults_reproduce_fig8_and_table4():
    """Fig. 8: ~100 vehicles over the 0-3000 m (general) and 0-1500 m (busy) axes, weights on
    the 100-600 kN axis; Table 4: average spacings 5-30 m.  200 samples of 100 vehicles;
    tolerance 2 % on means whose standard error is < 0.2 % (sd of one extent ~45 m)."""
    mean_gap = {"general": math.exp(4.827 + 0.111**2 / 2) / 10, "busy": 12.907 / 7.235}
    mean_len = np.mean([LENGTH[m] for m in CLASSES])
    axis = {"general": (2000.0, 3000.0), "busy": (1000.0, 1500.0)}
    weights = []
    for op in ("general", "busy"):
        extents, f2f = [], []
        for seed in range(200):
            df = sample_traffic(
                {"operation": op, "n_vehicles": 100, "weight": {"model": "tvdum_table2"}}, seed=seed
            )
            x = np.sort(df.position_m.to_numpy())
            extents.append(x[-1] - x[0])
            f2f.append(np.mean(np.diff(x)))
            weights.append(df.gross_weight_kN.to_numpy())
        expected = 99 * (mean_gap[op] + mean_len)
        assert np.mean(extents) == pytest.approx(expected, rel=0.02)
        lo, hi = axis[op]
        assert lo < np.percentile(extents, 1) and np.percentile(extents, 99) <= hi
        assert 5.0 <= np.mean(f2f) <= 30.0
    w = np.concatenate(weights)
    assert 100.0 < np.median(w) < 200.0
    assert np.mean(w > 600.0) < 0.005
    # the sample mean against the truncated lognormal's mean (computed independently)
    ref = lognormal_from_moments(166.7, 81.6)
    means = [ref.expect(lb=1.2 * representable_minimum_kN(m), ub=1000.0, conditional=True) for m in CLASSES]
    assert w.mean() == pytest.approx(np.mean(means), rel=0.02)


def test_class_mixes():
    df = sample_traffic({"n_vehicles": 20000, "classes": "tvdum_survey"}, seed=8)
    p = np.mean(df.model == "M1")
    assert abs(p - 0.3) < 4 * math.sqrt(0.3 * 0.7 / 20000)
    assert set(df.model) == set(CLASSES)
    df = sample_traffic({"n_vehicles": 20000}, seed=9)
    counts = df.model.value_counts().reindex(CLASSES).to_numpy()
    assert st.chisquare(counts).pvalue > P_MIN
    df = sample_traffic({"n_vehicles": 500, "classes": {"M2": 1.0, "M5": 0.0, "DIVINE_air": 1.0}}, seed=10)
    assert set(df.model) == {"M2", "DIVINE_air"}


@pytest.mark.parametrize(
    "cfg, key",
    [
        ({"colour": 1}, "colour"),
        ({"lanes": [{"lane": 0, "speed_limit": 3}]}, "lanes[0].speed_limit"),
        ({"speed": {"distribution": "fixed", "velocity": 3}}, "speed.velocity"),
        ({"lanes": [{"lane": 0}, {"lane": 0}]}, "lanes[1].lane"),
        ({"lanes": [{"lane": 0, "direction": 2}]}, "lanes[0].direction"),
        ({"n_vehicles": 10, "duration": 60.0}, "duration"),
        ({"lanes": [{"lane": 0, "duration": 60.0}], "n_vehicles": 5}, "lanes[0].duration"),
        ({"n_vehicles": 0}, "n_vehicles"),
        ({"classes": {"M9": 1}}, "classes.M9"),
        ({"classes": {"M1": 0}}, "classes"),
        ({"classes": "cars"}, "classes"),
        ({"spacing": {"distribution": "gamma", "shape": 2.0}}, "spacing"),
        ({"spacing": {"distribution": "gamma", "shape": 2.0, "rate": 1.0, "scale": 1.0}}, "spacing"),
        ({"spacing": {"distribution": "gamma", "shape": 2.0, "rate": 1.0, "sigma": 1.0}}, "spacing.sigma"),
        ({"spacing": {"distribution": "lognormal", "mean": 10.0}}, "spacing.sd"),
        ({"spacing": {"distribution": "fixed"}}, "spacing.value"),
        ({"spacing": {"value": 3.0}}, "spacing"),
        (
            {"lanes": [{"lane": 1, "spacing": {"distribution": "fixed", "value": -1}}]},
            "lanes[0].spacing.value",
        ),
        ({"weight": {"model": "tvdum_table2", "mean": 100.0}}, "weight.sd"),
        ({"weight": {"model": "tvdum_table2", "mean": 100.0, "sd": 10.0, "mu": 4.0}}, "weight"),
        ({"weight": {"model": "tvdum_table2", "max": 50.0}}, "weight.max"),
        ({"weight": {"per_class": {"X": {"tare": 1, "legal": 2}}}}, "weight.per_class.X"),
        ({"weight": {"model": "database", "mean": 100.0}}, "weight.mean"),
        ({"weight": {"distribution": "lognormal"}}, "weight.distribution"),
        ({"weight": {"model": "lognormal"}}, "weight.model"),
        ({"weight": {"mean": 100.0, "sd": 10.0}}, "weight.mean"),  # a tvdum_table2 key
        ({"weight": {"model": "tvdum_table2", "empty_share": 0.5}}, "weight.empty_share"),
        ({"weight": {"per_class": {"M2": {"mean": 100.0}}}}, "weight.per_class.M2.mean"),
        ({"weight": {"per_class": {"M2": {"tare": 300.0}}}}, "weight.per_class.M2.legal"),  # tare > legal
        ({"weight": {"empty_share": 1.5}}, "weight.empty_share"),
        ({"weight": {"empty_beta": [2.0]}}, "weight.empty_beta"),
        (
            {"classes": {"M2": 1}, "weight": {"per_class": {"M2": {"tare": 5.0, "legal": 20.0}}}},
            "weight.per_class.M2",
        ),  # below the representable minimum
        ({"speed": {"distribution": "normal", "mean": 20.0}}, "speed.sd"),
        ({"speed": {"distribution": "uniform", "min": 20.0, "max": 10.0}}, "speed.max"),
        ({"speed": {"value": 0.0}}, "speed.value"),
        ({"no_overlap_zone": [10.0, 100.0]}, "no_overlap_zone"),
        ({"seed": -1}, "seed"),
    ],
)
def test_config_errors_name_the_key(cfg, key):
    with pytest.raises(ScenarioError) as exc:
        sample_traffic(cfg)
    assert exc.value.key == key


def test_seed_argument_and_yaml_config(tmp_path):
    with pytest.raises(ScenarioError, match="seed"):
        sample_traffic({}, seed=-3)
    path = tmp_path / "traffic.yaml"
    path.write_text(
        "n_vehicles: 20\noperation: busy\nweight: {model: tvdum_table2, mean: 2.0e2, sd: 5.0e1}\n"
    )
    a = sample_traffic(path, seed=4)
    b = sample_traffic(
        {
            "n_vehicles": 20,
            "operation": "busy",
            "weight": {"model": "tvdum_table2", "mean": 200.0, "sd": 50.0},
        },
        seed=4,
    )
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    with pytest.raises(ScenarioError, match="file not found"):
        sample_traffic(tmp_path / "missing.yaml")
