"""Solve stage of a study: seeds, identical results for any workers/chunks, resume, no
half-written chunk, external dask scheduler."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from inputs import QUARTER_CAR

import bridgevbi
from bridgevbi.io import write_netcdf_atomic
from bridgevbi.study import (
    SampleError,
    combine_chunks,
    combine_histories,
    run_samples,
    sample_seeds,
    select_time_history,
    summarize_event,
)

SEED = 20240611
N = 7
#: Wall-clock figures differ from run to run; everything else must be bit-identical.
TIMING = ["simulate_wall_time_s", "solver_wall_time_s"]
#: Added by the runner, not by the event summary.
RUNNER_ONLY = ["n_input_warnings"]


def scenario(speed, model="quarter_car"):
    params = QUARTER_CAR if model == "quarter_car" else {"load": 9.81e4}
    return {
        "bridge": {
            "spans": [20.0],
            "flexural_rigidity": 5e9,
            "mass_per_length": 1e4,
            "modes": 4,
            "damping_ratio": 0.02,
        },
        "vehicles": [{"model": model, "parameters": params, "speed": speed, "position": -10.0}],
        "road": {"approach_length": 10.0, "roughness": "B"},
        "solver": {"time_step": 0.01},
    }


SCENARIOS = [scenario(15.0 + (i % 3), "quarter_car" if i % 4 else "moving_force") for i in range(N)]
METADATA = [
    {"event_type": "single", "road_class": "B", "speed_band": f"{15 + i % 3}", "bridge_id": "ss20"}
    for i in range(N)
]


def run(path, **kw):
    kw.setdefault("chunk_size", 3)
    kw.setdefault("seed", SEED)
    kw.setdefault("metadata", METADATA)
    return run_samples(SCENARIOS, path, **kw)


def stored(ds, path):
    """The values as they land in samples.nc."""
    write_netcdf_atomic(ds, path)
    out = xr.load_dataset(path).drop_vars(TIMING)
    out.attrs = {}  # provenance and timing; the variables keep theirs
    return out


class Counter:
    """Wraps the study's per-sample simulation (bridgevbi.study.lean.solve_sample;
    in-process runs) and counts the calls."""

    def __init__(self, monkeypatch, fail_at=None, exc=KeyboardInterrupt):
        from bridgevbi.study import lean

        self.calls, self.fail_at, self.exc, self.real = 0, fail_at, exc, lean.solve_sample
        monkeypatch.setattr(lean, "solve_sample", self)

    def __call__(self, scenario, rng=None, cache=None):
        self.calls += 1
        if self.calls == self.fail_at:
            raise self.exc()
        return self.real(scenario, rng=rng, cache=cache)


def leftovers(path):
    return sorted(p.name for p in path.iterdir() if p.name.startswith(".") or p.suffix == ".tmp")


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """In-process, chunks of 3."""
    path = tmp_path_factory.mktemp("reference")
    ds = run(path / "chunks", keep_histories=[1, 5])
    return path, ds


def test_seeds_are_the_spawned_children():
    mine = sample_seeds(SEED, 5)
    spawned = np.random.SeedSequence(SEED).spawn(5)
    for a, b in zip(mine, spawned):
        np.testing.assert_array_equal(a.generate_state(4), b.generate_state(4))
    parent = np.random.SeedSequence(SEED).spawn(2)[1]
    np.testing.assert_array_equal(
        sample_seeds(parent, 3)[2].generate_state(4), parent.spawn(3)[2].generate_state(4)
    )


def test_samples_are_the_events_summaries(reference):
    _, ds = reference
    seeds = np.random.SeedSequence(SEED).spawn(N)
    for i in (0, 4, 6):
        ev = bridgevbi.simulate(SCENARIOS[i], rng=np.random.default_rng(seeds[i]))
        expected = summarize_event(ev, METADATA[i]).drop_vars("solver_wall_time_s")
        xr.testing.assert_equal(ds.isel(sample=i).drop_vars(["sample"] + TIMING + RUNNER_ONLY), expected)
    # the seed matters: samples 2 and 5 share a scenario but not the road
    assert SCENARIOS[2] == SCENARIOS[5]
    assert ds.peak_displacement[2].item() != ds.peak_displacement[5].item()
    assert ds.sizes == {"sample": N, "station": 1}
    assert ds.attrs["study_seed"] == SEED and ds.attrs["bridgevbi_version"] == bridgevbi.__version__
    assert ds.attrs["git_commit"]  # a hash, or "unknown" outside a git checkout
    assert ds.attrs["n_samples_computed"] == N and ds.attrs["n_chunks_computed"] == 3
    assert 0.0 <= ds.attrs["outside_simulate_share"] < 1.0 and ds.attrs["throughput_samples_per_s"] > 0
    # the breakdown accounts for all of the core time outside simulate(); dask and I/O are
    # part of it (the summaries are not)
    from bridgevbi.study.timing import OVERHEAD_PARTS

    a = ds.attrs
    parts = {k: a[f"overhead_{k}_core_s"] for k in OVERHEAD_PARTS}
    assert all(v >= 0 for k, v in parts.items() if k != "other")
    core = a["worker_slots"] * a["solve_wall_time_s"]
    assert sum(parts.values()) == pytest.approx(core - a["simulate_time_s"], rel=1e-9)
    # no part counted twice: the remainder is not negative beyond the disagreement of the
    # clocks that measure the parts (wall clock on the workers, perf_counter here), far
    # below 1 % of the core time
    assert parts["other"] >= -0.01 * core
    # in-process, writing chunks is this process's own time; it is in the breakdown once
    assert parts["writes"] == pytest.approx(a["write_time_s"])
    assert 0.0 <= a["dask_io_share"] <= a["outside_simulate_share"] + 1e-12
    assert ds.attrs["kernel_time_s"] <= ds.attrs["simulate_time_s"] <= ds.attrs["solve_wall_time_s"]


def test_identical_for_any_chunk_size_and_number_of_workers(reference, tmp_path):
    path, ds = reference
    ref = stored(ds, tmp_path / "ref.nc")
    five = stored(run(tmp_path / "c5", chunk_size=5), tmp_path / "five.nc")
    lines = []
    two = run(tmp_path / "w2", n_workers=2, log=lines.append)
    assert two.attrs["worker_slots"] == 2 and any(line.startswith("dask:") for line in lines)
    two = stored(two, tmp_path / "two.nc")
    for other in (five, two):
        xr.testing.assert_identical(ref, other)
    # and a history kept from the same event
    h = combine_histories(path / "chunks")
    ev = bridgevbi.simulate(SCENARIOS[5], rng=np.random.default_rng(sample_seeds(SEED, N)[5]))
    kept = h.sel(sample=5).dropna("step", subset=["time"])  # shorter than sample 1: padded
    np.testing.assert_array_equal(kept.displacement.values, select_time_history(ev).displacement.values)
    np.testing.assert_array_equal(kept.time.values, ev.time.values)


def test_returned_samples_are_those_of_the_chunk_files(reference):
    """run_samples combines the chunks in memory as the workers return them; reading the
    chunk files back gives the identical Dataset (values, dtypes, attrs)."""
    path, ds = reference
    from_files = combine_chunks(path / "chunks")
    xr.testing.assert_identical(ds.drop_attrs(deep=False), from_files.drop_attrs(deep=False))
    assert {k: ds.attrs[k] for k in from_files.attrs} == from_files.attrs


def test_resume_recomputes_only_the_missing_chunk(reference, tmp_path, monkeypatch):
    _, ds = reference
    out = tmp_path / "chunks"
    run(out)
    (out / "chunk_00001.nc").unlink()
    counter = Counter(monkeypatch)
    lines = []
    again = run(out, log=lines.append)
    assert counter.calls == 3  # chunk 1 holds samples 3, 4 and 5
    assert "2 chunk(s) complete from an earlier run, 1 to solve" in lines[0]
    assert again.attrs["n_chunks_reused"] == 2 and again.attrs["n_samples_computed"] == 3
    assert any(line.startswith("chunk 1/1 done (3/3 samples)") for line in lines)
    xr.testing.assert_equal(again.drop_vars(TIMING), ds.drop_vars(TIMING))
    # a complete folder solves nothing; the log file gets the same lines, time-stamped
    assert run(out, log=tmp_path / "solve.log").attrs["n_samples_computed"] == 0 and counter.calls == 3
    logged = (tmp_path / "solve.log").read_text().splitlines()
    assert "3 chunk(s) complete from an earlier run, 0 to solve" in logged[0]


def test_changed_request_or_damaged_chunk_is_redone(tmp_path, monkeypatch):
    out = tmp_path / "chunks"
    run(out)
    (out / "chunk_00002.nc").write_bytes(b"not a netcdf file")
    counter = Counter(monkeypatch)
    run(out)
    assert counter.calls == 1  # the damaged chunk 2 holds sample 6 only
    run(out, seed=SEED + 1)  # another study seed: no chunk may be reused
    assert counter.calls == 1 + N
    modes = tmp_path / "modes.nc"  # a declared input file that changes invalidates all
    modes.write_bytes(b"v1")
    run(out, seed=SEED + 1, input_files=[modes])
    assert counter.calls == 1 + 2 * N
    run(out, seed=SEED + 1, input_files=[modes])
    assert counter.calls == 1 + 2 * N
    modes.write_bytes(b"v2")
    run(out, seed=SEED + 1, input_files=[modes])
    assert counter.calls == 1 + 3 * N


def test_chunk_edited_or_rewritten_in_place_is_redone(tmp_path, monkeypatch):
    """A finished chunk whose values change on disk, keeping its attrs (fingerprint,
    completeness), is not reused: its bytes no longer match the manifest's SHA-256. The
    rerun restores the solved values; untouched chunks are reused."""
    out = tmp_path / "chunks"
    first = run(out)
    manifest = json.loads((out / "manifest.json").read_text())
    assert all(len(c["sha256"]) == 64 for c in manifest["chunks"])
    path = out / "chunk_00001.nc"
    ds = xr.load_dataset(path)
    ds["daf_displacement"].values[0, 0] += 0.5  # one float edited in place
    write_netcdf_atomic(ds, path)
    counter = Counter(monkeypatch)
    again = run(out)
    assert counter.calls == 3  # chunk 1 (samples 3-5) only
    np.testing.assert_array_equal(again.daf_displacement.values, first.daf_displacement.values)
    counter.calls = 0
    run(out)
    assert counter.calls == 0  # and now it is trusted again


def test_interruption_leaves_no_partial_chunk(reference, tmp_path, monkeypatch):
    _, ds = reference
    out = tmp_path / "chunks"
    counter = Counter(monkeypatch, fail_at=5)  # in the middle of chunk 1
    with pytest.raises(KeyboardInterrupt):
        run(out)
    assert sorted(p.name for p in out.glob("chunk_*")) == ["chunk_00000.nc"]
    assert leftovers(out) == []
    with pytest.raises(FileNotFoundError, match=r"chunk_00001\.nc"):
        combine_chunks(out)
    counter.fail_at = None
    counter.calls = 0
    resumed = run(out)
    assert counter.calls == N - 3
    xr.testing.assert_equal(resumed.drop_vars(TIMING), ds.drop_vars(TIMING))


def test_failing_sample_is_named_and_not_written(tmp_path):
    bad = list(SCENARIOS)
    bad[4] = {**bad[4], "vehicles": [{**bad[4]["vehicles"][0], "speed": -3.0}]}
    out = tmp_path / "chunks"
    with pytest.raises(SampleError, match=r"sample 4: ScenarioError: vehicles\[0\]\.speed"):
        run_samples(bad, out, chunk_size=3, seed=SEED)
    assert sorted(p.name for p in out.glob("chunk_*")) == ["chunk_00000.nc"] and leftovers(out) == []


def test_events_on_different_bridges_share_a_station_axis(tmp_path):
    two_span = {**SCENARIOS[1], "bridge": {**SCENARIOS[1]["bridge"], "spans": [20.0, 20.0]}}
    mixed = [SCENARIOS[1], two_span, SCENARIOS[2]]
    one_chunk = run_samples(mixed, tmp_path / "a", chunk_size=3, seed=SEED)  # aligned by xarray
    per_event = run_samples(mixed, tmp_path / "b", chunk_size=1, seed=SEED)  # aligned when combined
    np.testing.assert_array_equal(one_chunk.station.values, [10.0, 30.0])
    assert np.isnan(one_chunk.peak_displacement.sel(station=30.0)[[0, 2]]).all()
    assert np.isfinite(one_chunk.peak_displacement.sel(sample=1)).all()
    xr.testing.assert_equal(one_chunk.drop_vars(TIMING), per_event.drop_vars(TIMING))


def test_request_checks(tmp_path):
    with pytest.raises(ValueError, match="metadata"):
        run_samples(SCENARIOS, tmp_path, metadata=METADATA[:2])
    with pytest.raises(ValueError, match=r"metadata\[1\]"):
        run_samples(SCENARIOS[:2], tmp_path, metadata=[{"a": 1}, {"b": 1}])
    with pytest.raises(ValueError, match="keep_histories"):
        run_samples(SCENARIOS, tmp_path, keep_histories=[N])
    with pytest.raises(FileNotFoundError, match="manifest"):
        combine_chunks(tmp_path / "nothing")


# ------------------------------------------------------------------ external scheduler


@pytest.fixture
def external_scheduler(tmp_path):
    """A `dask scheduler` and one single-threaded `dask worker` on loopback."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    sched_file = tmp_path / "scheduler.json"
    procs = []
    try:
        procs.append(
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "distributed.cli.dask_scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(sched_file),
                    "--idle-timeout",
                    "300",
                ],
                env=env,
                cwd=tmp_path,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        deadline = time.monotonic() + 60
        while not sched_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert sched_file.is_file(), "the dask scheduler did not start"
        procs.append(
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "distributed.cli.dask_worker",
                    "--scheduler-file",
                    str(sched_file),
                    "--nthreads",
                    "1",
                    "--nworkers",
                    "1",
                    "--host",
                    "127.0.0.1",
                    "--no-dashboard",
                    "--local-directory",
                    str(tmp_path / "worker"),
                    "--death-timeout",
                    "60",
                ],
                env=env,
                cwd=tmp_path,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        from distributed import Client

        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        with Client(address, timeout="60s") as client:
            client.wait_for_workers(1, timeout=60)
        yield address
    finally:
        # the worker first: a worker whose scheduler is gone waits for it before quitting
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def test_external_scheduler_gives_the_same_samples(reference, external_scheduler, tmp_path):
    _, ds = reference
    lines = []
    ext = run(tmp_path / "chunks", scheduler_address=external_scheduler, log=lines.append)
    assert any(external_scheduler in line for line in lines)
    assert ext.attrs["worker_slots"] == 1
    xr.testing.assert_equal(ext.drop_vars(TIMING), ds.drop_vars(TIMING))


