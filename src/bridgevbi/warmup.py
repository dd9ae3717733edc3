"""Compile the numba kernels once per machine and load them from the cache everywhere else.

The time-stepping kernels (:mod:`bridgevbi.solve.kernels`) are compiled by numba with
``cache=True``: the first process on a machine that calls a kernel compiles it (15–30 s) and
writes the machine code to numba's cache (``__pycache__`` beside the source, or numba's
user-wide cache when the installed package is read-only, or ``$NUMBA_CACHE_DIR``); every
later process loads it in a fraction of a second.  Without a warm-up, the worker processes of
a study that start on an empty cache all compile at once, each spending its first chunk on it.

:func:`warm_up` runs one tiny event through each kernel, so that the cache holds exactly the
versions a study and a single event use (:func:`bridgevbi.solve.solvers.kernel_inputs` gives
them one argument type: a :class:`~bridgevbi.solve.kernels.KernelInputs` of read-only
arrays).  The study's solve stage calls it once before it starts its workers; ``bridgevbi
warmup`` does the same from the command line (run it once on each machine of an external
dask cluster), and ``dask worker --preload bridgevbi.warmup`` runs it at worker start
(:func:`dask_setup`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # numba, for the types only: the import is deferred below
    from numba.core.dispatcher import Dispatcher

    from bridgevbi.solve.kernels import Histories

#: A 10 m simply supported beam with 2 modes under a quarter-car: the smallest event that
#: passes through every branch of the kernels' argument types (vehicle DOFs, contacts, road).
_TINY_EVENT: dict[str, Any] = {
    "name": "numba warm-up",
    "bridge": {
        "spans": [10.0],
        "flexural_rigidity": 1.0e9,
        "mass_per_length": 5.0e3,
        "modes": 2,
        "element_length": 0.5,
    },
    "vehicles": [
        {
            "model": "quarter_car",
            "speed": 20.0,
            "position": -2.0,
            "parameters": {
                "sprung_mass": 1000.0,
                "unsprung_mass": 100.0,
                "suspension_stiffness": 4.0e4,
                "suspension_damping": 2.0e3,
                "tyre_stiffness": 4.0e5,
                "tyre_damping": 0.0,
            },
        }
    ],
    "road": {"approach_length": 2.0, "roughness": "A"},
    "solver": {"time_step": 0.01},
    "output": {"vehicle_response": False},
}

#: The kernels a study or a single event calls, by solver method.
KERNEL_METHODS = ("coupled", "iterative")


def kernels() -> dict[str, Dispatcher[Callable[..., Histories]]]:
    """The compiled entry points, ``{method: numba dispatcher}``."""
    from bridgevbi.solve import kernels as _kernels  # deferred: numba

    return {"coupled": _kernels._coupled_kernel, "iterative": _kernels._iterative_kernel}


def cache_state() -> dict[str, dict[str, int]]:
    """What this process has done with each kernel so far.

    Returns
    -------
    dict
        ``{method: {"loaded": n, "compiled": n}}``: versions loaded from numba's cache and
        versions compiled in this process (numba's dispatcher statistics).
    """
    state: dict[str, dict[str, int]] = {}
    for method, dispatcher in kernels().items():
        stats = dispatcher.stats
        state[method] = {
            "loaded": int(sum(stats.cache_hits.values())),
            "compiled": int(sum(stats.cache_misses.values())),
        }
    return state


def warm_up(methods: Sequence[str] = KERNEL_METHODS) -> dict[str, Any]:
    """Run a tiny event through each kernel: compile it into numba's cache, or load it.

    Parameters
    ----------
    methods : sequence of str
        Solver methods whose kernels are warmed (``moving_force`` uses the coupled kernel).

    Returns
    -------
    dict
        :func:`cache_state` after the warm-up, with ``seconds`` [s] the time it took.
    """
    from bridgevbi.simulation import simulate  # deferred: numba, xarray
    from bridgevbi.solve.superposition import HERMITE, LINEAR, add_influence  # deferred: numba

    t0 = time.perf_counter()
    for method in methods:
        event = {**_TINY_EVENT, "solver": {**_TINY_EVENT["solver"], "method": method}}
        simulate(event, rng=np.random.default_rng(0))
    # the study's recovery (bridgevbi.study.lean) sums influence lines in a compiled loop
    # that a single event does not call: with and without its static part
    x, one, row, grid = np.array([0.0, 1.0]), np.ones(1), np.ones((1, 1)), np.ones((2, 1))
    for kind in (HERMITE, LINEAR):
        add_influence(kind, x, grid, grid, 0.5 * one, one, one, row.copy(), row.copy(), True)
        add_influence(kind, x, grid, grid, 0.5 * one, one, np.zeros(0), row.copy(), np.zeros((0, 0)), False)
    return {**cache_state(), "seconds": time.perf_counter() - t0}


def describe(state: Mapping[str, Any]) -> str:
    """One line: which kernels were loaded from the cache and which were compiled."""
    parts = []
    for method in KERNEL_METHODS:
        s = state.get(method, {})
        parts.append(f"{method}: {s.get('loaded', 0)} loaded from cache, {s.get('compiled', 0)} compiled")
    seconds = state.get("seconds")
    tail = f" in {seconds:.1f} s" if seconds is not None else ""
    return "numba kernels " + "; ".join(parts) + tail


def dask_setup(worker: object = None) -> None:  # the worker argument: the signature dask's --preload expects
    """``dask worker --preload bridgevbi.warmup``: warm the kernels when a worker starts."""
    warm_up()
