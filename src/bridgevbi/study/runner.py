"""Solve stage of a Monte Carlo study: many events, fanned out, in resumable chunks.

:func:`run_samples` simulates a list of scenarios and reduces every event to one sample
(:func:`bridgevbi.study.summary.summarize_event`).  Three properties matter:

Reproducibility
    Sample ``i``'s road roughness comes from
    ``default_rng(SeedSequence(seed).spawn(n)[i])``.  The child seed sequences are made in
    the calling process and shipped with the work, so the values do not depend on the
    number of workers, on the chunk size, on the order in which chunks finish, or on
    whether a run was resumed.  (A scenario whose roughness mapping gives its own ``seed``
    keeps it; the study seed then has no effect on that sample.)
Resumability
    The samples are solved in chunks of ``chunk_size``; each finished chunk is written to
    ``output_dir/chunk_NNNNN.nc`` through a temporary file and an atomic rename, so a chunk
    file either is complete or does not exist.  A rerun skips every chunk whose file is
    readable, holds the expected samples, carries the fingerprint (hash of its
    scenarios, metadata, seeds, package version, the package's source files
    (:func:`code_digest`) and the contents of the declared input files) of the current
    request, and whose bytes match the SHA-256 the manifest recorded when it was written
    (a chunk edited or rewritten in place is redone);
    an interrupted run therefore redoes at most the chunks that were in flight, one per
    worker.  ``output_dir/manifest.json`` lists the chunks of the current request;
    :func:`combine_chunks` reads it, so stale chunk files of an earlier, different study
    in the same folder are never mixed in.
Low overhead
    One dask task per chunk, not per sample; workers return their chunk already encoded
    as NetCDF bytes, with the Dataset those bytes decode to, and the calling process only
    writes the bytes (and keeps the Dataset for the final result) while the workers go on.  With ``n_workers == 1`` and no scheduler,
    everything runs in-process without dask.

A script that calls :func:`run_samples` with ``n_workers > 1`` should guard its top level
with ``if __name__ == "__main__":``, as for any multiprocessing program (the workers are
forked from a clean forkserver process, but a nanny restarting a worker may spawn it).

Compiled kernels
    Before a dask run starts its workers, the calling process warms numba's cache
    (:func:`bridgevbi.warmup.warm_up`), so the workers load the kernels instead of each
    compiling them in its first chunk; each worker reports what it loaded and compiled,
    and the run logs how many compiled (``kernel_compiled_processes`` in the attrs: 0 on a
    machine whose cache is warm).

Files are written by the calling process only, so an external cluster's workers need no
shared file system, only the package installed.  Each worker should run one thread with
BLAS/OpenMP pinned to one thread: :func:`run_samples` does so for its own
``LocalCluster``; for an external cluster start the workers with ``--nthreads 1`` and
``OMP_NUM_THREADS=OPENBLAS_NUM_THREADS=MKL_NUM_THREADS=1`` in their environment.
"""

from __future__ import annotations

import functools
import hashlib
import json
import logging
import os
import re
import socket
import subprocess
import time
import warnings
from collections import defaultdict
from pathlib import Path
from typing import Callable

import numpy as np
import xarray as xr

from bridgevbi.errors import InputWarning
from bridgevbi.io import netcdf_bytes, netcdf_safe, write_bytes_atomic
from bridgevbi.study.summary import select_time_history, summary_variables
from bridgevbi.warmup import cache_state, describe, warm_up

#: Environment of the workers of the LocalCluster: one BLAS/OpenMP thread per worker
#: process, because the workers already occupy every core and nested threading would
#: oversubscribe them (and could change floating-point reduction order).
PINNED_THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

MANIFEST = "manifest.json"
HISTORY_DIR = "histories"
_LAYOUT = 1  # bump when the chunk file layout changes, so that old chunks are not reused

_log = logging.getLogger(__name__)


class SampleError(RuntimeError):
    """A sample of the study failed; names the sample and the original error.

    It is raised instead of the original exception because it survives the trip from a
    dask worker (some exceptions, e.g. :class:`bridgevbi.ScenarioError`, do not pickle).

    Parameters
    ----------
    sample : int
        Index of the failing sample in the study.
    message : str
        The original error's type and message.
    """

    def __init__(self, sample: int, message: str):
        super().__init__(sample, message)
        self.sample = sample
        self.message = message

    def __str__(self):
        return f"sample {self.sample}: {self.message}"


# --------------------------------------------------------------------------- seeds


def sample_seeds(seed, n: int) -> list[np.random.SeedSequence]:
    """The child seed sequence of each of ``n`` samples.

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The study seed.
    n : int
        Number of samples.

    Returns
    -------
    list of numpy.random.SeedSequence
        Equal to ``SeedSequence(seed).spawn(n)``; built from the entropy and spawn key
        directly, so that it does not depend on how often ``seed`` was spawned before.
    """
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return [np.random.SeedSequence(root.entropy, spawn_key=tuple(root.spawn_key) + (i,),
                                   pool_size=root.pool_size) for i in range(n)]


# --------------------------------------------------------------------------- work


