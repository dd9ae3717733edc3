"""One in-process cache for values read from files, keyed by the file's identity.

A study reads the same modal file, road realizations, measured profile or vehicle database
for every one of its hundreds of events.  :func:`file_cached` keeps what a reader returns,
keyed by the file's path, modification time [ns] and size [bytes], so an edited
file is read again while an unchanged one is read once per process.  Arrays in the cached
value are made read-only, because every caller shares them: a caller that needs to change
one takes a copy.
"""

from __future__ import annotations

import dataclasses
import functools
import os
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


def freeze(value: Any) -> Any:
    """``value`` with every numpy array inside it (tuples, lists, dicts, frozen dataclasses)
    flagged read-only, in place; returns ``value``."""
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, (tuple, list)):
        for v in value:
            freeze(v)
    elif isinstance(value, dict):
        for v in value.values():
            freeze(v)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            freeze(getattr(value, f.name))
    return value


def file_cached(maxsize: int = 16) -> Callable[[Callable[..., T]], Callable[..., T]]:
    """Decorator: cache ``read(path, *args)`` on ``(path, mtime, size, *args)``.

    ``args`` must be hashable.  The reader gets the path as the caller wrote it, so its
    messages name that file; ``cache_clear`` and ``cache_info`` are those of
    :func:`functools.lru_cache`.  A missing file raises :class:`OSError` before ``read``.
    """
    def decorate(read: Callable[..., T]) -> Callable[..., T]:
        @functools.lru_cache(maxsize=maxsize)
        def cached(path: str, mtime_ns: int, size: int, *args: Any) -> T:
            return freeze(read(path, *args))

        @functools.wraps(read)
        def wrapper(path: str | os.PathLike[str], *args: Any) -> T:
            st = os.stat(path)
            return cached(os.fspath(path), st.st_mtime_ns, st.st_size, *args)

        wrapper.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
        wrapper.cache_info = cached.cache_info  # type: ignore[attr-defined]
        return wrapper
    return decorate
