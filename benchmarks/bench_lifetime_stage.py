"""Throughput of the lifetime study's static stage (issue 12 §1): a year of two-lane truck
traffic on a 40 m simply supported bridge, through `bridgevbi.study.lifetime.lifetime_static_stage`
as the workflow runs it (the sampler draws each day, events are cut, moment and
displacement are swept at three stations, fatigue draws and rainflow damage per day), on
1 and on 2 worker processes.

Run:  python benchmarks/bench_lifetime_stage.py [days] [workers ...]     (default 365, 1 2)

Traffic: M2-M7 in equal shares between empty and legal weight, one lane each way, gamma
clear gaps of mean 850 m (about 2 000 trucks a day in each lane), 60-90 km/h; grid step
0.02 s.  Prints measured figures only: wall time per worker count, trucks per second and
the peak memory of the parent process.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import platform
import resource
import sys
import tempfile
import time
from pathlib import Path

import xarray as xr

from bridgevbi.study.lifetime import lifetime_static_stage
from bridgevbi.study.pipeline import modal_stage

BRIDGE = {
    "name": "span40",
    "spans": [40.0],
    "flexural_rigidity": 8.0e10,
    "mass_per_length": 2.0e4,
    "modes": 8,
    "stations": [10.0, 20.0, 30.0],
}
SAMPLER = {
    "classes": {f"M{k}": 1 for k in range(2, 8)},
    "lanes": [{"lane": 0, "direction": 1}, {"lane": 1, "direction": -1}],
    "spacing": {"distribution": "gamma", "shape": 1.5, "mean": 850.0},
    "speed": {"distribution": "uniform", "min": 16.67, "max": 25.0},
}


def config(days: int) -> dict:
    return {
        "seed": 2026,
        "bridges": [BRIDGE],
        "traffic": [{"name": "trucks", "sampler": SAMPLER}],
        "road_classes": ["B"],
        "lead_in_length": 50.0,
        "lifetime": {"duration_days": float(days), "block_days": 1.0, "time_step": 0.02},
        "fatigue": {"section_modulus": 0.1},
    }


def main() -> None:
    days = int(sys.argv[1]) if len(sys.argv) > 1 else 365
    workers = [int(w) for w in sys.argv[2:]] or [1, 2]
    print(
        f"# bridgevbi lifetime static stage, {time.strftime('%Y-%m-%d')}, {platform.machine()}, "
        f"{os.cpu_count()} cores, Python {platform.python_version()}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        modal = modal_stage(BRIDGE, out / "modal.nc")
        # compile and cache the kernels on a short record first
        lifetime_static_stage(config(10), "span40", modal, out / "w.nc", out / "w.parquet", out / "w.csv")
        for n in workers:
            t = time.perf_counter()
            path = lifetime_static_stage(
                config(days),
                "span40",
                modal,
                out / f"s{n}.nc",
                out / f"e{n}.parquet",
                out / f"e{n}.csv",
                n_workers=n,
            )
            wall = time.perf_counter() - t
            ds = xr.load_dataset(path)
            trucks = int(ds["n_vehicles"].sum())
            print(
                f"{days} days, {trucks} trucks ({trucks / days:.0f} a day), 3 stations x 2 responses, "
                f"fatigue: {wall:.1f} s wall on {n} worker(s), {trucks / wall:.0f} trucks/s"
            )
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory of the parent process {peak:.0f} MB (the workers hold one day each)")


if __name__ == "__main__":
    main()