def solve_chunk(first: int, scenarios: list, seeds: list, metadata: list, keep: list
                ) -> tuple[xr.Dataset, dict, dict]:
    """Simulate and summarise one chunk of consecutive samples (runs on a worker).

    Parameters
    ----------
    first : int
        Study index of the chunk's first sample.
    scenarios, seeds, metadata : list
        Per sample: the scenario, its :class:`numpy.random.SeedSequence`, its metadata dict.
    keep : list of int
        Study indices (within the chunk) whose time histories are returned.

    Returns
    -------
    samples : xarray.Dataset
        The summaries along ``sample`` (study indices), with ``simulate_wall_time_s``.
    histories : dict
        ``{sample index: time-history Dataset}`` for the samples in ``keep``.
    stats : dict
        ``simulate_s`` (sum of simulate() wall times), ``kernel_s`` (sum of solver kernel
        times) and ``worker_s`` (wall time of the whole chunk) [s].
    """
    started = time.time()
    t0 = time.perf_counter()
    import bridgevbi  # the first chunk of a fresh worker process pays for the imports

    import_s = time.perf_counter() - t0
    keep = set(keep)
    summaries, histories, sim_times, warned = [], {}, [], []
    for j, (scenario, child, meta) in enumerate(zip(scenarios, seeds, metadata)):
        i = first + j
        try:
            ts = time.perf_counter()
            # a worker's warnings would reach its stderr in Python's multi-line form, once
            # per process; they are returned per sample and logged by the calling process
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", InputWarning)
                ds = bridgevbi.simulate(scenario, rng=np.random.default_rng(child))
            sim_times.append(time.perf_counter() - ts)
            messages = sorted({str(w.message) for w in caught if issubclass(w.category, InputWarning)})
            warned.append(messages)
            summaries.append(summary_variables(ds, meta))
            if i in keep:
                histories[i] = select_time_history(ds)
        except Exception as exc:  # noqa: BLE001 - re-raised with the sample named
            raise SampleError(i, f"{type(exc).__name__}: {exc}") from exc
    samples = _stack(summaries)
    samples = samples.assign_coords(sample=("sample", np.arange(first, first + len(summaries)),
                                            {"long_name": "index of the sample in the study"}))
    samples["simulate_wall_time_s"] = ("sample", np.array(sim_times),
                                       {"units": "s", "long_name": "wall time of bridgevbi.simulate"})
    samples["n_input_warnings"] = ("sample", np.array([len(m) for m in warned], dtype=np.int64),
                                   {"units": "1", "long_name": "distinct input warnings of the sample's "
                                    "event (bridgevbi.errors.InputWarning; listed in the solve log)"})
    stats = {"kernels": cache_state(), "simulate_s": float(np.sum(sim_times)),
             "input_warnings": [(first + j, m) for j, ms in enumerate(warned) for m in ms],
             "kernel_s": float(np.nansum(samples["solver_wall_time_s"].values)),
             "worker_s": time.perf_counter() - t0, "import_s": import_s,
             "started": started, "process": f"{socket.gethostname()}:{os.getpid()}"}
    return samples, histories, stats


def solve_chunk_encoded(chunk: dict, scenarios: list, seeds: list, metadata: list
                        ) -> tuple[bytes, dict, dict, xr.Dataset]:
    """:func:`solve_chunk` for the chunk ``chunk`` of the manifest, with its results
    already encoded as NetCDF files (runs on a worker).

    Encoding on the workers keeps the collecting process, which shares the cores with
    the workers of a local cluster, down to writing bytes.

    Returns
    -------
    chunk_file : bytes
        The chunk's samples file, with the attrs that mark it complete.
    history_files : dict
        ``{sample index: bytes}`` of the kept time histories.
    stats : dict
        As :func:`solve_chunk`, plus ``encode_s`` [s].
    samples : xarray.Dataset
        The chunk's samples as stored in ``chunk_file`` (strings as unicode), so that
        the collecting process need not decode the file.
    """
    samples, histories, stats = solve_chunk(chunk["first"], scenarios, seeds, metadata, chunk["keep"])
    te = time.perf_counter()
    samples.attrs = {"complete": 1, "chunk_index": chunk["index"], "chunk_hash": chunk["hash"],
                     "first_sample": chunk["first"], "n_samples": chunk["stop"] - chunk["first"]}
    chunk_file = netcdf_bytes(samples)
    history_files = {i: netcdf_bytes(h) for i, h in histories.items()}
    # what a reader of chunk_file gets (same values, dtypes and attrs; tested), without
    # decoding the file again
    decoded = netcdf_safe(samples)
    stats = {**stats, "encode_s": time.perf_counter() - te, "finished": time.time()}
    stats["worker_s"] += stats["encode_s"]
    return chunk_file, history_files, stats, decoded


def _stack(summaries) -> xr.Dataset:
    """One Dataset along ``sample`` from :func:`summary_variables` results."""
    station = summaries[0][1]
    same = all(s[1][1].shape == station[1].shape and np.array_equal(s[1][1], station[1]) for s in summaries)
    names = list(summaries[0][0])
    if not same or any(list(s[0]) != names for s in summaries):
        # events on different bridges in one chunk: let xarray align the stations
        return _concat([xr.Dataset(v, coords={"station": st}) for v, st in summaries], "sample")
    # the common case, stacked directly: xr.concat costs more than the summaries themselves
    variables = {}
    for name in names:
        dims, _, attrs = summaries[0][0][name]
        variables[name] = (("sample",) + tuple(dims), np.stack([np.asarray(s[0][name][1]) for s in summaries]),
                           attrs)
    return xr.Dataset(variables, coords={"station": station})


def _concat(datasets, dim):
    # outer join on station: events on different bridges have different stations; each
    # sample is NaN at the stations of the other bridges
    return xr.concat(datasets, dim=dim, data_vars="all", coords="minimal", compat="override",
                     join="outer", combine_attrs="override", fill_value=np.nan)


# --------------------------------------------------------------------------- driver


