"""Package namespaces whose names load on first use (PEP 562 module ``__getattr__``).

A workflow job imports one module (say :mod:`bridgevbi.traffic.table`); Python first runs
the ``__init__`` of every package on the way.  If those imported their submodules
eagerly, each job would pay for numba, matplotlib, scipy.interpolate and xarray whether it
used them or not (``import bridgevbi.traffic.events`` took 2.3 CPU-s that way, 1.0 now).
Each package ``__init__`` therefore lists where its public names live and lets this module
import them when first asked for.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, exports: dict[str, str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` for ``package`` from ``{name: module}``.

    ``module`` is absolute (``bridgevbi.road.profile``) or relative to the package
    (``.profile``).  A name, once loaded, is stored in the package's namespace.
    """
    names = sorted(exports)

    def __getattr__(name: str) -> Any:
        try:
            where = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        module = importlib.import_module(where if not where.startswith(".") else package + where)
        value = getattr(module, name)
        setattr(importlib.import_module(package), name, value)
        return value

    def __dir__() -> list[str]:
        return names

    return __getattr__, __dir__, names
