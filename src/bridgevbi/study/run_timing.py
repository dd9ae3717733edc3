"""The study's own timing table: every job of the last run beside the solver kernel's time.

Snakemake writes a benchmark file for each job (the ``benchmark:`` directive of every rule:
wall time ``s``, ``cpu_time`` and ``max_rss`` of the job's process and its children, the
dask workers included).  :func:`study_timing` reads them, keeps the jobs of the last run
(:func:`last_run`) and sets the study's wall time beside the work the physics needs, the
kernel time of the solves of that run (``kernel_time_s`` of ``samples.nc``, core-seconds):

    ratio = study wall time / (kernel time / cores)

1 would mean that the study costs what its time integration costs on the granted cores;
issue 14's targets are 2 on a rerun and 3 on a fresh clone.  The same ratio is given for
the solve stage alone.  Not measured: Snakemake's own start (reading the Snakefile,
validating the config, building the job graph) before the first job and after the last.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["LAST_RUN_GAP", "last_run", "read_benchmark", "study_timing", "study_timing_markdown"]

#: Jobs belong to the last run when they chain back from its last job with gaps of at most
#: this [s]: Snakemake starts a job as soon as its inputs exist (gaps of a second or less),
#: while jobs of an earlier run ended minutes or more before.
LAST_RUN_GAP = 30.0

_MB = 1024.0**2


def read_benchmark(path) -> dict:
    """One Snakemake benchmark file as ``{wall_s, cpu_s, max_rss_mb, end}`` (end: the
    file's modification time [s since the epoch], written when the job finished)."""
    p = Path(path)
    row = pd.read_csv(p, sep="\t").iloc[-1]

    def value(name: str) -> float:
        v = pd.to_numeric(row.get(name, np.nan), errors="coerce")
        return float(v) if np.isfinite(v) else np.nan

    # max_rss is in MB in Snakemake's benchmark files ("-" when unmeasured: NaN)
    return {
        "wall_s": value("s"),
        "cpu_s": value("cpu_time"),
        "max_rss_mb": value("max_rss"),
        "end": p.stat().st_mtime,
    }


def last_run(jobs: pd.DataFrame, gap: float = LAST_RUN_GAP) -> pd.DataFrame:
    """The jobs of the last run: going back from the job that ended last, every job whose
    interval [start, end] ends at most ``gap`` [s] before the earliest start kept so far."""
    if jobs.empty:
        return jobs
    order = jobs.sort_values("end", ascending=False)
    earliest = order["start"].iloc[0]
    keep = []
    for label, job in order.iterrows():
        if job["end"] >= earliest - gap:
            keep.append(label)
            earliest = min(earliest, job["start"])
    return jobs.loc[sorted(keep, key=lambda k: jobs.at[k, "start"])]


def study_timing(
    benchmarks: Mapping[str, str | Path],
    kernel_time_s: float,
    cores: int,
    solve_job: str = "solve",
    samples_computed: int | None = None,
) -> tuple[pd.DataFrame, dict]:
    """The jobs of the last run and the study's figures.

    Parameters
    ----------
    benchmarks : mapping
        Job label -> its Snakemake benchmark file; missing files are skipped (jobs that
        did not run in any run so far).
    kernel_time_s : float
        Kernel time [core-s] of the samples solved by the solve job (``samples.nc``
        attr); taken only when that job is of the last run, else the ratios are NaN.
    cores : int
        Cores granted to the run (``--cores``).
    solve_job : str
        Label of the solve stage's job.
    samples_computed : int, optional
        Samples solved in the last run (reported).

    Returns
    -------
    jobs : pandas.DataFrame
        Per job of the last run: ``start_s`` (from the run's first job start) [s],
        ``wall_s``, ``cpu_s`` [s], ``max_rss_mb`` [MB], in start order.
    summary : dict
        ``study_wall_s`` (first job start to last job end), ``job_cpu_s`` (sum), ``jobs``,
        ``kernel_time_s``, ``cores``, ``ratio`` (study wall / (kernel / cores)),
        ``solve_wall_s``, ``solve_ratio`` (the solve job alone) and ``samples_computed``.
    """
    rows = {}
    for label, path in benchmarks.items():
        if Path(path).is_file():
            b = read_benchmark(path)
            b["start"] = b["end"] - b["wall_s"]
            rows[label] = b
    jobs = last_run(pd.DataFrame.from_dict(rows, orient="index")) if rows else pd.DataFrame()
    if jobs.empty:
        raise FileNotFoundError("no benchmark file of any job: nothing to time")
    t0 = float(jobs["start"].min())
    wall = float(jobs["end"].max()) - t0
    solved = solve_job in jobs.index
    # samples.nc's kernel time is that of the solve that wrote it: not of this run when
    # the solve did not run in it (a rerun of the tables or figures only)
    kernel = float(kernel_time_s) if solved else np.nan
    per_core = kernel / int(cores) if kernel > 0 else np.nan
    solve_wall = float(jobs.at[solve_job, "wall_s"]) if solved else np.nan
    table = pd.DataFrame(
        {
            "start_s": jobs["start"] - t0,
            "wall_s": jobs["wall_s"],
            "cpu_s": jobs["cpu_s"],
            "max_rss_mb": jobs["max_rss_mb"],
        }
    )
    table.index.name = "job"
    summary = {
        "study_wall_s": wall,
        "job_cpu_s": float(np.nansum(jobs["cpu_s"])),
        "jobs": len(jobs),
        "kernel_time_s": kernel,
        "cores": int(cores),
        "ratio": wall / per_core,
        "solve_wall_s": solve_wall,
        "solve_ratio": solve_wall / per_core,
        "samples_computed": -1 if samples_computed is None else int(samples_computed),
    }
    return table, summary


def study_timing_markdown(table: pd.DataFrame, summary: Mapping) -> str:
    """The table and its summary as Markdown."""
    s = summary
    lines = [
        "| quantity | value | unit |",
        "| :-- | --: | :-- |",
        f"| jobs in the last run | {s['jobs']} | 1 |",
        f"| samples solved in the last run | {s['samples_computed']} | 1 |",
        f"| study wall time (first job start to last job end) | {s['study_wall_s']:.1f} | s |",
        f"| CPU time of all jobs (workers included) | {s['job_cpu_s']:.1f} | s |",
        f"| solver kernel time of the run's solves | {s['kernel_time_s']:.2f} | core-s |",
        f"| cores granted | {s['cores']} | 1 |",
        f"| **study wall / (kernel time / cores)** | **{s['ratio']:.2f}** | 1 |",
        f"| solve stage wall time | {s['solve_wall_s']:.1f} | s |",
        f"| solve stage wall / (kernel time / cores) | {s['solve_ratio']:.2f} | 1 |",
        "",
        "Jobs of the last run, in start order (Snakemake benchmark files).  CPU time and peak "
        "resident memory are sampled over the job's process tree while it runs: the solve's "
        "peak includes its dask workers and scheduler, its CPU time misses what workers used "
        "after the last sample.",
        "",
        "| job | start [s] | wall [s] | CPU [s] | peak RSS [MB] |",
        "| :-- | --: | --: | --: | --: |",
    ]
    for job, row in table.iterrows():
        lines.append(
            f"| {job} | {row['start_s']:.1f} | {row['wall_s']:.2f} | {row['cpu_s']:.2f} "
            f"| {row['max_rss_mb']:.0f} |"
        )
    lines += [
        "",
        "Not included: Snakemake's own start (config check, job graph) before the first job.",
    ]
    if not np.isfinite(s["ratio"]):
        lines.append(
            "No ratio: the solve stage did not run in the last run, or solved no sample "
            "(its chunks were reused)."
        )
    return "\n".join(lines) + "\n"