def _worker_environment():
    import os as _os
    import sys as _sys

    import numpy  # noqa: F401 - loads the BLAS whose thread pool is inspected
    from threadpoolctl import threadpool_info

    keys = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "MALLOC_TRIM_THRESHOLD_")
    return {
        **{k: _os.environ.get(k) for k in keys},
        "numpy_loaded": "numpy" in _sys.modules,
        "blas_threads": sorted({int(i["num_threads"]) for i in threadpool_info()}),
    }


def test_local_cluster_workers_are_pinned_to_one_thread(monkeypatch):
    """The workers (forked from a forkserver) run their BLAS and OpenMP pools with one
    thread (the pools themselves, read with threadpoolctl, not only the environment, which
    a forkserver started earlier could contradict) and have dask's MALLOC_TRIM_THRESHOLD_
    removed, whatever the parent's environment says; the parent's environment is left as
    it was."""
    from bridgevbi.study.cluster import connect

    monkeypatch.setenv("OMP_NUM_THREADS", "7")
    client, cluster = connect(None, 2)
    try:
        envs = client.run(_worker_environment)
        threads = {w["nthreads"] for w in client.scheduler_info()["workers"].values()}
    finally:
        client.close()
        cluster.close()
    assert len(envs) == 2 and threads == {1}
    for env in envs.values():
        assert env["OMP_NUM_THREADS"] == env["OPENBLAS_NUM_THREADS"] == env["MKL_NUM_THREADS"] == "1"
        assert env["MALLOC_TRIM_THRESHOLD_"] is None
        assert env["blas_threads"] == [1], env
    assert os.environ["OMP_NUM_THREADS"] == "7"


