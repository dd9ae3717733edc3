"""The lifetime pieces (bridgevbi.extremes.lifetime, bridgevbi.study.lifetime) against
independent references: a block's static maxima against a direct superposition of every
vehicle written here, the turning-point reduction against rainflow on the raw history, the
Hansen–Hurwitz fatigue estimator's exactness when the draw probabilities are proportional
to the damage, the GEV fit's location-scale equivariance (which the paired dynamic ratio
rests on), the fatigue damage of a solved sample against the one of simulate()'s own
histories, and bad lifetime keys naming the key."""

import numpy as np
import pytest
import rainflow

from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.errors import ScenarioError
from bridgevbi.extremes import lifetime as lt
from bridgevbi.extremes.evt import fit_gev, fit_gpd
from bridgevbi.extremes.fatigue import SNCurve, damage_along, miner_damage, rainflow_cycles, turning_points
from bridgevbi.extremes.static import InfluenceTables
from bridgevbi.traffic.events import cut_events
from bridgevbi.traffic.sampler import sample_traffic

SAMPLER = {
    "duration": 1800.0,
    "lanes": [{"lane": 0, "direction": 1}, {"lane": 1, "direction": -1}],
    "classes": {"M2": 1, "M4": 1, "M6": 1},
    "spacing": {"distribution": "gamma", "shape": 1.5, "mean": 250.0},
    "speed": {"distribution": "uniform", "min": 15.0, "max": 25.0},
}
STATIONS = [10.0, 30.0]  # sagging in span 1, hogging over the pier


def direct_history(bridge, table, response, t):
    """Σ_v Σ_a W_a IL(x_a(t)) from the traffic table's own columns."""
    out = np.zeros((t.size, len(STATIONS)))
    length = bridge.length
    for _, v in table.iterrows():
        offsets = np.concatenate([[0.0], np.cumsum(v["axle_spacings_m"])])
        for load, d in zip(np.asarray(v["axle_loads_kN"]) * 1e3, offsets):
            s = v["speed_mps"] * (t - v["entry_time_s"]) - d
            on = (s >= 0) & (s <= length)
            x = np.where(v["direction"] > 0, s, length - s)[on]
            out[on] += load * bridge.influence_line(response, int(v["lane"]), STATIONS, x)
    return out


@pytest.fixture(scope="module")
def block():
    bridge = beam_modal_model([30.0, 30.0], 6e10, 1.6e4, n_modes=6, stations=STATIONS).with_lanes(2)
    table = sample_traffic(SAMPLER, seed=5)
    tables = {r: InfluenceTables.from_bridge(bridge, r, STATIONS, 2) for r in lt.RESPONSES}
    curve = SNCurve(71.0)
    res = lt.static_block(
        table,
        bridge.length,
        tables,
        0.01,
        lead_in_length=30.0,
        critical_per_block=2,
        top=5,
        fatigue_draws=4,
        rng=np.random.default_rng(1),
        curve=curve,
        stress_per_moment=np.array([1 / (0.02 * 1e6)] * 2),
    )
    return bridge, table, tables, res


@pytest.mark.parametrize("response", lt.RESPONSES)
def test_block_maxima_and_top_peaks_against_a_direct_superposition(block, response):
    """The block maximum is the direct history's largest |R| on the same grid (1e-9 of it),
    with its sign; the kept top peaks are decreasing with the maximum first; the event of
    the maximum is among the critical ones; the record's two lanes and both senses (pier
    hogging) are present."""
    bridge, table, _tables, res = block
    i = list(lt.RESPONSES).index(response)
    _, summary = cut_events(table, bridge.length, lead_in_length=30.0, method="presence")
    t0 = np.floor(summary["start_time_s"].min() / 0.01) * 0.01
    end = (summary["start_time_s"] + summary["duration_s"]).max()
    t = t0 + 0.01 * np.arange(int(np.ceil((end - t0) / 0.01)) + 2)
    want = direct_history(bridge, table, response, t)
    k = np.argmax(np.abs(want), axis=0)
    expected = want[k, np.arange(len(STATIONS))]
    np.testing.assert_allclose(res.maxima[i], expected, rtol=1e-9)
    np.testing.assert_allclose(res.top_peaks[i, 0], np.abs(expected), rtol=1e-9)
    assert np.all(np.diff(res.top_peaks[i], axis=0) <= 0)
    assert set(res.maxima_event[i]) <= set(res.critical)
    if response == "bending_moment":
        assert res.maxima[i, 0] > 0 > res.maxima[i, 1]  # sagging in the span, hogging at the pier
    assert set(table["lane"]) == {0, 1} and res.n_events > 20


