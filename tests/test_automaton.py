"""Tests of the cellular-automaton traffic (bridgevbi.traffic.automaton).

Known results of the Nagel–Schreckenberg model (single lane, ring of L cells, density ρ):

* p = 0 (deterministic): in the steady state the flow is exactly J = min(v_max ρ, 1 − ρ)
  for any start (Nagel & Herrmann 1993; Schadschneider 1999) — checked at every step after
  the warm-up, to 1e-12, from random starts, away from ρ_c = 1/(v_max + 1) where the
  transient is long;
* v_max = 1: J = [1 − √(1 − 4(1 − p)ρ(1 − ρ))]/2 (Schadschneider & Schreckenberg 1993),
  exact for L → ∞;
* v_max = 5, p = 0.5: maximum flow ≈ 0.318 near ρ ≈ 0.085 (Schadschneider 1999, large
  systems).

The statistical tolerances are set from the scatter of repeated runs with other seeds
(stated at each test); the seeds are fixed, so the tests are deterministic.
"""

from __future__ import annotations

import numpy as np
import pytest

from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.automaton import (
    RingState,
    automaton_config,
    class_counts,
    fundamental_diagram,
    random_ring,
    run_ring,
    simulate_automaton,
)

EXACT = 1e-12


# ---------------------------------------------------------------------------------------
# Fundamental diagram
# ---------------------------------------------------------------------------------------


def test_maximum_flow_vmax5_p05():
    # L = 10 000 cells, 5000 measured steps: over 5 seeds the flow near the maximum scatters
    # by 0.002 and the maximum lies in 0.3185–0.3212; ±0.01 around the literature 0.318 is
    # five such standard deviations and still tells 0.32 from, e.g., 0.30 or 0.34.
    rho = np.array([0.06, 0.07, 0.08, 0.085, 0.09, 0.1, 0.12, 0.15])
    flow = fundamental_diagram(5, 0.5, rho, length_cells=10_000, steps=5000, warmup=2000, seed=11)
    k = int(np.argmax(flow))
    assert flow[k] == pytest.approx(0.318, abs=0.01)
    assert 0.075 <= rho[k] <= 0.10
    # it is a maximum: clearly lower in free flow and in the jammed branch
    assert flow[0] < flow[k] - 0.03 and flow[-1] < flow[k] - 0.005


@pytest.mark.parametrize("rho", [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9])
def test_deterministic_flow_is_exact_at_every_step(rho):
    L, vmax = 1000, 5
    n = round(rho * L)
    rng = np.random.default_rng(3)
    state = random_ring(L, 1, [np.ones(n, int)], [np.full(n, vmax)], rng)
    warm = run_ring(state, 2000, 0.0, 0.0, rng, record=False)
    run = run_ring(warm.state, 500, 0.0, 0.0, rng, record=True)
    per_step = run.speed[1:].sum(axis=1) / L  # flow of each step [veh/cell/step]
    exact = min(vmax * n, L - n) / L
    assert np.max(np.abs(per_step - exact)) <= EXACT
    assert run.speed_sum / (L * run.steps) == pytest.approx(exact, abs=EXACT)


def test_fundamental_diagram_deterministic_branches():
    rho = np.array([0.05, 0.1, 0.25, 0.5, 0.8])
    flow = fundamental_diagram(5, 0.0, rho, length_cells=1000, steps=500, warmup=2000, seed=5)
    np.testing.assert_allclose(flow, np.minimum(5 * rho, 1 - rho), rtol=0, atol=EXACT)


@pytest.mark.parametrize("p", [0.25, 0.75])
def test_vmax1_closed_form(p):
    # L = 5000, 4000 steps: over 5 seeds the deviation from the L → ∞ formula is at most
    # 3.5e-4 with a scatter of 2e-4; 1e-3 is five standard deviations.
    rho = np.array([0.1, 0.3, 0.5, 0.7])
    flow = fundamental_diagram(1, p, rho, length_cells=5000, steps=4000, warmup=500, seed=21)
    exact = 0.5 * (1 - np.sqrt(1 - 4 * (1 - p) * rho * (1 - rho)))
    np.testing.assert_allclose(flow, exact, rtol=0, atol=1e-3)