def run_samples(scenarios: list[dict], output_dir, chunk_size: int = 50, n_workers: int = 1,
                scheduler_address: str | None = None, metadata: list[dict] | None = None,
                keep_histories: list[int] | None = None, log=None, seed=0,
                input_files: list | None = None) -> xr.Dataset:
    """Simulate every scenario and return one summary sample per event.

    Parameters
    ----------
    scenarios : list of dict
        One :func:`bridgevbi.simulate` scenario per sample.  Relative paths in them
        (modal files, road profiles) refer to the current directory of the process that
        runs them.
    output_dir : str or path-like
        Folder of the chunk files, ``manifest.json`` and ``histories/``; created if needed.
        Chunks already there that match the request are reused.
    chunk_size : int, default 50
        Samples per chunk (per dask task and per file).
    n_workers : int, default 1
        Worker processes of a local dask cluster (one thread each).  1 runs in-process
        without dask.  Ignored when ``scheduler_address`` is given.
    scheduler_address : str, optional
        Address of a running dask scheduler (``tcp://host:port``) or the path of its
        scheduler file; its workers should run one thread each (module docstring).
    metadata : list of dict, optional
        Per sample, scalars stored with its summary (event type, road class, traffic
        seed, speed band, bridge id, ...); all dicts must have the same keys.
    keep_histories : list of int, optional
        Sample indices whose displacement and moment histories are stored in
        ``output_dir/histories/`` (read them with :func:`combine_histories`).
    log : callable, logging.Logger or path, optional
        Receives the progress and timing lines: a function of one string, a logger (its
        ``info``), or a file that the lines are appended to with a time stamp; default
        the module logger.
    seed : int or numpy.random.SeedSequence, default 0
        The study seed (:func:`sample_seeds`).
    input_files : list of path, optional
        Files the scenarios refer to (modal dataset, road profiles, vehicle database):
        their contents enter the chunk fingerprints, so that chunks solved with an older
        version of a file are not reused.  The scenarios themselves, the metadata, the
        seeds, the package version and its source files (:func:`code_digest`) always enter.

    Returns
    -------
    xarray.Dataset
        :func:`combine_chunks` of ``output_dir`` (dims ``sample``, ``station``), with the
        timing of this run in the attrs: ``solve_wall_time_s`` (whole call, including the
        cluster start and the final read), ``simulate_time_s`` (sum of per-sample
        simulate() times), ``kernel_time_s`` (sum of solver kernel times),
        the breakdown of the core time outside simulate() (:data:`OVERHEAD_PARTS`,
        ``overhead_<part>_core_s``) and ``dask_io_share``, the share of the dask and I/O
        parts,
        ``throughput_samples_per_s``, ``worker_slots`` and ``outside_simulate_share``
        = 1 - simulate_time_s / (worker_slots * solve_wall_time_s), the share of the
        granted core time spent in dask, I/O, aggregation or idle.  Samples reused from
        an earlier run count in neither the times nor the throughput.

    Raises
    ------
    SampleError
        A scenario failed; the chunks finished before are kept on disk, the failing one
        is not written.
    """
    t_start = time.perf_counter()
    say = _sink(log)
    scenarios = list(scenarios)
    n = len(scenarios)
    metadata, keep, chunk_size = _check_request(scenarios, metadata, keep_histories, chunk_size, n_workers)
    out = Path(output_dir)
    out.mkdir(parents=True, exist_ok=True)

    seeds = sample_seeds(seed, n)
    provenance = study_provenance(seed)
    bounds = [(a, min(a + chunk_size, n)) for a in range(0, n, chunk_size)]
    common = {"layout": _LAYOUT, "version": provenance["bridgevbi_version"],
              "code": code_digest(), "entropy": str(seeds[0].entropy) if n else "",
              "root_spawn_key": list(seeds[0].spawn_key[:-1]) if n else [],
              "inputs": {str(f): _file_digest(f) for f in (input_files or [])}}
    chunks = []
    for k, (a, b) in enumerate(bounds):
        kept = [i for i in keep if a <= i < b]
        chunks.append({"index": k, "file": f"chunk_{k:05d}.nc", "first": a, "stop": b, "keep": kept,
                       "hash": _fingerprint(common, scenarios[a:b], metadata[a:b], kept, a, b)})
    _carry_checksums(out, chunks)
    manifest = {**provenance, "n_samples": n, "chunk_size": chunk_size, "keep_histories": keep,
                "chunks": chunks}
    _write_json_atomic(out / MANIFEST, manifest)

    loaded = {}     # chunk file -> its samples, read back and checked
    for c in chunks:
        ds = _load_complete_chunk(out, c)
        if ds is not None:
            loaded[c["file"]] = ds
    todo = [c for c in chunks if c["file"] not in loaded]
    reused = len(chunks) - len(todo)
    say(f"solve stage: {n} samples in {len(chunks)} chunk(s) of up to {chunk_size}; "
        f"{reused} chunk(s) complete from an earlier run, {len(todo)} to solve")

    timing = {"simulate_s": 0.0, "kernel_s": 0.0, "worker_s": 0.0, "write_s": 0.0, "import_s": 0.0,
              "encode_s": 0.0}
    progress = _Progress(say, len(todo), sum(c["stop"] - c["first"] for c in todo))
    spans = []      # (worker process, start, end) [s since the epoch] of each chunk solved
    kernel_states = {}  # worker process -> numba kernels loaded from the cache / compiled
    input_warnings = []  # (sample, message) of the samples solved in this run

    def finish(chunk, result):
        chunk_file, history_files, stats, decoded = result
        tw = time.perf_counter()
        _write_chunk(out, chunk, chunk_file, history_files)
        # the checksum goes into the manifest only after the file is in place: a chunk
        # interrupted in between has none and is redone
        chunk["sha256"] = hashlib.sha256(chunk_file).hexdigest()
        _write_json_atomic(out / MANIFEST, manifest)
        # as read back from the file, on the worker: the final combine only concatenates
        loaded[chunk["file"]] = decoded
        timing["write_s"] += time.perf_counter() - tw
        for key in ("simulate_s", "kernel_s", "worker_s", "import_s", "encode_s"):
            timing[key] += stats[key]
        spans.append((stats["process"], stats["started"], stats["finished"]))
        kernel_states[stats["process"]] = stats["kernels"]     # cumulative per process
        input_warnings.extend(stats["input_warnings"])
        progress.done(chunk["stop"] - chunk["first"])

    def args(c):
        a, b = c["first"], c["stop"]
        return c, scenarios[a:b], seeds[a:b], metadata[a:b]

    cluster_s = stop_s = warmup_s = 0.0
    setup_s = time.perf_counter() - t_start     # request checks, fingerprints, manifest, reuse
    ready = time.time()
    if not todo:
        slots = 1
    elif scheduler_address is None and n_workers == 1:
        slots = 1
        say("running in-process (1 worker, no dask)")
        progress.start()
        for c in todo:
            finish(c, solve_chunk_encoded(*args(c)))
    else:
        from distributed import as_completed

        # compiled once here, so that the workers load the kernels from numba's cache
        # instead of each compiling them in its first chunk (15-30 s on an empty cache)
        tw = time.perf_counter()
        say("parent process: " + describe(warm_up(_kernel_methods(scenarios))))
        warmup_s = time.perf_counter() - tw
        tc = time.perf_counter()
        client, cluster = _connect(scheduler_address, n_workers)
        try:
            slots = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()) or 1
            cluster_s = time.perf_counter() - tc
            ready = time.time()
            say(f"dask: {slots} worker thread(s) at {client.scheduler.address} "
                f"(ready in {cluster_s:.1f} s)")
            progress.start()
            # pure=False: unique keys, so a rerun on a long-lived scheduler never picks up
            # a cancelled or failed task of an earlier run
            # the costliest chunks first (longest-processing-time rule), so that the last
            # ones to finish are short and the workers end together
            order = sorted(todo, key=lambda c: -_chunk_cost(scenarios[c["first"]:c["stop"]]))
            futures = {client.submit(solve_chunk_encoded, *args(c), pure=False): c for c in order}
            try:
                for future in as_completed(futures):
                    finish(futures[future], future.result())
            except BaseException:
                client.cancel(list(futures))
                raise
        finally:
            ts = time.perf_counter()
            core_log = logging.getLogger("distributed.core")
            level = core_log.level
            core_log.setLevel(max(level, logging.WARNING))  # no "connection closed" lines
            try:
                if cluster is not None:
                    # workers first: a worker that outlives the scheduler logs heartbeat errors
                    try:
                        client.retire_workers(close_workers=True)
                    except Exception:  # noqa: BLE001 - closing the cluster below suffices
                        pass
                client.close()
                if cluster is not None:
                    cluster.close()
            finally:
                core_log.setLevel(level)
            stop_s = time.perf_counter() - ts

    tc = time.perf_counter()
    result = combine_chunks(out, loaded)
    combine_s = time.perf_counter() - tc
    wall = time.perf_counter() - t_start
    computed = progress.samples_done
    share = 1.0 - timing["simulate_s"] / (slots * wall) if computed else float("nan")
    first_task_s, tail_s = _schedule_gaps(spans, ready)
    parts = _overhead_parts(slots, wall, timing, spans, ready, setup_s, cluster_s, stop_s, combine_s,
                            tail_s, in_process=scheduler_address is None and n_workers == 1,
                            warmup_s=warmup_s) if computed else {}
    result.attrs.update({
        "solve_wall_time_s": wall,
        "n_samples_computed": computed,
        "n_chunks_computed": len(todo),
        "n_chunks_reused": reused,
        "worker_slots": slots,
        "throughput_samples_per_s": computed / wall if computed else 0.0,
        "simulate_time_s": timing["simulate_s"],
        "kernel_time_s": timing["kernel_s"],
        "worker_time_s": timing["worker_s"],
        "worker_summary_time_s": timing["worker_s"] - timing["simulate_s"],
        "write_time_s": timing["write_s"],
        "cluster_start_time_s": cluster_s,
        "cluster_stop_time_s": stop_s,
        "combine_time_s": combine_s,
        "outside_simulate_share": share,
        "first_task_delay_s": first_task_s,
        "tail_idle_core_s": tail_s,
        **{f"overhead_{k}_core_s": v for k, v in parts.items()},
        "kernel_warmup_time_s": warmup_s,
        "dask_io_share": (sum(parts[k] for k, (kind, _) in OVERHEAD_PARTS.items() if kind in ("dask", "I/O"))
                          / (slots * wall)) if computed else float("nan"),
    })
    if input_warnings:
        say(_warnings_summary(input_warnings))
    if kernel_states:
        compiled = sorted(p for p, st in kernel_states.items()
                          if any(v["compiled"] for v in st.values()))
        result.attrs["kernel_compiled_processes"] = len(compiled)
        result.attrs["kernel_loaded_processes"] = len(kernel_states) - len(compiled)
        say(f"numba kernels: loaded from the cache in {len(kernel_states) - len(compiled)} "
            f"worker process(es), compiled in {len(compiled)}"
            + (f" ({', '.join(compiled)})" if compiled else ""))
    say(timing_line(result.attrs))
    return result


