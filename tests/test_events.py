"""Multiple-presence events: cutting, classification on hand-built streams, vehicles on the
deck at once, lead-in positions, statistics, and engine scenarios that run."""

import math

import numpy as np
import pytest

import bridgevbi
from bridgevbi import ScenarioError
from bridgevbi.traffic import sampler
from bridgevbi.traffic.events import cut_events, event_statistics, events_to_scenarios
from bridgevbi.traffic.table import make_table
from bridgevbi.vehicles.database import load_vehicle_database

DB = load_vehicle_database()
L_BRIDGE = 40.0


def stream(vehicles, bridge_length=L_BRIDGE):
    """A traffic table from (lane, direction, model, speed, entry_time) tuples."""
    cols = {
        k: []
        for k in (
            "vehicle_id",
            "lane",
            "direction",
            "model",
            "gross_weight_kN",
            "axle_loads_kN",
            "axle_spacings_m",
            "speed_mps",
            "entry_time_s",
            "position_m",
        )
    }
    for i, (lane, d, model, v, t) in enumerate(vehicles):
        p = DB[model]["parameters"]
        loads = [x / 1e3 for x in p["axle_loads"]]
        for k, val in (
            ("vehicle_id", i),
            ("lane", lane),
            ("direction", d),
            ("model", model),
            ("gross_weight_kN", math.fsum(loads)),
            ("axle_loads_kN", loads),
            ("axle_spacings_m", p["axle_spacings"]),
            ("speed_mps", v),
            ("entry_time_s", t),
            ("position_m", -v * t if d > 0 else bridge_length + v * t),
        ):
            cols[k].append(val)
    return make_table(cols)


# M1 is 3.75 m long; at 20 m/s it is on the 40 m deck for (40 + 3.75)/20 = 2.1875 s
HAND = [
    (0, 1, "M1", 20.0, 0.0),  # 0 single
    (0, 1, "M1", 20.0, 100.0),
    (0, 1, "M2", 20.0, 101.0),  # 1 following (20 m apart)
    (0, 1, "M1", 20.0, 200.0),
    (1, 1, "M2", 20.0, 200.1),  # 2 side by side (2 m apart)
    (0, 1, "M1", 20.0, 300.0),
    (1, 1, "M1", 20.0, 301.0),  # 3 staggered (20 m apart)
    (0, 1, "M3", 20.0, 400.0),
    (1, -1, "M4", 25.0, 400.5),  # 4 opposing
    (0, 1, "M1", 20.0, 500.0),
    (0, 1, "M1", 20.0, 501.0),  # 5 three vehicles: following,
    (1, 1, "M2", 20.0, 500.05),  #   side by side, staggered
    (0, 1, "M1", 10.0, 600.0),
    (1, 1, "M1", 30.0, 600.5),  # 6 overtaking on the deck
    (0, 1, "M1", 20.0, 700.0),
    (0, 1, "M1", 20.0, 702.0),  # 7 chain: 0-1 and 1-2 overlap,
    (0, 1, "M1", 20.0, 704.0),  #   0-2 do not
]
TYPES = [
    "single",
    "following",
    "side_by_side",
    "staggered",
    "opposing",
    "multiple",
    "side_by_side",
    "following",
]


def on_deck_count(rows, t):
    """Vehicles with some axle on the deck at each time t (stream time), from axle positions."""
    v = rows.speed_mps.to_numpy()[:, None]
    s = v * (np.asarray(t)[None, :] - rows.stream_entry_time_s.to_numpy()[:, None])  # front axle from entry
    length = np.array([sum(a) for a in rows.axle_spacings_m])[:, None]
    return ((s > 0) & (s - length < L_BRIDGE)).sum(axis=0)


def test_hand_built_events_are_classified():
    table = stream(HAND)
    vehicles, summary = cut_events(table, L_BRIDGE, lead_in_length=30.0)
    assert list(summary.event_type) == TYPES
    assert list(summary.n_vehicles) == [1, 2, 2, 2, 2, 3, 2, 3]
    assert list(summary.max_on_deck) == [1, 2, 2, 2, 2, 3, 2, 2]
    mixed = summary.iloc[5]
    assert (mixed.n_following, mixed.n_side_by_side, mixed.n_staggered, mixed.n_opposing) == (1, 1, 1, 0)
    assert mixed.governing_relation == "side_by_side"
    assert summary.iloc[7].n_following == 2
    assert summary.iloc[0].governing_relation == "none"
    w = table.gross_weight_kN.to_numpy()
    assert summary.total_weight_kN.iloc[5] == pytest.approx(w[9] + w[10] + w[11], rel=1e-15)
    np.testing.assert_allclose(summary.start_time_s, [0, 100, 200, 300, 400, 500, 600, 700])
    # duration: first entry to the last rear axle leaving
    assert summary.duration_s.iloc[1] == pytest.approx(1.0 + (L_BRIDGE + 5.05) / 20.0)
    # max_on_deck against a brute-force count on a fine time grid
    for eid, rows in vehicles.groupby("event_id"):
        t0 = rows.stream_entry_time_s.min()
        grid = np.linspace(t0 - 1, t0 + 12, 13001)
        assert on_deck_count(rows, grid).max() == summary.max_on_deck.iloc[eid]


