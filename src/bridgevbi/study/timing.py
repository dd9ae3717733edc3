"""Timing of a study's solve stage: where the core time goes, as attrs of ``samples.nc``
and as the Markdown table of the report.

The core time is the worker slots times the solve stage's wall time.  Outside simulate()
it is split into the parts of :data:`OVERHEAD_PARTS` (:func:`overhead_parts`), which add
up to it exactly; :class:`SolveTiming` is the record of one run (the attrs that
:func:`timing_line`, :func:`overhead_markdown` and :func:`timing_markdown` print).
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

#: The parts of the core time (worker slots × wall time) outside simulate(): name ->
#: (kind, what it is).  The kinds dask and I/O make ``dask_io_share``, also what is only a
#: consequence of fanning out over processes (imports, load imbalance); the summaries
#: (computation) and the kernel warm-up (compile) do not count in it.
OVERHEAD_PARTS = {
    "cluster": ("dask", "cluster start and stop, all slots waiting"),
    "dispatch": ("dask", "from the cluster being ready to each worker's first chunk, and between chunks"),
    "imports": (
        "dask",
        "package imports at the start of a fresh worker's first chunk (those made "
        "while the task is unpickled show in dispatch)",
    ),
    "imbalance": ("dask", "workers done while the last chunks finish"),
    "setup": ("I/O", "request checks, chunk fingerprints, manifest, reading reusable chunks"),
    "encoding": ("I/O", "chunk and history files encoded on the workers"),
    "writes": (
        "I/O",
        "chunk files written by the collecting process: between chunks when it is the "
        "only worker; with dask it writes while the workers compute, which costs no "
        "worker time (write_time_s has its own time)",
    ),
    "combine": ("I/O", "concatenating the result after the workers are gone"),
    "summaries": ("computation", "peaks and DAFs of each event (summary_variables)"),
    "warmup": (
        "compile",
        "numba kernels warmed by the calling process while the cluster starts: the part "
        "the cluster start does not hide, all slots waiting (a compile on an empty cache, "
        "15-30 s once per machine and package version; a load from the cache otherwise)",
    ),
    "other": ("dask", "not attributed above (collecting process, scheduler, operating system)"),
}

#: Rows of the report's timing table: (attr, what it is, unit).
TIMING_FIELDS = (
    ("n_samples_computed", "samples solved in this run", "1"),
    ("n_chunks_reused", "chunks reused from an earlier run", "1"),
    ("worker_slots", "worker processes", "1"),
    ("solve_wall_time_s", "solve stage wall time", "s"),
    ("throughput_samples_per_s", "throughput", "samples/s"),
    ("simulate_time_s", "time in simulate(), all workers", "s"),
    ("kernel_time_s", "of which in the solver kernel", "s"),
    ("outside_simulate_share", "share of the core time outside simulate() (dask, I/O, summaries, idle)", "1"),
    ("dask_io_share", "share of the core time in dask and I/O (breakdown below)", "1"),
    ("cluster_start_time_s", "dask cluster start", "s"),
    ("write_time_s", "chunk and history writes", "s"),
)


@dataclass
class WorkerTotals:
    """Sums over the chunks solved in this run [s]: simulate() and kernel time, the
    workers' whole chunk time, the collecting process's writes, the workers' first
    imports and the encoding of the chunk files."""

    simulate_s: float = 0.0
    kernel_s: float = 0.0
    worker_s: float = 0.0
    write_s: float = 0.0
    import_s: float = 0.0
    encode_s: float = 0.0

    def add_chunk(self, stats: Mapping) -> None:
        """Add a chunk's worker statistics (:func:`bridgevbi.study.runner.solve_chunk`)."""
        for key in ("simulate_s", "kernel_s", "worker_s", "import_s", "encode_s"):
            setattr(self, key, getattr(self, key) + stats[key])


@dataclass(frozen=True)
class SolveTiming:
    """The timing of one :func:`bridgevbi.study.run_samples` call, as written to the attrs
    of its result (:meth:`to_attrs`, in this order) [s, core-s or 1]."""

    solve_wall_time_s: float
    n_samples_computed: int
    n_chunks_computed: int
    n_chunks_reused: int
    worker_slots: int
    throughput_samples_per_s: float
    simulate_time_s: float
    kernel_time_s: float
    worker_time_s: float
    worker_summary_time_s: float
    write_time_s: float
    cluster_start_time_s: float
    cluster_stop_time_s: float
    combine_time_s: float
    outside_simulate_share: float
    first_task_delay_s: float
    tail_idle_core_s: float
    #: ``{part: core-s}`` of :data:`OVERHEAD_PARTS` (empty when nothing was solved).
    overhead: dict = field(default_factory=dict)
    kernel_warmup_time_s: float = 0.0
    dask_io_share: float = float("nan")
    #: Worker processes that compiled / loaded the numba kernels (None: in-process run).
    kernel_compiled_processes: int | None = None
    kernel_loaded_processes: int | None = None

    def to_attrs(self) -> dict:
        """The attrs (``overhead_<part>_core_s`` for each part)."""
        out = {}
        for name in self.__dataclass_fields__:
            if name == "overhead":
                out.update({f"overhead_{k}_core_s": v for k, v in self.overhead.items()})
            elif name.startswith("kernel_") and name.endswith("_processes"):
                if getattr(self, name) is not None:
                    out[name] = getattr(self, name)
            else:
                out[name] = getattr(self, name)
        return out