def test_code_digest_follows_the_package_source_only(tmp_path, monkeypatch):
    """Chunks are fingerprinted with the package's source files, not the git commit: an
    edit of a module changes the digest; a file that is not source (a compiled cache, an
    editor backup) does not."""
    import shutil

    from bridgevbi.study import provenance

    pkg = tmp_path / "bridgevbi"
    shutil.copytree(
        Path(provenance.__file__).resolve().parents[1], pkg, ignore=shutil.ignore_patterns("__pycache__")
    )
    monkeypatch.setattr(provenance, "__file__", str(pkg / "study" / "provenance.py"))
    before = provenance.code_digest()
    (pkg / "study" / "notes.txt").write_text("not source")
    (pkg / "road.py.orig").write_text("backup")
    assert provenance.code_digest() == before
    with open(pkg / "road.py", "a") as fh:
        fh.write("\n# a change\n")
    changed = provenance.code_digest()
    assert changed != before
    # the paths enter relative to the package: a moved copy has the same digest
    moved = tmp_path / "elsewhere" / "bridgevbi"
    shutil.copytree(pkg, moved)
    monkeypatch.setattr(provenance, "__file__", str(moved / "study" / "provenance.py"))
    assert provenance.code_digest() == changed


def test_costlier_chunks_are_estimated_costlier():
    """The submission order puts long, many-vehicle events first: a 20-vehicle platoon on
    a 120 m deck outweighs one vehicle on a 20 m deck, and a malformed scenario still
    gets a cost (ordering must never fail a study)."""
    from bridgevbi.study.runner import _chunk_cost

    single = scenario(15.0)
    platoon = {
        **scenario(15.0),
        "bridge": {**single["bridge"], "spans": [40.0, 40.0, 40.0], "modes": 20},
        "vehicles": [{"model": "M1", "speed": 15.0, "position": -10.0 - 12.0 * k} for k in range(20)],
    }
    assert _chunk_cost([platoon]) > 10 * _chunk_cost([single])
    assert _chunk_cost([{"vehicles": "nonsense"}]) > 0


