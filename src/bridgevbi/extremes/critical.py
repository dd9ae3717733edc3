"""The critical events of a block of traffic: static peaks per event, the k largest, and
the dynamic block maximum from the coupled solves of those alone (issue 12 §2).

A block of traffic (a day) is cut into multiple-presence events, each starting and ending
with an empty deck (:func:`bridgevbi.traffic.events.cut_events`), so that an event's
response is the stream's own over the event's window.  Solving every event with the
coupled engine would cost years of computing for years of traffic; the block maximum of a
dynamic effect comes from its heaviest static events, whose dynamic amplification is
small and steady, not from light ones with a large DAF on a small effect.  So each block's
events are ranked by their static peak (:func:`event_peaks`, one static sweep of the block
through the influence lines, :mod:`bridgevbi.extremes.static`), the k largest of each
station are solved (:func:`critical_events`), and the dynamic block maximum is the largest
dynamic effect among them (:func:`dynamic_block_maximum`).  That k is enough is checked by
solving more: the maximum must not change (``tests/test_critical_events.py``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from bridgevbi.extremes.static import Crossings, InfluenceTables, static_history

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def event_peaks(table: pd.DataFrame, summary: pd.DataFrame, tables: InfluenceTables, dt: float) -> FloatArray:
    """Each event's static peak at the stations: the effect of largest magnitude, signed.

    Parameters
    ----------
    table : DataFrame
        The block's traffic table (stream times, :mod:`bridgevbi.traffic.table`).
    summary : DataFrame
        :func:`~bridgevbi.traffic.events.cut_events`'s event summary of ``table``
        (``start_time_s``, ``duration_s``: first deck entry and its span to the last exit).
    tables : InfluenceTables
        The response's influence lines at the stations, one row per lane.
    dt : float
        Grid step [s] of the static sweep.

    Returns
    -------
    ndarray (n_events, n_st)
        In the influence lines' unit times N.
    """
    crossings = Crossings.from_table(table)
    start = summary["start_time_s"].to_numpy(float)
    end = start + summary["duration_s"].to_numpy(float)
    t0 = float(np.floor(start.min() / dt) * dt) if start.size else 0.0
    n_steps = int(np.ceil((end.max() - t0) / dt)) + 2 if start.size else 1
    history = static_history(crossings, tables, t0, dt, n_steps)
    return window_peaks(history, t0, dt, start, end)


def window_peaks(history: FloatArray, t0: float, dt: float, start: FloatArray, end: FloatArray) -> FloatArray:
    """The effect of largest magnitude, signed, of a static history (n_steps, n_st) on the
    grid t0 + k dt [s] within each window [start, end] [s] (one step either side, so that
    a window shorter than a step still holds one)."""
    n_steps = history.shape[0]
    k0 = np.clip(np.floor((start - t0) / dt).astype(np.int64), 0, n_steps - 1)
    k1 = np.clip(np.ceil((end - t0) / dt).astype(np.int64) + 1, 1, n_steps)
    out = np.zeros((start.size, history.shape[1]))
    for e in range(start.size):
        window = history[k0[e] : k1[e]]
        k = np.argmax(np.abs(window), axis=0)
        out[e] = window[k, np.arange(window.shape[1])]
    return out


def critical_events(peaks: FloatArray, k: int) -> IntArray:
    """The events to solve: the union over the stations of the ``k`` with the largest
    static peak magnitude (rows of ``peaks``), in decreasing order of their largest peak
    ratio to the station's largest."""
    peaks = np.abs(np.asarray(peaks, float))
    if peaks.ndim != 2 or k < 1:
        raise ValueError("peaks: expected (n_events, n_st); k: at least 1")
    k = min(int(k), peaks.shape[0])
    chosen: set[int] = set()
    for j in range(peaks.shape[1]):
        chosen.update(np.argsort(-peaks[:, j], kind="stable")[:k].tolist())
    rows = np.array(sorted(chosen), dtype=np.int64)
    score = (peaks[rows] / np.maximum(peaks.max(axis=0), np.finfo(float).tiny)).max(axis=1)
    return rows[np.argsort(-score, kind="stable")]


def dynamic_block_maximum(dynamic_peaks: FloatArray) -> FloatArray:
    """The block's dynamic maximum per station from its solved events' peak dynamic
    effects (n_solved, n_st), signed as the largest magnitude."""
    values = np.asarray(dynamic_peaks, float)
    k = np.nanargmax(np.abs(values), axis=0)
    return np.asarray(values[k, np.arange(values.shape[1])], float)