def _warnings_summary(input_warnings, shown: int = 5) -> str:
    """One line per distinct warning (without the vehicle index), with how many samples
    gave it and the first of them, most frequent first."""
    groups = defaultdict(list)
    for sample, message in input_warnings:
        groups[re.sub(r"vehicles\[\d+\]", "vehicles[i]", message)].append(sample)
    ranked = sorted(groups.items(), key=lambda kv: (-len(set(kv[1])), min(kv[1])))
    lines = [f"input warnings in {len({s for s, _ in input_warnings})} sample(s) "
             "(samples.nc: n_input_warnings):"]
    for message, samples in ranked[:shown]:
        lines.append(f"  {len(set(samples))} sample(s), first {min(samples)}: {message}")
    if len(ranked) > shown:
        lines.append(f"  and {len(ranked) - shown} other kind(s)")
    return "\n".join(lines)


def _kernel_methods(scenarios) -> tuple[str, ...]:
    """The kernels the scenarios use (``moving_force`` runs the coupled kernel)."""
    methods = {str((sc.get("solver") or {}).get("method", "coupled")) for sc in scenarios}
    return tuple(sorted({"iterative" if m == "iterative" else "coupled" for m in methods}))


def timing_line(attrs: dict) -> str:
    """One line of throughput and overhead figures from :func:`run_samples`'s attrs."""
    a = attrs
    core = a["worker_slots"] * a["solve_wall_time_s"]
    return (f"solve stage: {a['n_samples_computed']} samples solved in {a['solve_wall_time_s']:.2f} s "
            f"on {a['worker_slots']} worker(s): {a['throughput_samples_per_s']:.2f} samples/s; "
            f"simulate() {a['simulate_time_s']:.2f} s (solver kernel {a['kernel_time_s']:.2f} s) "
            f"of {core:.2f} core-s; outside simulate (dask, I/O, aggregation, idle) "
            f"{100 * a['outside_simulate_share']:.1f} % [cluster start/stop {a['cluster_start_time_s']:.2f}/"
            f"{a['cluster_stop_time_s']:.2f} s, "
            f"workers idle {a['worker_slots'] * a['solve_wall_time_s'] - a['worker_time_s']:.2f} core-s, "
            f"first chunk started {a.get('first_task_delay_s', float('nan')):.2f} s after the cluster was "
            f"ready, tail {a.get('tail_idle_core_s', float('nan')):.2f} core-s, "
            f"summaries and encoding {a['worker_summary_time_s']:.2f} s, writes {a['write_time_s']:.2f} s, "
            f"final read {a['combine_time_s']:.2f} s]; dask and I/O "
            f"{100 * a.get('dask_io_share', float('nan')):.1f} % of the core time")