def solve_timing(
    slots: int,
    wall: float,
    totals: WorkerTotals,
    spans,
    ready: float,
    setup_s: float,
    cluster_s: float,
    stop_s: float,
    combine_s: float,
    warmup_s: float,
    in_process: bool,
    computed: int,
    n_computed_chunks: int,
    n_reused: int,
    kernel_states: Mapping | None = None,
) -> SolveTiming:
    """The :class:`SolveTiming` of a run from its measured parts.

    Parameters
    ----------
    slots : int
        Worker slots.
    wall : float
        Wall time of the whole call [s].
    totals : WorkerTotals
        Sums over the solved chunks.
    spans : list of (str, float, float)
        (worker process, start, end) [s since the epoch] of each solved chunk.
    ready : float
        When the workers were ready [s since the epoch].
    setup_s, cluster_s, stop_s, combine_s, warmup_s : float
        Set-up, cluster start and stop, final combine and kernel warm-up [s].
    in_process : bool
        Whether the chunks ran in the calling process (no dask).
    computed, n_computed_chunks, n_reused : int
        Samples and chunks solved, chunks reused.
    kernel_states : dict, optional
        ``{worker process: {kernel: {"compiled": bool, ...}}}`` reported by the workers.
    """
    share = 1.0 - totals.simulate_s / (slots * wall) if computed else float("nan")
    first_task_s, tail_s = schedule_gaps(spans, ready)
    parts = (
        overhead_parts(
            slots,
            wall,
            totals,
            spans,
            ready,
            setup_s,
            cluster_s,
            stop_s,
            combine_s,
            tail_s,
            in_process=in_process,
            warmup_s=warmup_s,
        )
        if computed
        else {}
    )
    compiled = loaded = None
    if kernel_states:
        compiled = len(compiled_processes(kernel_states))
        loaded = len(kernel_states) - compiled
    return SolveTiming(
        solve_wall_time_s=wall,
        n_samples_computed=computed,
        n_chunks_computed=n_computed_chunks,
        n_chunks_reused=n_reused,
        worker_slots=slots,
        throughput_samples_per_s=computed / wall if computed else 0.0,
        simulate_time_s=totals.simulate_s,
        kernel_time_s=totals.kernel_s,
        worker_time_s=totals.worker_s,
        worker_summary_time_s=totals.worker_s - totals.simulate_s,
        write_time_s=totals.write_s,
        cluster_start_time_s=cluster_s,
        cluster_stop_time_s=stop_s,
        combine_time_s=combine_s,
        outside_simulate_share=share,
        first_task_delay_s=first_task_s,
        tail_idle_core_s=tail_s,
        overhead=parts,
        kernel_warmup_time_s=warmup_s,
        dask_io_share=(
            sum(parts[k] for k, (kind, _) in OVERHEAD_PARTS.items() if kind in ("dask", "I/O"))
            / (slots * wall)
        )
        if computed
        else float("nan"),
        kernel_compiled_processes=compiled,
        kernel_loaded_processes=loaded,
    )


def compiled_processes(kernel_states: Mapping) -> list[str]:
    """The worker processes that compiled a kernel (rather than loading it), sorted."""
    return sorted(p for p, st in kernel_states.items() if any(v["compiled"] for v in st.values()))