# ---------------------------------------------------------------------------------------
# Exclusion, lane changes, conservation
# ---------------------------------------------------------------------------------------


def _occupancy_counts(cell, lane, cells, n_cells, n_lanes):
    """(T, lanes, cells) count of vehicles covering each cell, from per-vehicle front cells."""
    T, V = cell.shape
    count = np.zeros((T, n_lanes, n_cells), dtype=np.int64)
    tt = np.repeat(np.arange(T)[:, None], V, axis=1)
    for k in range(int(cells.max())):
        has = np.broadcast_to(cells > k, (T, V))
        c = (cell - k) % n_cells
        np.add.at(count, (tt[has], lane[has], c[has]), 1)
    return count


@pytest.mark.parametrize("lanes", [2, 3])
def test_no_two_vehicles_ever_share_a_cell(lanes):
    # long vehicles of 1, 2 and 3 cells, dense traffic with many lane changes; each step is
    # checked after its lane-change sub-step (positions of t_{k-1}, lanes of t_k) and after
    # its move (positions and lanes of t_k)
    rng = np.random.default_rng(7)
    n_cells = 400
    cells = [rng.choice([1, 2, 3], size=45) for _ in range(lanes)]
    vmax = [np.where(c == 1, 5, np.where(c == 2, 4, 3)) for c in cells]
    state = random_ring(n_cells, lanes, cells, vmax, rng)
    run = run_ring(state, 3000, 0.3, 0.8, rng, record=True)
    assert run.collisions == 0
    assert run.lane_changes.sum() > 500  # the sub-step was exercised
    cell = run.unwrapped % n_cells
    after_move = _occupancy_counts(cell, run.lane, state.cells, n_cells, lanes)
    after_change = _occupancy_counts(cell[:-1], run.lane[1:], state.cells, n_cells, lanes)
    assert after_move.max() == 1
    assert after_change.max() == 1
    # exactly the vehicles' footprints are covered at every time
    assert (after_move.sum(axis=(1, 2)) == state.cells.sum()).all()


def test_lane_changes_mirror_identical():
    # the rule set is the same towards both sides: the mirror image (lane l -> 1 - l) of a
    # start, run with the same random numbers, gives the mirror image of the run
    rng = np.random.default_rng(1)
    cells = [rng.choice([1, 2], size=60), rng.choice([1, 2], size=35)]
    vmax = [np.where(c == 1, 5, 3) for c in cells]
    state = random_ring(500, 2, cells, vmax, rng)
    mirror = state.copy()
    mirror.lane = 1 - mirror.lane
    a = run_ring(state, 2000, 0.25, 0.7, np.random.default_rng(99))
    b = run_ring(mirror, 2000, 0.25, 0.7, np.random.default_rng(99))
    assert a.lane_changes.sum() > 200
    np.testing.assert_array_equal(a.unwrapped, b.unwrapped)
    np.testing.assert_array_equal(a.speed, b.speed)
    np.testing.assert_array_equal(a.lane, 1 - b.lane)
    np.testing.assert_array_equal(a.lane_changes, b.lane_changes[::-1, ::-1])


