"""Time integration of the coupled vehicle–bridge equations and recovery of the responses.

* :mod:`~bridgevbi.solve.newmark`: Newmark's parameters and integration constants;
* :mod:`~bridgevbi.solve.problem`: :class:`Problem` (what a solver reads) and
  :class:`SolverResult` (what it returns);
* :mod:`~bridgevbi.solve.kernels`: the compiled (numba) time-stepping loops;
* :mod:`~bridgevbi.solve.solvers`: the solvers by name (:data:`SOLVERS`);
* :mod:`~bridgevbi.solve.recovery`: bridge responses at the stations (mode acceleration)
  and the dynamic amplification factor;
* :mod:`~bridgevbi.solve.checks`: checks of an event before it is solved (stability, time
  resolution, memory, plausibility).
"""

from bridgevbi._lazy import lazy_exports

__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "NewmarkParameters": ".newmark",
        "Problem": ".problem",
        "SOLVERS": ".solvers",
        "SolverResult": ".problem",
    },
)