def test_the_blocks_fatigue_damage_and_draws(block):
    """The block's static damage is the rainflow damage of the direct history; the drawn
    events are kept with their vehicles, with the probability of each draw."""
    bridge, table, _tables, res = block
    _, summary = cut_events(table, bridge.length, lead_in_length=30.0, method="presence")
    t0 = np.floor(summary["start_time_s"].min() / 0.01) * 0.01
    end = (summary["start_time_s"] + summary["duration_s"]).max()
    t = t0 + 0.01 * np.arange(int(np.ceil((end - t0) / 0.01)) + 2)
    moment = direct_history(bridge, table, "bending_moment", t)
    want = [miner_damage(moment[:, j], SNCurve(71.0), 1 / (0.02 * 1e6)) for j in range(2)]
    np.testing.assert_allclose(res.static_damage, want, rtol=1e-9)
    assert np.all(res.static_damage > 0)
    assert res.fatigue_events.size == 4 and np.all(res.fatigue_probability > 0)
    assert set(res.fatigue_events) | set(res.critical) == set(res.summary["event_id"])
    assert set(res.vehicles["event_id"]) == set(res.summary["event_id"])


def test_turning_points_keep_the_rainflow_count():
    """Rainflow of the peaks and valleys equals rainflow of the raw history (plateaus,
    repeated values and ends included)."""
    rng = np.random.default_rng(3)
    x = np.repeat(np.cumsum(rng.normal(size=4000)), rng.integers(1, 4, 4000))
    x[100:300] = 0.0
    raw = sorted(rainflow.count_cycles(x))
    got = rainflow_cycles(x)
    np.testing.assert_allclose(sorted(zip(*got)), raw)
    assert turning_points(x).size < x.size / 2
    # one rise is a half cycle (ASTM E1049 §5.4.4; the package alone needs a third point)
    np.testing.assert_allclose(np.ravel(rainflow_cycles([0.0, 2.0, 2.0])), [2.0, 0.5])
    np.testing.assert_allclose(np.ravel(rainflow_cycles([0.0, 2.0])), [2.0, 0.5])
    curve = SNCurve(36.0)
    h = np.stack([x, 2 * x], axis=1)
    np.testing.assert_allclose(
        damage_along(h, curve, [3.0, 1.5]), [miner_damage(x, curve, 3.0), miner_damage(2 * x, curve, 1.5)]
    )


def test_hansen_hurwitz_is_exact_when_the_draws_follow_the_damage():
    """With p_i = D_stat,i / Σ D_stat every draw gives D_stat,i/p_i = Σ D_stat, so the
    static total is estimated exactly; the ratio estimator then tends to Σ D_dyn / Σ D_stat
    (within its interval, which holds the population value)."""
    rng = np.random.default_rng(7)
    d_stat = rng.lognormal(0.0, 1.5, 5000)
    d_dyn = d_stat * rng.uniform(1.0, 1.6, d_stat.size)
    p = d_stat / d_stat.sum()
    draws = rng.choice(d_stat.size, 400, p=p)
    np.testing.assert_allclose(d_stat[draws] / p[draws], d_stat.sum(), rtol=1e-12)
    groups = np.repeat(np.arange(100), 4)
    est, lo, hi = lt.hansen_hurwitz_ratio(
        d_dyn[draws], d_stat[draws], p[draws], groups, 0.95, 400, np.random.default_rng(0)
    )
    truth = d_dyn.sum() / d_stat.sum()
    assert lo <= truth <= hi and abs(est - truth) < 0.02 * truth