#: The parts of the core time (worker slots × wall time) outside simulate(): name ->
#: (kind, what it is).  The kinds dask and I/O make ``dask_io_share``, also what is only a
#: consequence of fanning out over processes (imports, load imbalance); the summaries
#: (computation) and the kernel warm-up (compile) do not count in it.
OVERHEAD_PARTS = {
    "cluster": ("dask", "cluster start and stop, all slots waiting"),
    "dispatch": ("dask", "from the cluster being ready to each worker's first chunk, and between chunks"),
    "imports": ("dask", "package imports at the start of a fresh worker's first chunk (those made "
                        "while the task is unpickled show in dispatch)"),
    "imbalance": ("dask", "workers done while the last chunks finish"),
    "setup": ("I/O", "request checks, chunk fingerprints, manifest, reading reusable chunks"),
    "encoding": ("I/O", "chunk and history files encoded on the workers"),
    "writes": ("I/O", "chunk files written by the collecting process: between chunks when it is the "
                      "only worker; with dask it writes while the workers compute, which costs no "
                      "worker time (write_time_s has its own time)"),
    "combine": ("I/O", "concatenating the result after the workers are gone"),
    "summaries": ("computation", "peaks and DAFs of each event (summary_variables)"),
    "warmup": ("compile", "numba kernels warmed by the calling process before the workers start, all "
                           "slots waiting: a compile on an empty cache (15-30 s, once per machine and "
                           "package version), a load from the cache otherwise"),
    "other": ("dask", "not attributed above (collecting process, scheduler, operating system)"),
}


def _overhead_parts(slots, wall, timing, spans, ready, setup_s, cluster_s, stop_s, combine_s, tail_s,
                    in_process=False, warmup_s=0.0):
    """Core-seconds of each :data:`OVERHEAD_PARTS` entry; they add up to
    slots × wall − simulate time.  Workers are told apart by host and process id and their
    spans compared by wall clock, so on a cluster of several hosts with unsynchronised
    clocks dispatch and imbalance are approximate."""
    by = _runs_by_worker(spans)
    dispatch = 0.0
    for runs in by.values():
        dispatch += max(runs[0][0] - ready, 0.0) + sum(max(b[0] - a[1], 0.0) for a, b in zip(runs, runs[1:]))
    dispatch += max(slots - len(by), 0) * max(wall - setup_s - warmup_s - cluster_s - stop_s - combine_s, 0.0)
    writes = timing["write_s"] if in_process else 0.0
    dispatch = max(dispatch - writes, 0.0)   # in-process, the writes fall between chunks
    parts = {
        "cluster": slots * (cluster_s + stop_s),
        "dispatch": dispatch,
        "imports": timing["import_s"],
        "imbalance": tail_s if np.isfinite(tail_s) else 0.0,
        "setup": slots * setup_s,
        "encoding": timing["encode_s"],
        "writes": writes,
        "combine": slots * combine_s,
        "summaries": timing["worker_s"] - timing["simulate_s"] - timing["import_s"] - timing["encode_s"],
        "warmup": slots * warmup_s,
    }
    parts["other"] = slots * wall - timing["simulate_s"] - sum(parts.values())
    return parts