def test_lane_use_and_changes_symmetric_in_the_long_run():
    # three lanes: entering the middle lane from either side, and leaving it to either side,
    # happen equally often; Poisson counts n1, n2 agree within 4 sqrt(n1 + n2)
    res = simulate_automaton(
        {
            "lanes": 3,
            "road_length": 1500,
            "density": 25,
            "steps": 20_000,
            "warmup_steps": 500,
            "directions": [1],
            "seed": 4,
        }
    )
    lc = res.lane_changes[1]
    for n1, n2 in ((lc[0, 1], lc[2, 1]), (lc[1, 0], lc[1, 2])):
        assert n1 > 1000 and abs(n1 - n2) <= 4 * np.sqrt(n1 + n2)
    assert lc[0, 2] == 0 and lc[2, 0] == 0  # one lane at a time
    # two lanes, all vehicles starting in lane 0: after the warm-up half of the vehicles
    # are in each lane on average (the occupancy of a lane scatters by a few vehicles, so
    # its time average over 5000 steps is within 0.05 of one half)
    rng = np.random.default_rng(8)
    state = random_ring(600, 2, [np.ones(80, int), np.ones(0, int)], [np.full(80, 5), []], rng)
    assert (state.lane == 0).all()
    warm = run_ring(state, 1000, 0.25, 1.0, rng, record=False)
    run = run_ring(warm.state, 5000, 0.25, 1.0, rng)
    assert np.mean(run.lane == 0) == pytest.approx(0.5, abs=0.05)


def test_rickert_conditions_one_step():
    # deterministic (p = 0, p_change = 1) single steps on a ring of 50 cells, vmax 5
    def step(cells, lanes, speeds):
        st = RingState(cells, lanes, speeds, [1] * len(cells), [5] * len(cells), 50, 2)
        return run_ring(st, 1, 0.0, 1.0, np.random.default_rng(0)).lane[1]

    # vehicle 0 at cell 10, v = 2, blocked by vehicle 1 at cell 12 (gap 1 < v + 1): the other
    # lane is empty -> it changes (vehicle 1, unblocked, stays)
    assert list(step([10, 12], [0, 0], [2, 0])) == [1, 0]
    # other lane's gap ahead 3 = v + 1 is not larger than l_o = v + 1 -> stays
    assert list(step([10, 12, 14], [0, 0, 1], [2, 0, 0])) == [0, 0, 1]
    # gap ahead 4 > 3 -> changes
    assert step([10, 12, 15], [0, 0, 1], [2, 0, 0])[0] == 1
    # safety: a vehicle 5 empty cells behind in the other lane (gap_back = v_max = 5 is not
    # larger than l_o,back = v_max) -> stays; 6 empty cells -> changes
    assert step([10, 12, 4], [0, 0, 1], [2, 0, 0])[0] == 0
    assert step([10, 12, 3], [0, 0, 1], [2, 0, 0])[0] == 1
    # incentive: gap ahead 3 = v + 1 is enough in its own lane -> stays
    assert step([10, 14], [0, 0], [2, 0])[0] == 0
    # a vehicle beside it (same cell in the other lane) blocks the change
    assert step([10, 12, 10], [0, 0, 1], [2, 0, 0])[0] == 0


def test_conservation_output_and_units():
    cfg = {"road_length": 600, "density": 30, "steps": 300, "warmup_steps": 100, "seed": 2}
    res = simulate_automaton(cfg)
    df = res.trajectories
    assert list(df.columns) == [
        "time_s",
        "vehicle_id",
        "direction",
        "lane",
        "position_m",
        "cell",
        "speed_mps",
        "class",
    ]
    assert res.collisions == 0
    L, dx = df.attrs["road_length"], df.attrs["cell_length"]
    assert L == 80 * 7.5  # 600 m = 80 cells
    per_lane = round(30 * L / 1000)
    for direction in (1, -1):
        part = df[df.direction == direction]
        # the same vehicles, one row each at every recorded time (t = 0 … 300 s)
        counts = part.groupby("time_s").vehicle_id.nunique()
        assert (counts == 2 * per_lane).all() and len(counts) == 301
        # class mix by largest remainder: 20/30/50 % of 36 vehicles -> 7/11/18
        mix = part[part.time_s == 0]["class"].value_counts()
        assert mix.to_dict() == dict(
            zip(["heavy_truck", "light_truck", "car"], class_counts([0.2, 0.3, 0.5], 2 * per_lane))
        )
    assert df.vehicle_id.nunique() == 4 * per_lane  # ids unique over directions
    for _, g in df.groupby("vehicle_id"):
        step = np.diff(g.position_m.to_numpy())
        # unwrapped front: monotone, whole cells, speed = displacement of the step / Δt
        assert (step >= 0).all()
        np.testing.assert_allclose(step / dx, np.round(step / dx), atol=1e-9)
        np.testing.assert_allclose(g.speed_mps.to_numpy()[1:], step / 1.0, atol=1e-9)
        np.testing.assert_array_equal(g.cell.to_numpy(), (np.round(g.position_m / dx) - 1) % 80)
    vmax = {"car": 4, "light_truck": 4, "heavy_truck": 3}
    assert (df.speed_mps <= df["class"].map(vmax).astype(float) * dx).all()