def test_overhead_parts_count_each_second_once():
    """Synthetic timeline: setup 0.1 s, two chunks of 1 s (0.9 s in simulate, 0.05 s
    encoding each), 0.2 s of writing between them in-process; combine 0.05 s.  Every
    core-second lands in exactly one part and nothing is left over.  With two dask
    workers the collecting process's writes overlap the chunks and cost no slot time."""
    from bridgevbi.study.timing import WorkerTotals
    from bridgevbi.study.timing import overhead_parts as _overhead_parts

    timing = WorkerTotals(simulate_s=1.8, worker_s=2.0, import_s=0.0, encode_s=0.1, write_s=0.2)
    spans = [("h:1", 0.1, 1.1), ("h:1", 1.3, 2.3)]
    p = _overhead_parts(
        1,
        2.35,
        timing,
        spans,
        ready=0.1,
        setup_s=0.1,
        cluster_s=0.0,
        stop_s=0.0,
        combine_s=0.05,
        tail_s=0.0,
        in_process=True,
    )
    assert p["writes"] == pytest.approx(0.2) and p["dispatch"] == pytest.approx(0.0, abs=1e-12)
    assert p["setup"] == pytest.approx(0.1) and p["combine"] == pytest.approx(0.05)
    assert p["encoding"] == pytest.approx(0.1) and p["summaries"] == pytest.approx(0.1)
    assert p["other"] == pytest.approx(0.0, abs=1e-12)
    # two workers, one chunk each, cluster up in 0.5 s, the second worker done 0.3 s early
    timing = WorkerTotals(simulate_s=1.8, worker_s=1.7 + 0.2, import_s=0.0, encode_s=0.1, write_s=0.2)
    spans = [("h:1", 0.6, 1.6), ("h:2", 0.6, 1.3)]
    p = _overhead_parts(
        2,
        1.7,
        timing,
        spans,
        ready=0.6,
        setup_s=0.1,
        cluster_s=0.5,
        stop_s=0.0,
        combine_s=0.0,
        tail_s=0.3,
        in_process=False,
    )
    assert p["writes"] == 0.0 and p["cluster"] == pytest.approx(1.0) and p["imbalance"] == pytest.approx(0.3)
    assert sum(p.values()) == pytest.approx(2 * 1.7 - 1.8)


