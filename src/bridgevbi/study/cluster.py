"""The dask cluster of a study's solve stage: a LocalCluster of one-thread workers, or a
client of an external scheduler, and the numba kernels warmed before the workers start.

dask and distributed are imported inside the functions that need them: they are heavy
(about 1 s) and only the solve stage with more than one worker uses them.

Each worker should run one thread with BLAS/OpenMP pinned to one thread:
:func:`connect` does so for its own ``LocalCluster``; for an external cluster start the
workers with ``--nthreads 1`` and ``OMP_NUM_THREADS=OPENBLAS_NUM_THREADS=MKL_NUM_THREADS=1``
in their environment.
"""

from __future__ import annotations

import ast
import logging
import multiprocessing
import os
import sys
from collections.abc import Callable
from types import FrameType

from bridgevbi.config.schema import schema_default
from bridgevbi.warmup import describe, warm_up

#: Environment of the workers of the LocalCluster: one BLAS/OpenMP thread per worker
#: process, because the workers already occupy every core and nested threading would
#: oversubscribe them (and could change floating-point reduction order).
PINNED_THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

#: dask settings of the LocalCluster's workers.
WORKER_CONFIG = {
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
    # Workers forked from a forkserver (started, single-threaded, inside worker_environ
    # with numpy already imported) instead of spawned: spawned workers made the cluster
    # stop take 0.5 s against 0.07 s, 2.3 % of the default study's solve time.  Plain fork
    # would also save the 0.65 s start, but forks the threaded parent (dask's event loop),
    # which is not safe.
    "distributed.worker.multiprocessing-method": "forkserver",
}


class worker_environ:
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


def connect(scheduler_address, n_workers: int):
    """A dask client and its LocalCluster (None for an external scheduler).

    Parameters
    ----------
    scheduler_address : str or None
        Address (``tcp://host:port``) or scheduler file of a running scheduler; None starts
        a LocalCluster of ``n_workers`` one-thread worker processes on the loopback.
    """
    # deferred: dask and distributed are heavy and only a multi-worker solve needs them
    import dask
    from distributed import Client, LocalCluster

    if scheduler_address is not None:
        address = str(scheduler_address)
        if os.path.isfile(address):
            return Client(scheduler_file=address, timeout="60s"), None
        return Client(address, timeout="60s"), None
    # loopback only, no dashboard: the cluster lives as long as this call
    with dask.config.set(WORKER_CONFIG), worker_environ():
        cluster = LocalCluster(
            n_workers=int(n_workers),
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            env=dict(PINNED_THREADS),
            silence_logs=logging.WARNING,
        )
    try:
        return Client(cluster), cluster
    except BaseException:
        cluster.close()
        raise


def close(client, cluster) -> None:
    """Close the client and, if it is ours, the LocalCluster: workers first, since a
    worker that outlives the scheduler logs heartbeat errors."""
    core_log = logging.getLogger("distributed.core")
    level = core_log.level
    core_log.setLevel(max(level, logging.WARNING))  # no "connection closed" lines
    try:
        if cluster is not None:
            try:
                client.retire_workers(close_workers=True)
            except Exception:
                pass
        client.close()
        if cluster is not None:
            cluster.close()
    finally:
        core_log.setLevel(level)


def kernel_methods(scenarios) -> tuple[str, ...]:
    """The kernels the scenarios use (``moving_force`` runs the coupled kernel)."""
    default = str(schema_default("scenario", "solver.method"))
    methods = {str((sc.get("solver") or {}).get("method", default)) for sc in scenarios}
    return tuple(sorted({"iterative" if m == "iterative" else "coupled" for m in methods}))


def warm_kernels(scenarios, say: Callable[[str], None]) -> None:
    """Compile (or load from numba's cache) the kernels the scenarios use, in the calling
    process, so that the workers load them instead of each compiling them in its first
    chunk (15-30 s on an empty cache)."""
    say("parent process: " + describe(warm_up(kernel_methods(scenarios))))


def reimporting_main() -> bool:
    """Whether this process is a multiprocessing child (spawned, or forked from a
    forkserver) that is importing the main script of its parent as ``__mp_main__``: a
    :func:`bridgevbi.study.run_samples` called there comes from the script's top level
    running again."""
    # multiprocessing's own flag for this bootstrapping phase (it refuses to start processes
    # then); a child's target function, run after it, may start a study of its own
    return bool(getattr(multiprocessing.current_process(), "_inheriting", False))


def unguarded_main_line() -> int | None:
    """The line of the main script's top-level statement through which this call came, if
    that statement is not inside an ``if __name__ == "__main__":`` block; None when it is,
    when the call does not come from a script's top level, or when the script cannot be read.

    The workers of a LocalCluster start from a fresh interpreter that imports the main
    script again (as ``__mp_main__``); a call at its unguarded top level would then run in
    every worker.
    """
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if main is None or not path or not os.path.isfile(path):
        return None
    frame: FrameType | None = sys._getframe(1)
    # the script's own top-level frame (code exec'd in its namespace has another file name)
    while frame is not None and not (
        frame.f_globals is vars(main)
        and frame.f_code.co_name == "<module>"
        and os.path.abspath(frame.f_code.co_filename) == os.path.abspath(path)
    ):
        frame = frame.f_back
    if frame is None:
        return None
    line = frame.f_lineno
    try:
        with open(path, encoding="utf-8") as fh:
            tree = ast.parse(fh.read(), filename=path)
    except (OSError, SyntaxError, ValueError, UnicodeDecodeError):
        return None
    return None if _guarded(tree.body, line) else line


def _guarded(body: list, line: int) -> bool:
    """Whether ``line`` lies inside an ``if __name__ == "__main__":`` among ``body``'s
    statements (or nested compound statements)."""
    for stmt in body:
        if not stmt.lineno <= line <= (stmt.end_lineno or stmt.lineno):
            continue
        if isinstance(stmt, ast.If) and _is_main_test(stmt.test):
            return any(s.lineno <= line <= (s.end_lineno or s.lineno) for s in stmt.body)
        for name in ("body", "orelse", "finalbody", "handlers"):
            inner = getattr(stmt, name, None)
            if isinstance(inner, list) and inner and _guarded(inner, line):
                return True
        return False
    return False


def _is_main_test(test) -> bool:
    if not (isinstance(test, ast.Compare) and len(test.ops) == 1 and isinstance(test.ops[0], ast.Eq)):
        return False
    sides = [test.left, test.comparators[0]]
    names = [s.id for s in sides if isinstance(s, ast.Name)]
    values = [s.value for s in sides if isinstance(s, ast.Constant)]
    return names == ["__name__"] and values == ["__main__"]