def test_positions_are_re_referenced_with_the_lead_in():
    table = stream(HAND)
    vehicles, summary = cut_events(table, L_BRIDGE, lead_in_length=30.0)
    assert sorted(vehicles.vehicle_id) == list(range(len(table)))
    for eid, rows in vehicles.groupby("event_id"):
        first = rows.loc[rows.entry_time_s.idxmin()]
        # the first vehicle is exactly the lead-in before its entry end at t = 0
        expect = -30.0 if first.direction > 0 else L_BRIDGE + 30.0
        assert first.position_m == pytest.approx(expect, abs=1e-9)
        # every vehicle is at least the lead-in away, and position follows entry time
        dist = np.where(rows.direction > 0, -rows.position_m, rows.position_m - L_BRIDGE)
        assert np.all(dist >= 30.0 - 1e-9)
        np.testing.assert_allclose(
            rows.entry_time_s, rows.stream_entry_time_s - summary.time_origin_s.iloc[eid], atol=1e-9
        )
        np.testing.assert_allclose(dist, rows.speed_mps * rows.entry_time_s, atol=1e-9)
    # the opposing event: the -x vehicle enters at x = 40 and comes from larger x
    opp = vehicles[vehicles.event_id == 4]
    rev = opp[opp.direction == -1].iloc[0]
    assert rev.position_m == pytest.approx(L_BRIDGE + 25.0 * (0.5 + 30.0 / 20.0))
    # a slower vehicle entering second is still at least the lead-in away at t = 0
    v, _s = cut_events(stream([(0, 1, "M1", 20.0, 0.0), (1, 1, "M1", 5.0, 0.2)]), L_BRIDGE, 50.0)
    assert v.position_m.max() == pytest.approx(-50.0) and v.position_m.min() < -50.0


def test_events_of_a_sampled_stream_do_not_overlap():
    df = sampler.sample_traffic(
        {
            "duration": 600.0,
            "bridge_length": 60.0,
            "lanes": [
                {"lane": 0},
                {"lane": 1, "direction": -1},
                {"lane": 2, "spacing": {"distribution": "fixed", "value": 200.0}},
            ],
        },
        seed=4,
    )
    vehicles, summary = cut_events(df, 60.0)
    assert len(vehicles) == len(df) and summary.n_vehicles.sum() == len(df)
    start = summary.start_time_s.to_numpy()
    end = start + summary.duration_s.to_numpy()
    assert np.all(start[1:] >= end[:-1])
    assert set(summary.event_type) <= {
        "single",
        "following",
        "side_by_side",
        "staggered",
        "opposing",
        "multiple",
    }
    stats = event_statistics(summary, 600.0)
    assert stats.set_index("event_type").loc["all", "count"] == len(summary)
    assert stats["count"].iloc[:-1].sum() == len(summary)
    np.testing.assert_allclose(stats.per_hour, stats["count"] * 6.0)
    half = event_statistics(summary, 300.0)
    np.testing.assert_allclose(half.per_hour, 2 * stats.per_hour)


def test_statistics_of_the_hand_built_events():
    _, summary = cut_events(stream(HAND), L_BRIDGE)
    stats = event_statistics(summary, 3600.0).set_index("event_type")
    assert stats.loc["side_by_side", "count"] == 2 and stats.loc["following", "count"] == 2
    assert stats.loc["side_by_side", "per_hour"] == 2.0
    assert stats.loc["multiple", "max_on_deck"] == 3
    assert stats.loc["all", "count"] == 8 and stats.loc["all", "fraction"] == 1.0
    assert stats.loc["single", "mean_n_vehicles"] == 1.0


def test_input_errors():
    table = stream(HAND[:3])
    with pytest.raises(ScenarioError) as exc:
        cut_events(table, 0.0)
    assert exc.value.key == "bridge_length"
    with pytest.raises(ScenarioError) as exc:
        cut_events(table, 40.0, lead_in_length=-1.0)
    assert exc.value.key == "lead_in_length"
    vehicles, summary = cut_events(table, 40.0)
    with pytest.raises(ScenarioError, match="already cut"):
        cut_events(vehicles, 40.0)
    with pytest.raises(ScenarioError) as exc:
        event_statistics(summary, 0.0)
    assert exc.value.key == "stream_duration_s"
    with pytest.raises(ScenarioError, match="spans add up"):
        events_to_scenarios(
            vehicles, {"spans": [30.0], "flexural_rigidity": 1e9, "mass_per_length": 1e3}, {}, {}, {}
        )
    with pytest.raises(ScenarioError):
        events_to_scenarios(table, {"spans": [40.0]}, {}, {}, {})


