"""The Snakemake workflow end to end on a tiny study: contents, rerun no-op, workers,
parameter changes, a broken config, lint."""

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "tiny_study.yaml"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

pytestmark = pytest.mark.skipif(shutil.which("snakemake") is None, reason="snakemake not installed")


# Every run writes under this temporary folder (the workflow's results_dir), never under the
# checkout's results/: a test must not touch a user's studies.
OUT = Path(tempfile.mkdtemp(prefix="bridgevbi-workflow-"))


@pytest.fixture(scope="module", autouse=True)
def _remove_outputs():
    yield
    shutil.rmtree(OUT, ignore_errors=True)


def run(*args, timeout=300):
    args = [*args, "--config", f"results_dir={OUT}"]
    return subprocess.run(SNAKEMAKE + list(args), cwd=ROOT, capture_output=True, text=True, timeout=timeout)


def write_config(tmp_path, name, **changes):
    cfg = yaml.safe_load(TINY.read_text())
    cfg.update(changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))  # sorted keys: the workflow must not care
    return path


@pytest.fixture(scope="module")
def tiny_study():
    results = OUT / "ci_tiny"
    shutil.rmtree(results, ignore_errors=True)
    proc = run("--cores", "2", "--configfile", str(TINY), "--quiet")
    assert proc.returncode == 0, proc.stderr[-3000:]
    yield results
    shutil.rmtree(results, ignore_errors=True)


@pytest.mark.slow
def test_samples_contents(tiny_study):
    s = xr.open_dataset(tiny_study / "samples.nc")
    events = pd_read(tiny_study / "events" / "span15" / "light_summary.csv")
    n_light = min(5, len(events))
    n_events = n_light + 2  # 13 dense vehicles: 2 platoons of 6
    assert s.sizes["sample"] == n_events * 2  # events x road classes
    dense = s.traffic.values == "dense"
    assert set(s.event_type.values[dense]) == {"platoon"} and dense.sum() == 4
    assert (s.n_vehicles.values[dense] == 6).all()
    assert list(s.station.values) == [7.5]  # midspan by default
    assert set(s.road_class.values) == {"A", "C"}
    assert set(s.bridge.values) == {"span15"}
    # DAFs are ratios of recomputable peaks
    np.testing.assert_allclose(
        s.daf_displacement.values, s.peak_displacement.values / s.peak_static_displacement.values
    )
    assert np.all((s.daf_displacement.values > 0.9) & (s.daf_displacement.values < 3.0))
    # class C roughness amplifies more than class A on average (paired: same events)
    a = s.daf_displacement.where(s.road_class == "A", drop=True).values
    c = s.daf_displacement.where(s.road_class == "C", drop=True).values
    assert c.mean() > a.mean()
    assert ("study_config" in s.attrs and "bridgevbi_version" in s.attrs) or "version" in str(s.attrs)
    h = xr.open_dataset(tiny_study / "histories.nc")
    assert h.sizes["sample"] == 2


@pytest.mark.slow
def test_roughness_stage_and_seeds(tiny_study):
    """One realization per event and class on the bridge's road (approaches of 20 m and
    30 m beyond), two independent lanes; every sample names its realization and seed,
    and the two road classes of one event share the realization index."""
    s = xr.load_dataset(tiny_study / "samples.nc")
    r = xr.load_dataset(tiny_study / "roughness" / "span15.nc")
    n_events = s.sizes["sample"] // 2
    assert dict(r.elevation.sizes) == {"road_class": 2, "realization": n_events, "lane": 2, "x": r.sizes["x"]}
    assert r.x.values[0] <= -50.0 and r.x.values[-1] >= 65.0
    assert "roughness_realization" in s.attrs["seed_rule"] or "roughness file" in s.attrs["seed_rule"]
    rank = {"A": 0, "C": 2}
    for i in range(s.sizes["sample"]):
        real = int(s.roughness_realization.values[i])
        cls = str(s.road_class.values[i])
        assert str(s.roughness_seed_spawn_key.values[i]) == f"2,0,{rank[cls]},{real}"
        assert str(r.seed_spawn_key.sel(road_class=cls, realization=real).values) == f"2,0,{rank[cls]},{real}"
    # design order: per stream, each event on class A then on class C (the samples of one
    # event adjacent), realization = event index
    assert list(s.road_class.values[:4]) == ["A", "C", "A", "C"]
    assert s.event_id.values[0] == s.event_id.values[1] != s.event_id.values[2]
    for cls in ("A", "C"):
        sel = s.road_class.values == cls
        assert list(s.roughness_realization.values[sel]) == list(range(n_events))
    seeds = {t: set(s.traffic_seed.values[s.traffic.values == t]) for t in ("light", "dense")}
    assert all(len(v) == 1 for v in seeds.values()) and seeds["light"] != seeds["dense"]
    log = (tiny_study / "logs" / "solve.log").read_text()
    assert "samples/s" in log
    timing = (tiny_study / "tables" / "solve_timing.md").read_text()
    assert "throughput" in timing and "samples/s" in timing
    # the study timing table: one row per job of the run (every rule's benchmark file)
    study = pd.read_csv(tiny_study / "tables" / "study_timing.csv", index_col="job")
    assert {"design", "solve", "tables", "figures"} <= set(study.index)
    assert (study["wall_s"] > 0).all()
    assert "study wall / (kernel time / cores)" in (tiny_study / "tables" / "study_timing.md").read_text()


