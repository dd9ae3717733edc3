"""Whole-study cost: where a study's time goes, next to what its physics costs.

Run:  python benchmarks/bench_study.py [--study default|tvdum|both] [--cores 2]
      (default study about 1 min, TVDUM-size study about 1-2 min on 2 cores)

Runs ``snakemake --cores N --forceall`` on the study into a temporary ``results_dir`` (a
fresh folder: the solve reuses no chunk, every sample is computed) and prints, from the
study's own tables (``tables/study_timing.md``, :mod:`bridgevbi.study.run_timing`; the
solve stage's ``samples.nc`` attributes, :mod:`bridgevbi.study.timing`):

- the study wall time and the ratio study wall / (kernel time / cores), and the same for
  the solve stage;
- the jobs by stage (wall, CPU, peak memory), with the start-up and import cost of a stage
  job measured separately (a fresh interpreter importing the stage's modules);
- inside the solve: kernel, the rest of each sample's solve (set-up, road, responses), the
  summaries, encoding and first imports on the workers, and dask, I/O and idle.

Prints measured figures only; the targets are in the README of this folder.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
STUDIES = {"default": None, "tvdum": ROOT / "config" / "studies" / "tvdum_three_span.yaml"}

#: What a stage job imports before it works (the modules of its workflow script).
STAGE_IMPORTS = {
    "traffic": "bridgevbi.study.pipeline, bridgevbi.traffic.sampler",
    "bridge_events": "bridgevbi.study.pipeline, bridgevbi.bridge.beam",
    "roughness": "bridgevbi.study.pipeline",
    "design": "bridgevbi.study.pipeline",
    "solve": "bridgevbi.study.pipeline",
    "tables": "bridgevbi.study.pipeline, bridgevbi.study.tables",
    "figures": "bridgevbi.study.pipeline, bridgevbi.study.figures",
    "history_figures": "bridgevbi.study.pipeline, bridgevbi.study.figures",
}


def import_cost(modules: str, repeat: int = 3) -> float:
    """CPU seconds of a fresh interpreter that imports ``modules`` (best of ``repeat``)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = os.times()
        subprocess.run([sys.executable, "-c", f"import {modules}"], check=True)
        t1 = os.times()
        best = min(best, (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system))
    return best


def run_study(config: Path | None, cores: int, results: Path) -> tuple[pd.DataFrame, str, dict, float]:
    cmd = [sys.executable, "-m", "snakemake", "--cores", str(cores), "--forceall", "--quiet"]
    if config is not None:
        cmd += ["--configfile", str(config)]
    cmd += ["--config", f"results_dir={results}"]
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    (study,) = [p for p in results.iterdir() if p.is_dir() and (p / "samples.nc").is_file()]
    table = pd.read_csv(study / "tables" / "study_timing.csv", index_col="job")
    md = (study / "tables" / "study_timing.md").read_text()
    with xr.open_dataset(study / "samples.nc") as ds:
        attrs = dict(ds.attrs)
        attrs["n_steps"] = int(ds["n_steps"].sum())
    return table, md, attrs, wall


def report(name: str, config: Path | None, cores: int) -> None:
    with tempfile.TemporaryDirectory(prefix="bench_study_") as tmp:
        table, md, a, command_wall = run_study(config, cores, Path(tmp))
    head = md.split("\n\n")[0]
    print(f"\n## {name} study, {cores} cores ({a['n_samples']} samples, {a['n_steps']} time steps)")
    print(f"snakemake command wall time (its own start and job graph included): {command_wall:.1f} s")
    print(head)
    stage = table.index.str.split(" ").str[0]
    jobs = (
        table.assign(stage=stage)
        .groupby("stage", sort=False)
        .agg(
            jobs=("wall_s", "size"),
            wall_s=("wall_s", "sum"),
            cpu_s=("cpu_s", "sum"),
            peak_mb=("max_rss_mb", "max"),
        )
    )
    jobs["import_cpu_s_per_job"] = [import_cost(STAGE_IMPORTS.get(s, "bridgevbi")) for s in jobs.index]
    jobs["import_cpu_s"] = jobs["import_cpu_s_per_job"] * jobs["jobs"]
    print(
        "\nJobs by stage (wall and CPU summed over the stage's jobs; import: a fresh interpreter "
        "importing the stage's modules, times its jobs):"
    )
    print(jobs.round(2).to_string())
    kernel = float(a["kernel_time_s"])
    simulate = float(a["simulate_time_s"])
    slots = int(a["worker_slots"])
    solve_core = slots * float(a["solve_wall_time_s"])
    parts = {
        "kernel (time integration)": kernel,
        "rest of a sample's solve (set-up, road, static and dynamic responses)": simulate - kernel,
        # worker_summary_time_s is the chunks' time outside the samples' solves
        "summaries, encoding and first imports on the workers": float(a["worker_summary_time_s"]),
        "dask, I/O and idle (the slots' time outside the chunks)": solve_core - float(a["worker_time_s"]),
    }
    print(
        f"\nInside the solve stage ({slots} worker slots x {float(a['solve_wall_time_s']):.1f} s "
        f"= {solve_core:.1f} core-s; {float(a['throughput_samples_per_s']):.2f} samples/s):"
    )
    for label, value in parts.items():
        print(f"  {label:<70} {value:8.2f} core-s  {100 * value / solve_core:5.1f} %")
    print(f"  kernel per time step: {1e6 * kernel / a['n_steps']:.2f} us")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", choices=("default", "tvdum", "both"), default="both")
    ap.add_argument("--cores", type=int, default=2)
    args = ap.parse_args()
    print(
        f"# bridgevbi study benchmark, {time.strftime('%Y-%m-%d')}, {platform.machine()}, "
        f"{os.cpu_count()} cores, Python {platform.python_version()}"
    )
    names = ("default", "tvdum") if args.study == "both" else (args.study,)
    for name in names:
        report(name, STUDIES[name], args.cores)


if __name__ == "__main__":
    main()