def test_input_warnings_of_the_samples_are_counted_and_logged(tmp_path):
    """A sample whose event warns (its vehicle never reaches the deck while another does)
    gets n_input_warnings = 1, the others 0, and the log names the sample in one summary
    instead of the workers printing Python warnings."""
    away = {"model": "moving_force", "parameters": {"load": 1e5}, "speed": 10.0, "position": 60.0}
    warned = dict(SCENARIOS[1], vehicles=SCENARIOS[1]["vehicles"] + [away])
    scenarios = [SCENARIOS[0], warned, SCENARIOS[2]]
    lines = []
    ds = run_samples(scenarios, tmp_path / "c", chunk_size=2, seed=SEED, log=lines.append)
    assert list(ds.n_input_warnings.values) == [0, 1, 0]
    text = "\n".join(lines)
    assert "input warnings in 1 sample(s)" in text and "first 1: vehicles: never on the deck" in text, text


UNGUARDED = """from bridgevbi.study import run_samples
sc = {"bridge": {"spans": [10.0], "flexural_rigidity": 5e9, "mass_per_length": 1e4, "modes": 2},
      "vehicles": [{"model": "moving_force", "parameters": {"load": 1e5}, "speed": 20.0, "position": -5.0}],
      "road": {"approach_length": 5.0, "roughness": "A"}, "solver": {"time_step": 0.01}}
run_samples([sc, sc], "chunks", n_workers=2, chunk_size=1)
"""


