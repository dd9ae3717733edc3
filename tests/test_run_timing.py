"""The study timing table (bridgevbi.study.run_timing) from Snakemake benchmark files.

Reference: benchmark files written here with known wall times and modification times, so
the expected wall time, job selection and ratio follow by hand (exact, up to float
formatting).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from bridgevbi.study.run_timing import last_run, read_benchmark, study_timing, study_timing_markdown

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def _bench(path, wall: float, end: float, cpu: float = 1.0, rss: str = "100.5"):
    path.write_text(HEADER + f"{wall}\t0:00:01\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n")
    os.utime(path, (end, end))
    return path


def test_last_run_keeps_the_chain_of_jobs_and_drops_an_earlier_run(tmp_path):
    t = 1.7e9
    files = {
        "old traffic": _bench(tmp_path / "a.tsv", 2.0, t - 3600.0),  # an hour earlier
        "traffic": _bench(tmp_path / "b.tsv", 2.0, t + 2.0),  # 0-2 s
        "design": _bench(tmp_path / "c.tsv", 3.0, t + 5.5),  # 2.5-5.5 s (0.5 s gap)
        "solve": _bench(tmp_path / "d.tsv", 10.0, t + 16.0, cpu=18.0),  # 6-16 s
        "tables": _bench(tmp_path / "e.tsv", 1.0, t + 17.0, rss="-"),  # 16-17 s
        "missing": tmp_path / "never_ran.tsv",
    }
    table, summary = study_timing(files, kernel_time_s=8.0, cores=2, samples_computed=10)
    assert list(table.index) == ["traffic", "design", "solve", "tables"]
    assert summary["study_wall_s"] == pytest.approx(17.0, abs=1e-6)
    assert summary["ratio"] == pytest.approx(17.0 / (8.0 / 2), rel=1e-9)
    assert summary["solve_ratio"] == pytest.approx(10.0 / 4.0, rel=1e-9)
    assert summary["job_cpu_s"] == pytest.approx(1.0 + 1.0 + 18.0 + 1.0)
    assert table.loc["design", "start_s"] == pytest.approx(2.5, abs=1e-6)
    assert np.isnan(table.loc["tables", "max_rss_mb"])
    md = study_timing_markdown(table, summary)
    assert "| **study wall / (kernel time / cores)** | **4.25** | 1 |" in md
    assert "old traffic" not in md


def test_a_gap_longer_than_the_limit_ends_the_run(tmp_path):
    t = 1.7e9
    files = {
        "a": _bench(tmp_path / "a.tsv", 1.0, t + 1.0),
        "b": _bench(tmp_path / "b.tsv", 1.0, t + 100.0),  # 98 s after a ended
    }
    table, _ = study_timing(files, kernel_time_s=1.0, cores=1)
    assert list(table.index) == ["b"]
    jobs = table.assign(start=[0.0], end=[1.0])
    assert list(last_run(jobs.iloc[:0]).index) == []


def test_no_benchmark_file_is_an_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no benchmark file"):
        study_timing({"solve": tmp_path / "x.tsv"}, 1.0, 2)


def test_read_benchmark_reads_snakemake_columns(tmp_path):
    b = read_benchmark(_bench(tmp_path / "x.tsv", 3.25, 1.7e9, cpu=2.5))
    assert (b["wall_s"], b["cpu_s"], b["max_rss_mb"], b["end"]) == (3.25, 2.5, 100.5, 1.7e9)


def test_a_run_without_the_solve_gives_no_ratio(tmp_path):
    """A rerun of the tables alone: samples.nc's kernel time belongs to an earlier run, so
    the table gives no ratio rather than the tables' wall over that kernel time."""
    t = 1.7e9
    files = {
        "solve": _bench(tmp_path / "s.tsv", 10.0, t - 3600.0),
        "tables": _bench(tmp_path / "t.tsv", 2.0, t),
    }
    table, summary = study_timing(files, kernel_time_s=8.0, cores=2)
    assert list(table.index) == ["tables"]
    assert np.isnan(summary["ratio"]) and np.isnan(summary["kernel_time_s"])
    assert "No ratio: the solve stage did not run" in study_timing_markdown(table, summary)