def test_the_fatigue_proxy_follows_the_cubed_peaks():
    peaks = np.array([[1.0, -2.0], [2.0, -1.0], [0.0, 0.0]])
    p = lt.fatigue_proxy(peaks)
    np.testing.assert_allclose(p, np.array([1 / 8 + 1, 1 + 1 / 8, 0.0]) / 2.25)


def test_complete_above():
    top = np.array([[[5.0], [3.0]], [[4.0], [3.5]], [[9.0], [np.nan]]])
    assert lt.complete_above(top)[0] == 3.5


def test_gev_and_gpd_fits_are_location_scale_equivariant():
    """Fitting c x + b gives (c μ + b, c σ, ξ) and log L − n log c (the fits standardise
    the data internally); so a dynamic record equal to c times the static one has the
    dynamic ratio c at every return period, with a zero-width paired interval."""
    x = np.random.default_rng(11).gumbel(100.0, 8.0, 200)
    a, b = fit_gev(x), fit_gev(3e4 * x + 5e5)
    np.testing.assert_allclose(
        [b.location, b.scale, b.shape], [3e4 * a.location + 5e5, 3e4 * a.scale, a.shape], rtol=1e-5, atol=1e-5
    )
    np.testing.assert_allclose(b.log_likelihood, a.log_likelihood - x.size * np.log(3e4), rtol=1e-8)
    g1, g2 = fit_gpd(x, 105.0, 2.0), fit_gpd(1e3 * x, 105e3, 2.0)
    np.testing.assert_allclose([g2.scale, g2.shape], [1e3 * g1.scale, g1.shape], rtol=1e-5, atol=1e-6)
    es = lt.ExtremeSettings(blocks_per_year=250.0, bootstrap_samples=30)
    lo, hi = lt.ratio_interval(x, 1.07 * x, es, np.random.default_rng(0))
    np.testing.assert_allclose(lo, 1.07, rtol=1e-4)
    np.testing.assert_allclose(hi, 1.07, rtol=1e-4)


def test_a_solved_samples_fatigue_damage_is_that_of_simulates_histories(tmp_path):
    """run_samples with a fatigue request: each sample's damage equals Miner's rule on the
    bending-moment histories of simulate()'s own Dataset (dynamic and static)."""
    from bridgevbi import simulate
    from bridgevbi.study.runner import run_samples

    sc = {
        "bridge": {"spans": [20.0], "flexural_rigidity": 2e10, "mass_per_length": 1.2e4, "modes": 4},
        "vehicles": [{"model": "M5", "speed": 20.0, "position": -20.0}],
        "road": {"roughness": "B", "approach_length": 20.0},
        "solver": {"time_step": 0.005},
        "output": {"stations": [10.0]},
    }
    curve = {"detail_category": 36.0, "gamma_mf": 1.0, "gamma_ff": 1.0}
    scale = [1 / (0.01 * 1e6)]
    out = run_samples(
        [sc], tmp_path / "chunks", fatigue={"curve": curve, "stress_per_moment": [scale]}, seed=4
    )
    from bridgevbi.study.seeds import sample_seeds

    ds = simulate(sc, rng=np.random.default_rng(sample_seeds(4, 1)[0]))
    sn = SNCurve(36.0)
    want_dyn = miner_damage(ds["bending_moment"].values[:, 0], sn, scale[0])
    want_sta = miner_damage(ds["static_bending_moment"].values[:, 0], sn, scale[0])
    np.testing.assert_allclose(out["fatigue_damage"].values[0, 0], want_dyn, rtol=1e-12)
    np.testing.assert_allclose(out["static_fatigue_damage"].values[0, 0], want_sta, rtol=1e-12)
    assert want_sta > 0 and want_dyn > 0


