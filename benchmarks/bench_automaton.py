"""Cellular-automaton speed: one day of two-lane, two-direction traffic over a 1 km road.

Run:  python benchmarks/bench_automaton.py        (about half a minute)

The road is a ring of 133 cells of 7.5 m (997.5 m) per direction, two lanes each, with the
default Zhou & Chen (2014) mix (20 % heavy trucks of 2 cells, 30 % light trucks, 50 %
cars), braking probability 0.25 and symmetric lane changing.  Two densities: 31 veh/km/lane
(the busy traffic of Zhou & Chen, 124 vehicles in all; congested in this model) and 15
veh/km/lane (moderate, 60 vehicles).  One day is 86 400 steps of 1 s after a warm-up of
1000 steps.  Printed: wall time of the compiled kernel alone (states kept as arrays) and of
:func:`simulate_automaton` (kernel plus the trajectory table, 86 401 rows per vehicle),
vehicle updates and cell updates (lattice sites × steps) per second, and the time to smooth
a two-minute window of the busy traffic for the engine.  Best of 3 after a warm-up run
(numba compiled and cached), one core.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")

from bridgevbi.traffic.automaton import (
    automaton_config,
    random_ring,
    run_ring,
    simulate_automaton,
)
from bridgevbi.traffic.smoothing import smooth_lane

DAY = 86_400


def kernel_only(cfg):
    """Seconds for the kernel of both directions (as simulate_automaton, without the table)."""
    cfg = automaton_config(cfg)
    names = list(cfg["classes"])
    n_cells = round(cfg["road_length"] / cfg["cell_length"])
    per_lane = round(cfg["density"] * n_cells * cfg["cell_length"] / 1000)
    cells = np.array([cfg["classes"][k]["cells"] for k in names])
    vmax = np.array([cfg["classes"][k]["vmax"] for k in names])
    shares = np.array([cfg["classes"][k]["share"] for k in names])
    t = 0.0
    for child in np.random.SeedSequence(cfg["seed"]).spawn(2):
        rng = np.random.default_rng(child)
        klass = rng.choice(len(names), size=(cfg["lanes"], per_lane), p=shares / shares.sum())
        state = random_ring(n_cells, cfg["lanes"], cells[klass], vmax[klass], rng)
        state = run_ring(
            state,
            cfg["warmup_steps"],
            cfg["braking_probability"],
            cfg["lane_change_probability"],
            rng,
            record=False,
        ).state
        t0 = time.perf_counter()
        run_ring(
            state, cfg["steps"], cfg["braking_probability"], cfg["lane_change_probability"], rng, record=True
        )
        t += time.perf_counter() - t0
    return t


def main():
    print(f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    simulate_automaton({"steps": 100})  # compile / load cache
    for density in (31.0, 15.0):
        cfg = {
            "road_length": 1000.0,
            "lanes": 2,
            "directions": [1, -1],
            "density": density,
            "steps": DAY,
            "warmup_steps": 1000,
            "seed": 1,
        }
        kernel = min(kernel_only(cfg) for _ in range(3))
        full, res = np.inf, None
        for _ in range(3):
            t0 = time.perf_counter()
            res = simulate_automaton(cfg)
            full = min(full, time.perf_counter() - t0)
        df = res.trajectories
        n_veh = df.vehicle_id.nunique()
        n_cells = round(df.attrs["road_length"] / df.attrs["cell_length"])
        sites = 2 * 2 * n_cells
        flow = np.mean(list(res.flow.values()))
        changes = sum(int(v.sum()) for v in res.lane_changes.values())
        print(
            f"density {density:g} veh/km/lane: {n_veh} vehicles, mean speed "
            f"{df.speed_mps.mean():.1f} m/s, flow {flow:.3f} veh/cell/step, "
            f"{changes} lane changes in the day"
        )
        print(f"  one day (86 400 s): kernel {kernel:.2f} s, with the table ({len(df):,} rows) {full:.2f} s")
        print(
            f"  {n_veh * DAY / kernel / 1e6:.1f} million vehicle updates/s, "
            f"{sites * DAY / kernel / 1e6:.1f} million cell updates/s (kernel); "
            f"{n_veh * DAY / full / 1e6:.1f} and {sites * DAY / full / 1e6:.1f} million/s "
            f"with the table"
        )
    # smoothing for the engine: a two-minute event window of the busy traffic, both directions
    busy = simulate_automaton({"road_length": 1000.0, "density": 31.0, "steps": 400, "seed": 1})
    df = busy.trajectories
    window = df[(df.time_s >= 200) & (df.time_s <= 320)]
    smooth_lane(_direction(window, 1, df.attrs))  # compile / load cache
    t0 = time.perf_counter()
    for d in (1, -1):
        smooth_lane(_direction(window, d, df.attrs))
    print(
        f"smoothing 120 s of the busy traffic (2 x 62 vehicles, dt_out 0.1 s): "
        f"{time.perf_counter() - t0:.2f} s"
    )


def _direction(df, d, attrs):
    part = df[df.direction == d].copy()
    part.attrs = dict(attrs)
    return part


if __name__ == "__main__":
    main()