def overhead_parts(
    slots,
    wall,
    timing: WorkerTotals,
    spans,
    ready,
    setup_s,
    cluster_s,
    stop_s,
    combine_s,
    tail_s,
    in_process=False,
    warmup_s=0.0,
) -> dict:
    """Core-seconds of each :data:`OVERHEAD_PARTS` entry; they add up to
    slots × wall − simulate time.  Workers are told apart by host and process id and their
    spans compared by wall clock, so on a cluster of several hosts with unsynchronised
    clocks dispatch and imbalance are approximate."""
    by = runs_by_worker(spans)
    dispatch = 0.0
    for runs in by.values():
        dispatch += max(runs[0][0] - ready, 0.0) + sum(
            max(b[0] - a[1], 0.0) for a, b in itertools.pairwise(runs)
        )
    dispatch += max(slots - len(by), 0) * max(wall - setup_s - warmup_s - cluster_s - stop_s - combine_s, 0.0)
    writes = timing.write_s if in_process else 0.0
    dispatch = max(dispatch - writes, 0.0)  # in-process, the writes fall between chunks
    parts = {
        "cluster": slots * (cluster_s + stop_s),
        "dispatch": dispatch,
        "imports": timing.import_s,
        "imbalance": tail_s if np.isfinite(tail_s) else 0.0,
        "setup": slots * setup_s,
        "encoding": timing.encode_s,
        "writes": writes,
        "combine": slots * combine_s,
        "summaries": timing.worker_s - timing.simulate_s - timing.import_s - timing.encode_s,
        "warmup": slots * warmup_s,
    }
    parts["other"] = slots * wall - timing.simulate_s - sum(parts.values())
    return parts


def schedule_gaps(spans, ready) -> tuple[float, float]:
    """From the (process, start, end) of the solved chunks: the delay [s] from the cluster
    being ready to the first chunk starting, and the idle core time [core-s] at the end
    while the last chunks finish (the load imbalance of the chunking)."""
    if not spans:
        return float("nan"), float("nan")
    first = min(s for _, s, _ in spans) - ready
    last = [max(e for _, e in runs) for runs in runs_by_worker(spans).values()]
    return max(first, 0.0), float(sum(max(last) - e for e in last))


def runs_by_worker(spans) -> dict:
    """``{worker: [(start, end), ...]}`` of the chunks each worker solved, in time order."""
    by: dict = {}
    for proc, start, end in spans:
        by.setdefault(proc, []).append((start, end))
    return {proc: sorted(runs) for proc, runs in by.items()}


class Progress:
    """Progress lines: chunks done / total, samples per second, ETA."""

    def __init__(self, say: Callable[[str], None], n_chunks: int, n_samples: int):
        self.say, self.n_chunks, self.n_samples = say, n_chunks, n_samples
        self.chunks_done = self.samples_done = 0
        self.t0 = time.perf_counter()

    def start(self):
        self.t0 = time.perf_counter()

    def done(self, n: int):
        self.chunks_done += 1
        self.samples_done += n
        elapsed = time.perf_counter() - self.t0
        rate = self.samples_done / elapsed if elapsed > 0 else float("nan")
        eta = (self.n_samples - self.samples_done) / rate if rate > 0 else float("nan")
        self.say(
            f"chunk {self.chunks_done}/{self.n_chunks} done ({self.samples_done}/{self.n_samples} "
            f"samples), {rate:.2f} samples/s, ETA {eta:.0f} s"
        )


def timing_line(attrs: Mapping) -> str:
    """One line of throughput and overhead figures from :func:`bridgevbi.study.run_samples`'s attrs."""
    a = attrs
    core = a["worker_slots"] * a["solve_wall_time_s"]
    return (
        f"solve stage: {a['n_samples_computed']} samples solved in {a['solve_wall_time_s']:.2f} s "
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
        f"{100 * a.get('dask_io_share', float('nan')):.1f} % of the core time"
    )


def overhead_markdown(attrs: Mapping) -> str:
    """The breakdown of the core time outside simulate() as a Markdown table."""
    total = attrs["worker_slots"] * attrs["solve_wall_time_s"]
    rows = ["| part | kind | core-s | share of the core time | what |", "| :-- | :-- | --: | --: | :-- |"]
    for name, (kind, text) in OVERHEAD_PARTS.items():
        key = f"overhead_{name}_core_s"
        if key in attrs:
            value = float(attrs[key])
            rows.append(f"| {name} | {kind} | {value:.3g} | {100 * value / total:.1f} % | {text} |")
    return "\n".join(rows) + "\n"


def timing_markdown(attrs: Mapping) -> str:
    """The solve stage's timing (``run_samples`` attrs) as Markdown: the headline figures
    and, when samples were solved, the breakdown of the core time outside simulate()."""
    rows = ["| quantity | value | unit |", "| :-- | --: | :-- |"]
    for key, text, unit in TIMING_FIELDS:
        if key in attrs:
            value = float(attrs[key])
            rows.append(f"| {text} | {value:.4g} | {unit} |")
    text = "\n".join(rows) + "\n"
    if any(k.startswith("overhead_") for k in attrs):
        text += "\nCore time (worker slots × wall time) outside simulate(), by part:\n\n" + overhead_markdown(
            attrs
        )
    return text
