"""Solve-stage throughput: samples per second and the share of time outside simulate().

Run:  python benchmarks/bench_study_runner.py [--samples 200] [--workers 2] [--chunk-size 50]
      (about 30 s on 2 cores)

200 single-truck events (M1-M7 uniform, 15-30 m/s, class-B road) on the 3 x 40 m
continuous girder of the TVDUM case with 20 modes and dt = 0.005 s, solved by
:func:`bridgevbi.study.run_samples` on a LocalCluster of one-thread workers.  Prints
measured figures only; the target (dask and I/O under 10 % of the solve stage) is in the
README of this folder.  The chunk files go to a temporary folder that is removed.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # as in the workers, so that the serial run compares

import numpy as np  # noqa: E402

from bridgevbi.study import run_samples  # noqa: E402
from bridgevbi.study.timing import timing_line  # noqa: E402

BRIDGE = {
    "spans": [40.0, 40.0, 40.0],
    "flexural_rigidity": 1.5e11,
    "mass_per_length": 2.4e4,
    "modes": 20,
    "damping_ratio": 0.02,
}


def events(n: int, seed: int = 1):
    """n one-truck scenarios and their metadata (a stand-in for the traffic sampler)."""
    rng = np.random.default_rng(seed)
    scenarios, metadata = [], []
    for _ in range(n):
        truck = f"M{rng.integers(1, 8)}"
        speed = float(rng.uniform(15.0, 30.0))
        scenarios.append(
            {
                "bridge": BRIDGE,
                "vehicles": [{"model": truck, "speed": speed, "position": -30.0}],
                "road": {"approach_length": 30.0, "roughness": "B"},
                "solver": {"time_step": 0.005},
                "output": {"vehicle_response": False},
            }
        )
        metadata.append({"event_type": "single", "vehicle": truck, "road_class": "B", "speed": speed})
    return scenarios, metadata


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk-size", type=int, default=50)
    ap.add_argument("--serial", action="store_true", help="also run in-process (1 worker) for comparison")
    args = ap.parse_args()

    scenarios, metadata = events(args.samples)
    print(
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"{args.samples} events, 3 x 40 m, 20 modes, dt 0.005 s, one M1-M7 truck, class-B road"
    )
    runs = [("dask", args.workers)] + ([("in-process", 1)] if args.serial else [])
    for label, workers in runs:
        with tempfile.TemporaryDirectory(prefix="bench_study_") as tmp:
            ds = run_samples(
                scenarios,
                tmp,
                chunk_size=args.chunk_size,
                n_workers=workers,
                metadata=metadata,
                seed=2024,
                log=lambda _line: None,
            )
        a = ds.attrs
        per = 1e3 / args.samples
        print(f"\n{label}, {workers} worker(s), chunks of {args.chunk_size}:")
        print(f"  throughput              {a['throughput_samples_per_s']:8.2f} samples/s")
        print(
            f"  solve stage wall time   {a['solve_wall_time_s']:8.2f} s "
            f"({a['worker_slots']} x that = {a['worker_slots'] * a['solve_wall_time_s']:.2f} core-s)"
        )
        print(
            f"  in simulate()           {a['simulate_time_s']:8.2f} s  "
            f"({per * a['simulate_time_s']:.1f} ms/sample)"
        )
        print(
            f"    of which kernel       {a['kernel_time_s']:8.2f} s  ({per * a['kernel_time_s']:.1f} "
            "ms/sample)"
        )
        print(
            f"  outside simulate()      {100 * a['outside_simulate_share']:8.1f} % of the core time "
            f"(dask, I/O, aggregation, idle)"
        )
        print(
            f"  median DAF_w / DAF_M    {float(ds.daf_displacement.median()):.3f} / "
            f"{float(ds.daf_bending_moment.median()):.3f}"
        )
        print("  " + timing_line(a))


if __name__ == "__main__":
    main()