def overhead_markdown(attrs: dict) -> str:
    """The breakdown of the core time outside simulate() as a Markdown table."""
    total = attrs["worker_slots"] * attrs["solve_wall_time_s"]
    rows = ["| part | kind | core-s | share of the core time | what |", "| :-- | :-- | --: | --: | :-- |"]
    for name, (kind, text) in OVERHEAD_PARTS.items():
        key = f"overhead_{name}_core_s"
        if key in attrs:
            value = float(attrs[key])
            rows.append(f"| {name} | {kind} | {value:.3g} | {100 * value / total:.1f} % | {text} |")
    return "\n".join(rows) + "\n"


def _chunk_cost(scenarios) -> float:
    """Relative cost of solving a chunk, for ordering only (a wrong guess changes no
    result): per scenario, the time steps (the time for the slowest vehicle to cover the
    vehicles' spread, the deck and both approaches) times the work per step (the modes
    plus two per vehicle), plus a fixed set-up."""
    return float(sum(_scenario_cost(sc) for sc in scenarios))


def _scenario_cost(sc) -> float:
    try:
        vehicles = sc.get("vehicles") or []
        bridge = sc.get("bridge") or {}
        approach = float((sc.get("road") or {}).get("approach_length", 50.0))
        positions = [float(v.get("position", 0.0)) for v in vehicles]
        speed = min(max(float(v.get("speed", 0.0)), 1.0) for v in vehicles)
        length = _deck_length(bridge)
        spread = max(positions) - min(positions) if positions else 0.0
        steps = (spread + length + 2.0 * approach) / speed / float((sc.get("solver") or {}).get("time_step", 0.005))
        return 2000.0 + steps * (int(bridge.get("modes", 10)) + 2 * len(vehicles))
    except (TypeError, ValueError, AttributeError, OSError, KeyError):
        return 2000.0


def _deck_length(bridge: dict) -> float:
    if bridge.get("spans"):
        return float(sum(float(s) for s in bridge["spans"]))
    path = bridge.get("modal_file")
    return _modal_deck_length(str(path)) if isinstance(path, str) else 50.0


@functools.lru_cache(maxsize=16)
def _modal_deck_length(path: str) -> float:
    from bridgevbi.study.pipeline import deck_length

    return deck_length(path)


def _schedule_gaps(spans, ready) -> tuple[float, float]:
    """From the (process, start, end) of the solved chunks: the delay [s] from the cluster
    being ready to the first chunk starting, and the idle core time [core-s] at the end
    while the last chunks finish (the load imbalance of the chunking)."""
    if not spans:
        return float("nan"), float("nan")
    first = min(s for _, s, _ in spans) - ready
    last = [max(e for _, e in runs) for runs in _runs_by_worker(spans).values()]
    return max(first, 0.0), float(sum(max(last) - e for e in last))


def _runs_by_worker(spans) -> dict:
    """``{worker: [(start, end), ...]}`` of the chunks each worker solved, in time order."""
    by = {}
    for proc, start, end in spans:
        by.setdefault(proc, []).append((start, end))
    return {proc: sorted(runs) for proc, runs in by.items()}


def _check_request(scenarios, metadata, keep_histories, chunk_size, n_workers):
    n = len(scenarios)
    if n == 0:
        raise ValueError("scenarios: expected at least one scenario")
    if int(chunk_size) < 1:
        raise ValueError(f"chunk_size: expected a positive integer, got {chunk_size!r}")
    if int(n_workers) < 1:
        raise ValueError(f"n_workers: expected a positive integer, got {n_workers!r}")
    if metadata is None:
        metadata = [{} for _ in range(n)]
    metadata = [dict(m) for m in metadata]
    if len(metadata) != n:
        raise ValueError(f"metadata: expected one dict per scenario ({n}), got {len(metadata)}")
    keys = set(metadata[0])
    for i, m in enumerate(metadata):
        if set(m) != keys:
            raise ValueError(f"metadata[{i}]: keys {sorted(m)} differ from metadata[0]'s {sorted(keys)}")
    keep = sorted({int(i) for i in (keep_histories or [])})
    if keep and (keep[0] < 0 or keep[-1] >= n):
        raise ValueError(f"keep_histories: indices must lie in [0, {n - 1}], got {keep}")
    return metadata, keep, int(chunk_size)


def _connect(scheduler_address, n_workers):
    from distributed import Client, LocalCluster

    if scheduler_address is not None:
        address = str(scheduler_address)
        if os.path.isfile(address):
            return Client(scheduler_file=address, timeout="60s"), None
        return Client(address, timeout="60s"), None
    import dask

    # loopback only, no dashboard: the cluster lives as long as this call
    with dask.config.set(_WORKER_CONFIG), _worker_environ():
        cluster = LocalCluster(n_workers=int(n_workers), threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None, env=dict(PINNED_THREADS),
                               silence_logs=logging.WARNING)
    try:
        return Client(cluster), cluster
    except BaseException:
        cluster.close()
        raise


#: dask settings of the LocalCluster's workers.
_WORKER_CONFIG = {
    # thread limits must be in the environment before the worker process starts (a
    # nanny's ``env`` is applied after), i.e. in pre-spawn-environ
    **{f"distributed.nanny.pre-spawn-environ.{k}": v for k, v in PINNED_THREADS.items()},
    # dask's default MALLOC_TRIM_THRESHOLD_=65536 switches off glibc's dynamic mmap
    # threshold, so each large temporary array of simulate() is mapped and unmapped again;
    # the page faults cost about 10 % of simulate() here
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    # the statistical profiler interrupts the computing thread every 10 ms for the
    # dashboard, which this cluster does not have
    "distributed.worker.profile.enabled": False,
    # Workers forked from a forkserver (started, single-threaded, inside _worker_environ
    # with numpy already imported) instead of spawned: spawned workers made the cluster
    # stop take 0.5 s against 0.07 s, 2.3 % of the default study's solve time.  Plain fork
    # would also save the 0.65 s start, but forks the threaded parent (dask's event loop),
    # which is not safe.
    "distributed.worker.multiprocessing-method": "forkserver",
}