@pytest.mark.slow
def test_tables_and_figures(tiny_study, tmp_path):
    from bridgevbi.traffic.table import read_frame

    summary = read_frame(tiny_study / "tables" / "daf_summary.csv")
    s = xr.open_dataset(tiny_study / "samples.nc")
    # the pooled row of displacement DAFs at the bridge's station equals the samples' mean
    pooled = summary[
        (summary.response == "displacement")
        & (summary.road_class == "all")
        & (summary.speed_band == "all")
        & (summary.event_type == "all")
        & (summary.traffic == "all")
    ]
    assert len(pooled) == 1
    assert float(pooled["mean"].iloc[0]) == pytest.approx(float(s.daf_displacement.mean()), rel=1e-5)
    codes = read_frame(tiny_study / "tables" / "code_comparison.csv")
    assert {"AASHTO LRFD", "JTG D60-2015"} <= set(codes["code"])
    assert (tiny_study / "tables" / "multiple_presence.md").read_text().startswith("|")
    for name in (
        "daf_by_road_class",
        "daf_vs_speed",
        "daf_vs_weight",
        "convergence",
        "solve_time",
        "time_history_span15",
    ):
        png = tiny_study / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    report = tmp_path / "report.html"
    proc = run("--cores", "2", "--configfile", str(TINY), "--report", str(report))
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert report.stat().st_size > 10_000


def pd_read(path):
    from bridgevbi.traffic.table import read_frame

    return read_frame(path)


@pytest.mark.slow
def test_rerun_is_a_no_op(tiny_study):
    proc = run("-n", "--cores", "2", "--configfile", str(TINY))
    assert proc.returncode == 0
    assert "Nothing to be done" in proc.stdout + proc.stderr


@pytest.mark.slow
def test_one_and_two_workers_identical(tiny_study, tmp_path):
    cfg = write_config(tmp_path, "one", study="ci_tiny_one")
    try:
        proc = run("--cores", "1", "--configfile", str(cfg), "--quiet")
        assert proc.returncode == 0, proc.stderr[-3000:]
        a = xr.open_dataset(tiny_study / "samples.nc")
        b = xr.open_dataset(OUT / "ci_tiny_one" / "samples.nc")
        for name in (
            "daf_displacement",
            "daf_bending_moment",
            "peak_displacement",
            "peak_bending_moment",
            "total_weight",
        ):
            np.testing.assert_array_equal(a[name].values, b[name].values)
    finally:
        shutil.rmtree(OUT / "ci_tiny_one", ignore_errors=True)


@pytest.mark.slow
def test_changing_road_classes_reruns_only_design_and_solve(tiny_study, tmp_path):
    cfg = write_config(tmp_path, "classes", road_classes=["A", "B"])
    proc = run("-n", "--cores", "2", "--configfile", str(cfg), "--quiet", "rules")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "design" in out and "solve" in out and "roughness" in out
    for rule in ("traffic ", "modal ", "events "):
        assert rule not in out, out


@pytest.mark.slow
def test_changing_the_time_step_keeps_traffic_and_roads(tiny_study, tmp_path):
    """A solver parameter reruns the design and the solves; the traffic, the modal model,
    the events and the road roughness realizations stay."""
    cfg = write_config(tmp_path, "dt", solver={"method": "coupled", "time_step": 0.005})
    proc = run("-n", "--cores", "2", "--configfile", str(cfg), "--quiet", "rules")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "design" in out and "solve" in out
    for rule in ("traffic ", "modal ", "events ", "roughness "):
        assert rule not in out, out


@pytest.mark.slow
def test_broken_config_names_the_key(tmp_path):
    cfg = write_config(tmp_path, "broken", road_classes=["Z"])
    proc = run("-n", "--cores", "1", "--configfile", str(cfg))
    assert proc.returncode != 0
    assert "road_classes" in proc.stderr + proc.stdout


@pytest.mark.slow
def test_lint_and_default_dry_run():
    proc = run("--lint")
    assert proc.returncode == 0, proc.stdout[-2000:]
    proc = run("-n", "--cores", "2", "--quiet")
    assert proc.returncode == 0, proc.stderr[-2000:]