def test_unguarded_script_is_refused_in_one_line(tmp_path):
    """A plain script calling run_samples with two workers and no ``if __name__ ==
    "__main__":`` stops before any worker starts, with one SampleError that says what to
    do, instead of every worker running the study again behind a dask traceback."""
    script = tmp_path / "study.py"
    script.write_text(UNGUARDED)
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    assert proc.returncode != 0
    expected = (
        "SampleError: run_samples with n_workers > 1 was called from the top level of the script (line 5)"
    )
    assert expected in proc.stderr, proc.stderr[-2000:]
    assert 'put the call under `if __name__ == "__main__":`' in proc.stderr
    assert "Nanny" not in proc.stderr and not (tmp_path / "chunks").exists()


def test_main_guard_detection():
    """What counts as guarded: the call's top-level statement inside ``if __name__ ==
    "__main__":`` (either operand order, also nested in a try), not beside it."""
    import ast

    from bridgevbi.study.cluster import _guarded

    source = (
        'import x\nif __name__ == "__main__":\n    x.run()\nx.run()\n'
        'try:\n    if "__main__" == __name__:\n        x.run()\nexcept E:\n    pass\n'
        'if __name__ == "other":\n    x.run()\n'
    )
    body = ast.parse(source).body
    assert [_guarded(body, line) for line in (3, 4, 7, 11)] == [True, False, True, False]