class _worker_environ:
    """The pinned thread counts in ``os.environ`` while the workers spawn (the nanny
    prefers the parent's environment to its configuration), and no MALLOC_TRIM_THRESHOLD_;
    the parent's environment is restored afterwards."""

    def __enter__(self):
        names = list(PINNED_THREADS) + ["MALLOC_TRIM_THRESHOLD_"]
        self.saved = {k: os.environ.get(k) for k in names}
        os.environ.update(PINNED_THREADS)
        os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class _Progress:
    """Progress lines: chunks done / total, samples per second, ETA."""

    def __init__(self, say, n_chunks, n_samples):
        self.say, self.n_chunks, self.n_samples = say, n_chunks, n_samples
        self.chunks_done = self.samples_done = 0
        self.t0 = time.perf_counter()

    def start(self):
        self.t0 = time.perf_counter()

    def done(self, n):
        self.chunks_done += 1
        self.samples_done += n
        elapsed = time.perf_counter() - self.t0
        rate = self.samples_done / elapsed if elapsed > 0 else float("nan")
        eta = (self.n_samples - self.samples_done) / rate if rate > 0 else float("nan")
        self.say(f"chunk {self.chunks_done}/{self.n_chunks} done ({self.samples_done}/{self.n_samples} "
                 f"samples), {rate:.2f} samples/s, ETA {eta:.0f} s")


def _sink(log) -> Callable[[str], None]:
    if log is None:
        return _log.info
    if isinstance(log, logging.Logger):
        return log.info
    if isinstance(log, (str, os.PathLike)):
        path = Path(log)

        def append(line):
            # opened per line so that the log is readable (tail -f) while the study runs
            with path.open("a") as f:
                f.write(f"{time.strftime('%Y-%m-%d %H:%M:%S')} {line}\n")
        return append
    if callable(log):
        return log
    raise TypeError(f"log: expected a callable, a logging.Logger or a file path, got {type(log).__name__}")


# --------------------------------------------------------------------------- files


def _write_chunk(out: Path, chunk: dict, chunk_file: bytes, history_files: dict):
    # histories first: a chunk file on disk then implies that its histories are there too
    for i, h in history_files.items():
        write_bytes_atomic(out / HISTORY_DIR / _history_file(int(i)), h)
    write_bytes_atomic(out / chunk["file"], chunk_file)


def _history_file(i):
    return f"sample_{i:06d}.nc"


def _carry_checksums(out: Path, chunks: list) -> None:
    """Each chunk's content checksum from the manifest of an earlier run in ``out``, where
    that run's chunk of the same file had the same fingerprint."""
    try:
        old = {c["file"]: c for c in _read_manifest(out)["chunks"]}
    except (OSError, ValueError, KeyError, TypeError):
        return      # no manifest, or a damaged one: every chunk is checked against none
    for c in chunks:
        before = old.get(c["file"], {})
        if before.get("hash") == c["hash"] and isinstance(before.get("sha256"), str):
            c["sha256"] = before["sha256"]


def _load_complete_chunk(out: Path, chunk: dict) -> xr.Dataset | None:
    """The chunk's samples, loaded, if its file is complete and belongs to ``chunk``
    (fingerprint, sample range, histories present) and its bytes are those written
    (SHA-256 in the manifest: a file edited or rewritten in place is redone); else None."""
    path = out / chunk["file"]
    if not path.is_file() or "sha256" not in chunk:
        return None
    try:
        data = path.read_bytes()
        if hashlib.sha256(data).hexdigest() != chunk["sha256"]:
            return None
        ds = xr.load_dataset(path, engine="netcdf4")
    except Exception:  # noqa: BLE001 - unreadable means not complete; it will be redone
        return None
    ok = (int(ds.attrs.get("complete", 0)) == 1
          and ds.attrs.get("chunk_hash") == chunk["hash"]
          and ds.sizes.get("sample") == chunk["stop"] - chunk["first"]
          and "sample" in ds.coords
          and np.array_equal(ds["sample"].values, np.arange(chunk["first"], chunk["stop"])))
    ok = ok and all((out / HISTORY_DIR / _history_file(i)).is_file() for i in chunk["keep"])
    return ds if ok else None


def _read_manifest(out: Path) -> dict:
    path = out / MANIFEST
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no study manifest (was run_samples run on this folder?)")
    return json.loads(path.read_text())


