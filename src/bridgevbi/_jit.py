"""The numba options every compiled loop of the package uses.

``cache=True``: compiled once per machine and loaded from ``__pycache__`` in every later
process (:mod:`bridgevbi.warmup`); ``nogil=True``: a thread may run a loop while another
holds the interpreter; ``fastmath=False``: additions in the order written, so results do not
depend on the compiler's reassociation.  A TypedDict, so that mypy checks ``njit(**JIT)``
against numba's own signature of ``njit``.
"""

from typing import TypedDict


class JitOptions(TypedDict):
    """Keyword options of ``numba.njit``."""

    cache: bool
    nogil: bool
    fastmath: bool


JIT: JitOptions = {"cache": True, "nogil": True, "fastmath": False}
