"""The Snakemake workflow end to end on a tiny study: contents, rerun no-op, workers,
parameter changes, a broken config, lint."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "tiny_study.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

pytestmark = pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")


def run(*args, timeout=300):
    return subprocess.run(SNAKEMAKE + list(args), cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)


def write_config(tmp_path, name, **changes):
    cfg = yaml.safe_load(TINY.read_text())
    cfg.update(changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))  # sorted keys: the workflow must not care
    return path


@pytest.fixture(scope="module")
def tiny_study():
    results = ROOT / "results" / "ci_tiny"
    shutil.rmtree(results, ignore_errors=True)
    proc = run("--cores", "2", "--configfile", str(TINY), "--quiet")
    assert proc.returncode == 0, proc.stderr[-3000:]
    yield results
    shutil.rmtree(results, ignore_errors=True)


def test_samples_contents(tiny_study):
    s = xr.open_dataset(tiny_study / "samples.nc")
    events = pd_read(tiny_study / "events" / "span15" / "light_summary.csv")
    n_events = min(5, len(events))
    assert s.sizes["sample"] == n_events * 2                 # events x road classes
    assert list(s.station.values) == [7.5]                  # midspan by default
    assert set(s.road_class.values) == {"A", "C"}
    assert set(s.bridge.values) == {"span15"}
    # DAFs are ratios of recomputable peaks
    np.testing.assert_allclose(s.daf_displacement.values,
                               s.peak_displacement.values / s.peak_static_displacement.values)
    assert np.all((s.daf_displacement.values > 0.9) & (s.daf_displacement.values < 3.0))
    # class C roughness amplifies more than class A on average (paired: same events)
    a = s.daf_displacement.where(s.road_class == "A", drop=True).values
    c = s.daf_displacement.where(s.road_class == "C", drop=True).values
    assert c.mean() > a.mean()
    assert "study_config" in s.attrs and "bridgevbi_version" in s.attrs or "version" in str(s.attrs)
    h = xr.open_dataset(tiny_study / "histories.nc")
    assert h.sizes["sample"] == 2
    log = (tiny_study / "logs" / "solve.log").read_text()
    assert "samples/s" in log
    timing = (tiny_study / "tables" / "solve_timing.md").read_text()
    assert "throughput" in timing and "samples/s" in timing


def test_tables_and_figures(tiny_study, tmp_path):
    from bridgevbi.traffic.table import read_frame

    summary = read_frame(tiny_study / "tables" / "daf_summary.csv")
    s = xr.open_dataset(tiny_study / "samples.nc")
    # the pooled row of displacement DAFs at the bridge's station equals the samples' mean
    pooled = summary[(summary.response == "displacement") & (summary.road_class == "all")
                     & (summary.speed_band == "all") & (summary.event_type == "all")
                     & (summary.traffic == "all")]
    assert len(pooled) == 1
    assert float(pooled["mean"].iloc[0]) == pytest.approx(float(s.daf_displacement.mean()), rel=1e-5)
    codes = read_frame(tiny_study / "tables" / "code_comparison.csv")
    assert {"AASHTO LRFD", "JTG D60-2015"} <= set(codes["code"])
    assert (tiny_study / "tables" / "multiple_presence.md").read_text().startswith("|")
    for name in ("daf_by_road_class", "daf_vs_speed", "daf_vs_weight", "convergence",
                 "solve_time", "time_history_span15"):
        png = tiny_study / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    report = tmp_path / "report.html"
    proc = run("--cores", "2", "--configfile", str(TINY), "--report", str(report))
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert report.stat().st_size > 10_000


def pd_read(path):
    from bridgevbi.traffic.table import read_frame

    return read_frame(path)


def test_rerun_is_a_no_op(tiny_study):
    proc = run("-n", "--cores", "2", "--configfile", str(TINY))
    assert proc.returncode == 0
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_one_and_two_workers_identical(tiny_study, tmp_path):
    cfg = write_config(tmp_path, "one", study="ci_tiny_one")
    try:
        proc = run("--cores", "1", "--configfile", str(cfg), "--quiet")
        assert proc.returncode == 0, proc.stderr[-3000:]
        a = xr.open_dataset(tiny_study / "samples.nc")
        b = xr.open_dataset(ROOT / "results" / "ci_tiny_one" / "samples.nc")
        for name in ("daf_displacement", "daf_bending_moment", "peak_displacement",
                     "peak_bending_moment", "total_weight"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
    finally:
        shutil.rmtree(ROOT / "results" / "ci_tiny_one", ignore_errors=True)


def test_changing_road_classes_reruns_only_design_and_solve(tiny_study, tmp_path):
    cfg = write_config(tmp_path, "classes", road_classes=["A", "B"])
    proc = run("-n", "--cores", "2", "--configfile", str(cfg), "--quiet", "rules")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "design" in out and "solve" in out
    for rule in ("traffic ", "modal ", "events "):
        assert rule not in out, out


def test_broken_config_names_the_key(tmp_path):
    cfg = write_config(tmp_path, "broken", road_classes=["Z"])
    proc = run("-n", "--cores", "1", "--configfile", str(cfg))
    assert proc.returncode != 0
    assert "road_classes" in proc.stderr + proc.stdout


def test_lint_and_default_dry_run():
    proc = run("--lint")
    assert proc.returncode == 0, proc.stdout[-2000:]
    proc = run("-n", "--cores", "2", "--quiet")
    assert proc.returncode == 0, proc.stderr[-2000:]