def test_an_event_scenario_runs_through_the_engine():
    """A side-by-side event plus an opposing vehicle on a 20 m span, 4 modes, dt 0.01 s."""
    L = 20.0
    table = stream([(0, 1, "M1", 15.0, 0.0), (1, 1, "M2", 15.0, 0.1), (2, -1, "M1", 20.0, 0.5)], L)
    vehicles, summary = cut_events(table, L, lead_in_length=10.0)
    assert list(summary.event_type) == ["multiple"] and summary.max_on_deck.iloc[0] == 3
    bridge = {
        "spans": [L],
        "flexural_rigidity": 5e9,
        "mass_per_length": 4000.0,
        "modes": 4,
        "damping_ratio": 0.02,
    }
    scenarios = events_to_scenarios(
        vehicles, bridge, {"roughness": "none"}, {"time_step": 0.01}, {"stations": [10.0]}
    )
    assert len(scenarios) == 1
    sc = scenarios[0]
    assert sc["road"]["approach_length"] == 10.0 and sc["name"] == "event_0"
    ds = bridgevbi.simulate(sc)
    assert ds.sizes["vehicle"] == 3
    np.testing.assert_allclose(ds.front_axle_position.values[0], vehicles.position_m.to_numpy(), atol=1e-12)
    assert ds.front_axle_position.values[0, 0] == pytest.approx(-10.0)
    # the deck carried the vehicles: static midspan deflection of the right order
    total = 1e3 * vehicles.gross_weight_kN.sum()
    bound = total * L**3 / (48 * 5e9)  # all the weight at midspan
    assert 0.2 * bound < -float(ds.static_displacement.min()) <= bound
    assert np.isfinite(ds.displacement.values).all()


# ------------------------------------------------------------------ platoons (dense traffic)


def test_platoons_are_runs_of_consecutive_vehicles_in_entry_order():
    """Platoons of 4 from the 17 hand-built vehicles: 4 platoons of the vehicles sorted by
    entry time (ties by row), the remainder of 1 dropped; each platoon placed so that its
    first vehicle starts lead_in before the deck, its pair relations still counted.  (Lane 1
    has traffic only from 200.1 s to 600.5 s: every_lane=False cuts the whole stream; the
    default keeps rows 4-13, i.e. 2 platoons, tested below.)"""
    table = stream(HAND)
    _, windowed = cut_events(table, L_BRIDGE, method="platoon", vehicles_per_event=4)
    assert len(windowed) == 2 and windowed.attrs["vehicles_left_out"] == 9
    vehicles, summary = cut_events(
        table, L_BRIDGE, lead_in_length=30.0, method="platoon", vehicles_per_event=4, every_lane=False
    )
    order = np.lexsort((np.arange(len(table)), table.entry_time_s.to_numpy()))
    assert list(summary.event_id) == [0, 1, 2, 3]
    assert set(summary.event_type) == {"platoon"} and (summary.n_vehicles == 4).all()
    for eid in range(4):
        rows = vehicles[vehicles.event_id == eid]
        assert list(rows.vehicle_id) == list(table.vehicle_id.iloc[order[4 * eid : 4 * eid + 4]])
        # the first to reach its lead-in point starts exactly lead_in before the deck
        lead = np.where(rows.direction > 0, -rows.position_m, rows.position_m - L_BRIDGE)
        assert lead.min() == pytest.approx(30.0, abs=1e-9)
    # relations inside a platoon are kept (rows 1-2 following, rows 5-6 staggered); the
    # side-by-side pair of rows 3-4 is split between platoons 0 and 1 and counted in neither
    assert summary.loc[0, "n_following"] == 1 and summary.loc[1, "n_staggered"] == 1
    # side by side: rows 9 and 11 (platoon 2) and the overtaking rows 12-13 (platoon 3)
    assert list(summary.n_side_by_side) == [0, 0, 1, 1]
    assert len(vehicles) == 16