def test_reproducible_and_independent_directions():
    cfg = {"road_length": 500, "density": 25, "steps": 200, "seed": 17}
    a = simulate_automaton(cfg).trajectories
    b = simulate_automaton(cfg).trajectories
    assert a.equals(b)
    c = simulate_automaton({**cfg, "seed": 18}).trajectories
    assert not a.equals(c)
    # direction +1 uses child 0 of the seed whether or not -1 is simulated
    one = simulate_automaton({**cfg, "directions": [1]}).trajectories
    cols = ["time_s", "lane", "position_m", "speed_mps"]
    np.testing.assert_array_equal(one[cols].to_numpy(), a[a.direction == 1][cols].to_numpy())
    other = simulate_automaton({**cfg, "directions": [-1]}).trajectories
    np.testing.assert_array_equal(other[cols].to_numpy(), a[a.direction == -1][cols].to_numpy())


# ---------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------


def test_defaults_from_schema():
    cfg = automaton_config({})
    assert cfg["cell_length"] == 7.5 and cfg["lanes"] == 2 and cfg["directions"] == [1, -1]
    assert cfg["time_step"] == 1.0 and cfg["seed"] == 0
    assert {k: c["cells"] for k, c in cfg["classes"].items()} == {
        "heavy_truck": 2,
        "light_truck": 1,
        "car": 1,
    }
    assert [c["share"] for c in cfg["classes"].values()] == [0.2, 0.3, 0.5]


@pytest.mark.parametrize(
    "config, key, words",
    [
        ({"lanes": 0}, "automaton.lanes", "minimum"),
        ({"lanes": 2.5}, "automaton.lanes", "integer"),
        ({"braking_probability": 1.5}, "automaton.braking_probability", "maximum"),
        ({"density": 31, "vehicles_per_lane": 3}, "automaton.vehicles_per_lane", "either"),
        ({"classes": {"car": {"share": 1.0, "length": 4.5}}}, "automaton.classes.car", "vmax"),
        (
            {"classes": {"car": {"share": 1.0, "length": 4.5, "vmax": 0}}},
            "automaton.classes.car.vmax",
            "minimum",
        ),
        ({"classes": {"car": {"share": 0.0, "length": 4.5, "vmax": 3}}}, "automaton.classes", "share"),
        ({"directions": [1, 1]}, "automaton.directions", "unique"),
        ({"road_length": 5}, "automaton.road_length", "two cells"),
        ({"cell_lenght": 7.5}, "automaton.cell_lenght", "allowed keys"),
    ],
)
def test_bad_config_names_the_key(config, key, words):
    with pytest.raises(ScenarioError) as err:
        automaton_config(config)
    assert err.value.key == key
    assert words in str(err.value)


def test_too_dense_names_density():
    with pytest.raises(ScenarioError) as err:
        simulate_automaton({"density": 130, "road_length": 300, "steps": 1})
    assert err.value.key == "automaton.density"