def lifetime_config(**changes):
    cfg = {
        "seed": 3,
        "bridges": [{"name": "b", "spans": [20.0], "flexural_rigidity": 2e10, "mass_per_length": 1.2e4}],
        "traffic": [{"name": "t", "sampler": dict(SAMPLER)}],
        "road_classes": ["A", "B"],
        "lead_in_length": 30.0,
        "lifetime": {"duration_days": 2.0, "block_days": 0.1},
        "fatigue": {"section_modulus": 0.05},
    }
    cfg.update(changes)
    return cfg


@pytest.mark.parametrize(
    "changes, key",
    [
        ({"lifetime": {"duration_days": 0.5, "block_days": 0.1}}, "lifetime.duration_days"),
        ({"lifetime": {"traffic": "nope"}}, "lifetime.traffic"),
        ({"lifetime": {"road_classes": ["C"]}}, "lifetime.road_classes"),
        ({"lifetime": {"duration_days": 2.0, "block_days": 3.0}}, "lifetime.block_days"),
        (
            {"lifetime": {"duration_days": 2.0, "block_days": 0.1, "return_periods_years": [100, 0.0002]}},
            "lifetime.return_periods_years[1]",
        ),
        (
            {"lifetime": {"duration_days": 2.0, "block_days": 0.1, "fatigue_events_per_block": 0}},
            "lifetime.fatigue_events_per_block",
        ),
        ({"fatigue": {"section_modulus": {"other": 0.05}}}, "fatigue.section_modulus"),
        ({"fatigue": {"section_modulus": {"b": [0.05, 0.06]}}}, "fatigue.section_modulus.b"),
        (
            {
                "bridges": [
                    {
                        "name": "b",
                        "spans": [20.0],
                        "flexural_rigidity": 2e10,
                        "mass_per_length": 1.2e4,
                        "torsional_rigidity": 1e9,
                        "polar_mass_moment": 1e4,
                    }
                ]
            },
            "bridges[b]",
        ),
    ],
)
def test_bad_lifetime_keys_name_the_key(changes, key):
    from bridgevbi.study.config import check_lifetime

    with pytest.raises(ScenarioError) as err:
        check_lifetime(lifetime_config(**changes))
    assert err.value.key == key


def test_a_wim_record_is_blocked_by_its_days(tmp_path):
    """A WIM lifetime.traffic entry: the blocks are the record's whole block_days from its
    first vehicle (the rest left out), each block the vehicles entering in it, its maxima
    those of static_block on exactly those rows; a record of fewer than 10 blocks is
    refused naming lifetime.block_days."""
    import xarray as xr

    from bridgevbi.study.lifetime import lifetime_static_stage
    from bridgevbi.study.pipeline import modal_stage
    from bridgevbi.traffic.table import write_table

    bridge = {"name": "b", "spans": [20.0], "flexural_rigidity": 2e10, "mass_per_length": 1.2e4, "modes": 4}
    modal = modal_stage(bridge, tmp_path / "b.nc")
    record = sample_traffic({**SAMPLER, "duration": 3700.0}, seed=9)  # stands for a measured day's hour
    record["entry_time_s"] += 500.0  # measured records need not start at 0
    path = write_table(record, tmp_path / "site.parquet")
    cfg = lifetime_config(
        bridges=[bridge],
        traffic=[{"name": "site", "wim": "site.csv"}],
        lifetime={"traffic": "site", "duration_days": 1.0, "block_days": 360.0 / 86400.0, "time_step": 0.02},
    )
    out = lifetime_static_stage(
        cfg, "b", modal, tmp_path / "s.nc", tmp_path / "e.parquet", tmp_path / "e.csv", traffic_path=path
    )
    ds = xr.load_dataset(out)
    assert ds.sizes["block"] == 10  # 3700 s of record: ten whole blocks of 360 s
    beam = beam_modal_model([20.0], 2e10, 1.2e4, n_modes=4, stations=[10.0]).with_lanes(2)
    tables = {r: InfluenceTables.from_bridge(beam, r, [10.0], 2) for r in lt.RESPONSES}
    t = record["entry_time_s"].to_numpy()
    start = t.min()
    for b in (0, 7):
        rows = record[(t >= start + 360.0 * b) & (t < start + 360.0 * (b + 1))].reset_index(drop=True)
        want = lt.static_block(rows, 20.0, tables, 0.02, lead_in_length=30.0, critical_per_block=3, top=10)
        np.testing.assert_allclose(ds["block_maximum"].values[b], want.maxima, rtol=1e-9)
        assert ds["n_vehicles"].values[b] == len(rows)
    short = {**cfg, "lifetime": {**cfg["lifetime"], "block_days": 600.0 / 86400.0}}
    with pytest.raises(ScenarioError) as err:
        lifetime_static_stage(
            short,
            "b",
            modal,
            tmp_path / "x.nc",
            tmp_path / "x.parquet",
            tmp_path / "x.csv",
            traffic_path=path,
        )
    assert err.value.key == "lifetime.block_days" and "6 whole blocks" in err.value.message