def test_dense_stream_is_one_presence_event_but_many_platoons():
    """TVDUM busy traffic (mean gap 1.8 m) on a 120 m deck is never empty: presence
    cutting gives one event, platoon cutting gives n_vehicles / 20 samples."""
    table = sampler.sample_traffic({"operation": "busy", "n_vehicles": 200}, seed=3)
    _, presence = cut_events(table, 120.0)
    _, platoons = cut_events(table, 120.0, method="platoon", vehicles_per_event=20)
    assert len(presence) == 1 and len(platoons) == 10
    assert platoons.max_on_deck.min() >= 8  # 120 m / (1.8 m gap + 10.1 m mean length) = 10


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"method": "platoon"}, "vehicles_per_event"),
        ({"method": "platoon", "vehicles_per_event": 0}, "vehicles_per_event"),
        ({"method": "platoon", "vehicles_per_event": 2.5}, "vehicles_per_event"),
        ({"method": "windows"}, "method"),
    ],
)
def test_bad_grouping_names_the_key(kwargs, key):
    with pytest.raises(ScenarioError) as err:
        cut_events(stream(HAND), L_BRIDGE, **kwargs)
    assert err.value.key == key


def test_events_stage_refuses_a_stream_too_short_for_one_platoon(tmp_path):
    """A study stream that gives no platoon at all is an error naming the key, not a
    stream that silently contributes nothing."""
    from bridgevbi.study.pipeline import events_stage, modal_stage
    from bridgevbi.traffic.table import write_table

    table = sampler.sample_traffic({"operation": "busy", "n_vehicles": 13}, seed=1)
    write_table(table, tmp_path / "t.parquet")
    modal_stage(
        {"name": "b", "spans": [15.0], "flexural_rigidity": 8e9, "mass_per_length": 8e3, "modes": 2},
        tmp_path / "m.nc",
    )
    with pytest.raises(ScenarioError, match="needs 100 vehicles") as err:
        events_stage(
            tmp_path / "t.parquet",
            tmp_path / "m.nc",
            tmp_path / "e.parquet",
            tmp_path / "s.csv",
            events={"method": "platoon", "vehicles_per_event": 100},
            stream="dense",
        )
    assert err.value.key == "traffic[dense].events.vehicles_per_event"
    assert not (tmp_path / "e.parquet").exists()


def test_platoons_are_cut_only_while_every_lane_has_traffic():
    """Two lanes of 300 vehicles at 80 and 100 km/h (the default study's general stream):
    the 100 km/h lane runs out after 80 % of the slower lane's time, and the old cutting
    filled the last platoons with the slower lane alone (3 one-lane 80 km/h platoons of 30
    here).  Now no platoon holds one lane, every platoon starts and ends inside the window
    where both lanes have traffic, and the vehicles left out are counted."""
    cfg = {
        "operation": "general",
        "n_vehicles": 300,
        "lanes": [
            {"lane": 0, "direction": 1, "speed": {"distribution": "fixed", "value": 22.22}},
            {"lane": 1, "direction": -1, "speed": {"distribution": "fixed", "value": 27.78}},
        ],
    }
    table = sampler.sample_traffic(cfg, seed=7)
    vehicles, summary = cut_events(table, 120.0, method="platoon", vehicles_per_event=20)
    assert summary.n_lanes.min() == 2 and summary.attrs["n_lanes_stream"] == 2
    # per-lane check from the rows themselves, not from the n_lanes column
    assert all(rows.lane.nunique() == 2 for _, rows in vehicles.groupby("event_id"))
    last = {k: table.entry_time_s[table.lane == k].max() for k in (0, 1)}
    first = {k: table.entry_time_s[table.lane == k].min() for k in (0, 1)}
    assert vehicles.stream_entry_time_s.max() <= min(last.values())
    assert vehicles.stream_entry_time_s.min() >= max(first.values())
    assert summary.attrs["platoon_window_s"] == [max(first.values()), min(last.values())]
    assert summary.attrs["vehicles_left_out"] == len(table) - len(vehicles)
    assert (summary.n_vehicles == 20).all()
    # one lane: the window is the whole stream, nothing changes
    one = sampler.sample_traffic({"operation": "busy", "n_vehicles": 200}, seed=3)
    _v1, s1 = cut_events(one, 120.0, method="platoon", vehicles_per_event=20)
    assert len(s1) == 10 and s1.attrs["vehicles_left_out"] == 0


def test_extra_columns_survive_the_cutting():
    """loaded_fraction (sampler) goes with each vehicle into its event, row for row."""
    table = sampler.sample_traffic(
        {
            "n_vehicles": 60,
            "lanes": [{"lane": 0}, {"lane": 1, "direction": -1}],
            "spacing": {"distribution": "gamma", "shape": 2.0, "mean": 80.0},
        },
        seed=4,
    )
    vehicles, _ = cut_events(table, 40.0)
    ref = table.set_index("vehicle_id").loc[vehicles.vehicle_id, "loaded_fraction"].to_numpy()
    np.testing.assert_array_equal(vehicles.loaded_fraction.to_numpy(), ref)
    assert np.all((ref > 0) & (ref <= 1))