@pytest.mark.slow
def test_bad_input_found_by_a_stage_is_one_line_naming_the_key(tmp_path):
    """Input the schema cannot judge (a stream of 13 vehicles cut into platoons of 100)
    stops the run in the events stage with one line naming the key, in the stage's log
    and on stderr, no traceback, and no events file."""
    cfg = yaml.safe_load(TINY.read_text())
    cfg["study"] = "ci_tiny_bad_stage"
    cfg["traffic"][1]["events"] = {"method": "platoon", "vehicles_per_event": 100}
    path = tmp_path / "bad_stage.yaml"
    path.write_text(yaml.safe_dump(cfg))
    results = OUT / "ci_tiny_bad_stage"
    try:
        proc = run("--cores", "1", "--configfile", str(path), "--quiet")
        out = proc.stdout + proc.stderr
        assert proc.returncode != 0
        assert "error: traffic[dense].events.vehicles_per_event" in out, out[-3000:]
        assert "Traceback" not in out, out[-3000:]
        log = (results / "logs" / "events" / "span15_dense.log").read_text()
        assert "a platoon needs 100 vehicles" in log
        assert not (results / "events" / "span15" / "dense.parquet").exists()
    finally:
        shutil.rmtree(results, ignore_errors=True)


@pytest.mark.slow
def test_a_users_config_stands_alone(tmp_path):
    """A study given with --configfile is not layered over config/config.yaml: keys it
    omits take the schema default. The default study lists a single-event scenario
    (yang_yau_sprung_mass) and three streams; a user's config that names neither plans no
    simulate_event job and only its own stream, under results/<config file name>/."""
    path = tmp_path / "ci_mine.yaml"  # no `study` key: results/ci_mine/, not results/default/
    path.write_text(
        "bridges: [{name: b1, spans: [15.0], flexural_rigidity: 8.0e9, mass_per_length: 8000.0}]\n"
        "traffic: [{name: t1, sampler: {n_vehicles: 5}}]\n"
    )
    proc = run("-n", "--cores", "1", "--configfile", str(path))
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "simulate_event" not in out, out[-3000:]
    assert f"{OUT}/ci_mine/traffic/t1.parquet" in out
    for stream in ("two_way", "general", "busy"):
        assert f"traffic/{stream}.parquet" not in out, out[-3000:]
    # without --configfile the default study still runs, scenario included
    proc = run("-n", "--cores", "1")
    assert proc.returncode == 0 and "simulate_event" in proc.stdout + proc.stderr


SMALLEST = """\
study: ci_smallest
seed: 5
bridges: [{name: one, spans: [12.0], flexural_rigidity: 4.0e9, mass_per_length: 6000.0, modes: 2,
           stations: [6.0]}]
traffic: [{name: few, sampler: {n_vehicles: 1, lanes: [{lane: 0, direction: 1}]}}]
road_classes: [A]
events_per_bridge: 1
keep_histories: {keep}
solver: {method: coupled, time_step: 0.01}
chunk_size: 1
"""


# keep_histories 0, the smallest the schema allows; the representative history figure is
# re-simulated from the design whatever is kept, and a kept history is the tiny study's
@pytest.mark.slow
@pytest.mark.parametrize("keep", [0])
def test_the_smallest_study_runs_end_to_end(keep, tmp_path):
    """One bridge, one station, one vehicle, one event, one road class, no kept history:
    every stage, table and figure is made, and the one sample is a single-vehicle event of
    that vehicle's weight."""
    path = tmp_path / "smallest.yaml"
    path.write_text(SMALLEST.replace("{keep}", str(keep)).replace("ci_smallest", f"ci_smallest{keep}"))
    results = OUT / f"ci_smallest{keep}"
    shutil.rmtree(results, ignore_errors=True)
    try:
        proc = run("--cores", "2", "--configfile", str(path), "--quiet")
        assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
        s = xr.load_dataset(results / "samples.nc")
        assert s.sizes["sample"] == 1 and list(s.station.values) == [6.0]
        np.testing.assert_allclose(
            s.daf_displacement.values, s.peak_displacement.values / s.peak_static_displacement.values
        )
        from bridgevbi.study.pipeline import FIGURES, TABLES

        figures = {p.name for p in (results / "figures").glob("*.png")}
        assert figures == {f"{name}.png" for name in FIGURES} | {"time_history_one.png"}, figures
        for png in (results / "figures").glob("*.png"):
            assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        import pandas as pd

        for name in TABLES:
            pd.read_csv(results / "tables" / f"{name}.csv")  # plain pandas reads every table
        # one vehicle: a single-vehicle event of that vehicle's weight
        traffic = pd.read_parquet(results / "traffic" / "few.parquet")
        assert str(s.event_type.values[0]) == "single" and int(s.n_vehicles.values[0]) == 1
        assert float(s.total_weight.values[0]) == pytest.approx(
            1e3 * traffic.gross_weight_kN.iloc[0], rel=1e-9
        )
    finally:
        shutil.rmtree(results, ignore_errors=True)