def test_hansen_hurwitz_covers_the_record_ratio_with_a_proxy_and_a_cut_off():
    """The study's regime: draw probabilities per block from the cubed peak (not the
    damage), an S–N cut-off that gives light events no static damage but some dynamic
    damage, two draws per block.  Over 40 records the 95 % block-bootstrap interval holds
    the record's true Σ D_dyn / Σ D_stat in at least 34 (binomial 5 % point for 0.95 is 35)."""
    curve = SNCurve(71.0)
    hits = 0
    for rep in range(40):
        rng = np.random.default_rng(100 + rep)
        n_blocks, n_events = 60, 400
        peaks = rng.lognormal(np.log(20.0), 0.35, (n_blocks, n_events))  # stress range [MPa]
        daf = 1.0 + rng.gamma(2.0, 0.04, (n_blocks, n_events))
        d_stat = 1.0 / curve.cycles_to_failure(peaks)
        d_dyn = 1.0 / curve.cycles_to_failure(peaks * daf) + 1.0 / curve.cycles_to_failure(0.3 * peaks * daf)
        truth = d_dyn.sum() / d_stat.sum()
        dyn, sta, prob, groups = [], [], [], []
        for b in range(n_blocks):
            p = lt.fatigue_proxy(peaks[b][:, None])
            drawn = rng.choice(n_events, 2, p=p)
            dyn.extend(d_dyn[b, drawn])
            sta.extend(d_stat[b, drawn])
            prob.extend(p[drawn])
            groups.extend([b, b])
        _, lo, hi = lt.hansen_hurwitz_ratio(
            np.array(dyn), np.array(sta), np.array(prob), np.array(groups), 0.95, 200, rng
        )
        hits += lo <= truth <= hi
    assert hits >= 34, hits


def test_the_package_defaults_of_the_lifetime_keys_are_the_study_schemas():
    """The stages' fallbacks for calls without the workflow equal the schema's defaults."""
    from pathlib import Path

    import yaml

    from bridgevbi.study.config import FATIGUE_DEFAULTS, LIFETIME_DEFAULTS

    schema_file = Path(__file__).resolve().parents[1] / "workflow" / "schemas" / "config.schema.yaml"
    schema = yaml.safe_load(schema_file.read_text(encoding="utf-8"))
    for key, table in (("lifetime", LIFETIME_DEFAULTS), ("fatigue", FATIGUE_DEFAULTS)):
        props = schema["properties"][key]["properties"]
        assert table == {k: props[k]["default"] for k in table}, key
