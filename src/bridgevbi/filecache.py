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
from collections.abc import Callable, Hashable
from typing import Any, Protocol, TypeVar, cast

import numpy as np

T = TypeVar("T")
T_co = TypeVar("T_co", covariant=True)


class CachedReader(Protocol[T_co]):
    """What :func:`file_cached` makes of a reader: called as the reader was, with the
    controls of its :func:`functools.lru_cache`."""

    cache_clear: Callable[[], None]
    cache_info: Callable[[], functools._CacheInfo]

    def __call__(self, path: str | os.PathLike[str], *args: Hashable) -> T_co: ...


def freeze(value: T) -> T:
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


def file_cached(maxsize: int = 16) -> Callable[[Callable[..., T]], CachedReader[T]]:
    """Decorator: cache ``read(path, *args)`` on ``(path, mtime, size, *args)``.

    ``args`` must be hashable.  The reader gets the path as the caller wrote it (as a
    string, ``os.fspath``), so its messages name that file; ``cache_clear`` and
    ``cache_info`` are those of :func:`functools.lru_cache`.  A missing file raises
    :class:`OSError` (:class:`FileNotFoundError`) before ``read``; an exception of ``read``
    is not cached.
    """

    def decorate(read: Callable[..., T]) -> CachedReader[T]:
        @functools.lru_cache(maxsize=maxsize)
        def cached(path: str, mtime_ns: int, size: int, *args: Any) -> T:
            value = read(path, *args)
            freeze(value)
            return value

        @functools.wraps(read)
        def wrapper(path: str | os.PathLike[str], *args: Hashable) -> T:
            st = os.stat(path)
            return cached(os.fspath(path), st.st_mtime_ns, st.st_size, *args)

        # the wrapper is given the cache's controls here, which is what makes it a CachedReader
        reader = cast("CachedReader[T]", wrapper)
        reader.cache_clear = cached.cache_clear
        reader.cache_info = cached.cache_info
        return reader

    return decorate