def combine_chunks(output_dir, loaded: dict | None = None) -> xr.Dataset:
    """The samples of all chunks listed in ``output_dir/manifest.json``, in study order.

    Parameters
    ----------
    output_dir : str or path-like
        The ``output_dir`` of :func:`run_samples`.
    loaded : dict, optional
        ``{chunk file name: Dataset}`` of chunks already read back and checked (by
        :func:`run_samples` as they were written); the others are read and checked here.

    Returns
    -------
    xarray.Dataset
        Dims ``sample`` and ``station`` (the union of all events' stations; NaN where an
        event has no such station), per-sample summaries and metadata, and in the attrs
        the provenance (package version, git commit, study seed) and study layout.

    Raises
    ------
    FileNotFoundError
        The manifest is missing, or a chunk is missing, incomplete or from another study.
    """
    out = Path(output_dir)
    manifest = _read_manifest(out)
    loaded = dict(loaded or {})
    parts, missing = [], []
    for c in manifest["chunks"]:
        ds = loaded.get(c["file"])
        if ds is None:
            ds = _load_complete_chunk(out, c)
        (missing.append(c["file"]) if ds is None else parts.append(ds))
    if missing:
        raise FileNotFoundError(f"{out}: {len(missing)} chunk(s) missing or incomplete: "
                                f"{', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
    ds = _concat(parts, "sample") if len(parts) > 1 else parts[0]
    ds.attrs = {"title": "bridgevbi Monte Carlo study: one summary per simulated event",
                **{k: manifest[k] for k in ("bridgevbi_version", "git_commit", "git_dirty",
                                            "study_seed", "study_seed_spawn_key", "seed_rule")},
                "n_samples": manifest["n_samples"], "chunk_size": manifest["chunk_size"],
                "keep_histories": json.dumps(manifest["keep_histories"]),
                "sign_convention": "displacement upward positive; bending moment sagging positive"}
    return ds


def combine_histories(output_dir) -> xr.Dataset:
    """The stored time histories (``keep_histories``) as one Dataset.

    Parameters
    ----------
    output_dir : str or path-like
        The ``output_dir`` of :func:`run_samples`.

    Returns
    -------
    xarray.Dataset
        Dims ``(sample, step, station)``: ``time`` [s] (sample, step) and the dynamic and
        static displacement [m] and bending moment [N m]; events of different durations
        or stations are padded with NaN.  Empty when no history was kept.
    """
    out = Path(output_dir)
    keep = _read_manifest(out)["keep_histories"]
    parts = []
    for i in keep:
        h = xr.load_dataset(out / HISTORY_DIR / _history_file(i), engine="netcdf4")
        h = h.assign_coords(step=("time", np.arange(h.sizes["time"]))).swap_dims(time="step")
        h = h.reset_coords("time").expand_dims(sample=[i])
        h.attrs = {}
        parts.append(h)
    if not parts:
        return xr.Dataset()
    ds = _concat(parts, "sample") if len(parts) > 1 else parts[0]
    ds["time"].attrs.update({"units": "s", "long_name": "time of the event (NaN after its end)"})
    return ds


def _write_json_atomic(path: Path, data: dict):
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(json.dumps(data, indent=1))
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


# --------------------------------------------------------------------------- provenance


def study_provenance(seed) -> dict:
    """Package version, git commit and study seed, as NetCDF-safe attribute values."""
    import bridgevbi

    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    entropy = root.entropy
    commit, dirty = _git_state()
    return {
        "bridgevbi_version": bridgevbi.__version__,
        "git_commit": commit,
        "git_dirty": dirty,
        # NetCDF attributes hold at most 64-bit integers; larger entropy is kept as text
        "study_seed": int(entropy) if isinstance(entropy, int) and 0 <= entropy < 2**63 else str(entropy),
        "study_seed_spawn_key": json.dumps(list(root.spawn_key)),
        "seed_rule": "roughness of sample i: numpy.random.default_rng(SeedSequence(study_seed, "
                     "spawn_key=study_seed_spawn_key).spawn(n)[i])",
    }


def _git_state() -> tuple[str, int]:
    """HEAD of the git work tree holding the package source, and 1 if it has changes;
    ("unknown", -1) for an installed copy or without git."""
    here = Path(__file__).resolve().parent
    try:
        top = subprocess.run(["git", "-C", str(here), "rev-parse", "--show-toplevel"], capture_output=True,
                             text=True, timeout=10)
        # an installed copy inside some repository's folder (a venv in a checkout) is not that
        # repository's source: only a checkout whose src/bridgevbi holds this file counts
        if top.returncode != 0 or Path(top.stdout.strip()).resolve() / "src" / "bridgevbi" != here.parent:
            return "unknown", -1
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=10)
        if head.returncode != 0:
            return "unknown", -1
        status = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                                capture_output=True, text=True, timeout=10)
        return head.stdout.strip(), int(bool(status.stdout.strip())) if status.returncode == 0 else -1
    except (OSError, subprocess.SubprocessError):
        return "unknown", -1


def code_digest() -> str:
    """SHA-256 over the package's source and data files (``*.py``, ``*.json``, ``*.yaml``,
    ``*.md`` under ``bridgevbi/``) and the default vehicle database, in path order.

    It stands for "the code that computes a sample" in the chunk fingerprints: a commit
    that changes only the workflow, the tests or the documentation leaves it unchanged, so
    the chunks solved before are reused; any change of the package recomputes them.
    """
    from bridgevbi.vehicles.database import default_database_path

    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    files = sorted(p for p in root.rglob("*") if p.suffix in (".py", ".json", ".yaml", ".md")
                   and "__pycache__" not in p.parts)
    for path in files + [default_database_path()]:
        h.update(str(path.relative_to(root) if root in path.parents else path.name).encode())
        h.update(b"\0")
        if path.is_file():
            h.update(_file_digest(path).encode())
    return h.hexdigest()


def _fingerprint(common, scenarios, metadata, keep, first, stop) -> str:
    payload = {"common": common, "first": first, "stop": stop, "keep": keep,
               "scenarios": scenarios, "metadata": metadata}
    text = json.dumps(payload, sort_keys=True, default=_json_default, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _file_digest(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _json_default(value):
    # full arrays, not their abbreviated repr: two different trajectories must not collide
    if isinstance(value, np.ndarray):
        return {"__ndarray__": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return repr(value)

