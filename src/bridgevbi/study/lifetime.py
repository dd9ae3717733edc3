"""The lifetime stages of a study (issue 12): a long traffic record through each bridge's
influence lines, its critical and fatigue events solved with the coupled engine, and the
extreme-value and fatigue statistics of both (:mod:`bridgevbi.extremes.lifetime`).

lifetime_static (per bridge)  →  lifetime_dynamic (per bridge, dask)  →  extremes (tables, figures)

* :func:`lifetime_static_stage`: block by block (``lifetime.block_days``, a day by default)
  the study's ``lifetime.traffic`` sampler draws ``block_days`` × 86 400 s of traffic
  (block b seeded from the study seed, spawn key (3, b): the same record crosses every
  bridge), and the static pass keeps the block maxima, the largest event peaks, the
  critical and fatigue events and the static fatigue damage
  (``results/<study>/extremes/<bridge>/static.nc`` and ``events.parquet``);
* :func:`lifetime_dynamic_stage`: the kept events × ``lifetime.road_classes`` solved by
  :func:`bridgevbi.study.runner.run_samples` (resumable chunks, dask on the granted cores),
  each sample on a road surface of its own (``dynamic.nc``);
* :func:`extremes_stage`: per bridge the statistics (``extremes/<bridge>.nc``) and the
  study tables ``extremes.{csv,md}`` and ``fatigue.{csv,md}``;
* :func:`extremes_figures_stage`: return levels, QQ, mean residual life and the dynamic
  against static block maxima, per bridge.

A "day" is ``86 400 s`` of the sampler's stream (its gaps and speeds set the daily flow,
which the static file records as ``vehicles_per_day``); a year is ``days_per_year`` such
blocks.  Magnitudes: the largest in either sense (module docstring of
:mod:`bridgevbi.extremes.lifetime`).
"""

from __future__ import annotations

import json
import logging
import multiprocessing
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from bridgevbi.bridge.modal_import import load_modal_file
from bridgevbi.errors import ScenarioError
from bridgevbi.extremes import lifetime as lt
from bridgevbi.extremes.evt import fit_gev
from bridgevbi.extremes.fatigue import SNCurve
from bridgevbi.extremes.static import InfluenceTables
from bridgevbi.io import write_netcdf_atomic
from bridgevbi.simulation import default_stations
from bridgevbi.study.config import (
    fatigue_settings,
    lifetime_bridge_entry,
    lifetime_settings,
    n_lifetime_blocks,
)
from bridgevbi.study.pipeline import sample_bridge_section, sample_output_section, study_lanes
from bridgevbi.study.runner import run_samples
from bridgevbi.study.seeds import (
    LIFETIME,
    lifetime_block_seed,
    lifetime_draw_rng,
    lifetime_solve_root,
    lifetime_statistics_rng,
)
from bridgevbi.study.tables import write_table
from bridgevbi.traffic.events import events_to_scenarios
from bridgevbi.traffic.sampler import sample_traffic
from bridgevbi.traffic.table import read_frame, read_table, write_frame

DAY = 86400.0


def block_sampler(sampler: dict, block_seconds: float) -> dict:
    """The sampler config of one block: the entry's, with its vehicle counts replaced by
    the block's duration."""
    cfg = json.loads(json.dumps(sampler))
    cfg.pop("method", None)
    cfg.pop("n_vehicles", None)
    cfg["duration"] = float(block_seconds)
    for lane in cfg.get("lanes") or []:
        lane.pop("n_vehicles", None)
        lane.pop("duration", None)
    return cfg


def _lifetime_bridge(config: dict, bridge: dict, modal_path, record=None):
    """The modal model with a lane per study lane (and per lane of a WIM ``record``), its
    stations and the number of lanes."""

    model = load_modal_file(str(Path(modal_path).resolve()), key=f"bridges[{bridge['name']}]")
    if model.is_spatial:
        raise ScenarioError(f"bridges[{bridge['name']}]", "the lifetime stages take beams only")
    with xr.open_dataset(modal_path) as ds:
        spans = [float(s) for s in str(ds.attrs.get("spans_m", "")).split(",") if s]
    stations = np.asarray(bridge.get("stations") or default_stations(model, spans or None), float)
    n_lanes = study_lanes(config)
    if record is not None and len(record):
        n_lanes = max(n_lanes, int(record["lane"].max()) + 1)
    if model.n_lanes < n_lanes:
        model = model.with_lanes(n_lanes)
    return model, stations, n_lanes


def _block_traffic(settings: dict, study_seed: int, block: int, record, start: float):
    """Block ``block``'s traffic: drawn by the sampler from its own seed, or the WIM
    record's vehicles entering in [start + b T, start + (b + 1) T) (its own times: the
    events and the static sweep do not depend on where the block starts)."""
    seconds = float(settings["block_days"]) * DAY
    if record is not None:
        t = record["entry_time_s"].to_numpy(float)
        rows = (t >= start + block * seconds) & (t < start + (block + 1) * seconds)
        part = record[rows].reset_index(drop=True)
        part.attrs = dict(record.attrs)
        return part
    try:
        return sample_traffic(
            block_sampler(settings["sampler"], seconds), seed=lifetime_block_seed(study_seed, block)
        )
    except ScenarioError as exc:
        raise ScenarioError(f"traffic[{settings['traffic']}].sampler.{exc.key}", exc.message) from None


def wim_blocks(settings: dict, record) -> tuple[int, float]:
    """Whole blocks of a WIM record within ``duration_days`` of its first vehicle, and
    that first entry time [s]; refuses a record of fewer than 10 blocks."""
    seconds = float(settings["block_days"]) * DAY
    t = record["entry_time_s"].to_numpy(float)
    start = float(t.min()) if t.size else 0.0
    span = min(float(t.max()) - start if t.size else 0.0, float(settings["duration_days"]) * DAY)
    n = int(np.floor(span / seconds + 1e-9))
    if n < 10:
        raise ScenarioError(
            "lifetime.block_days",
            f"the WIM record {settings['traffic']!r} spans {span / DAY:.3g} days: {n} whole blocks of "
            f"{settings['block_days']:g} days, and the GEV fit needs at least 10 (shorter blocks?)",
        )
    return n, start


def _block_pass(config: dict, bridge_name: str, modal_path, blocks: list[int], record_path=None) -> list:
    """The static pass of ``blocks`` of the record (a worker's share; each block is
    seeded by its own number, so the result does not depend on how blocks are shared)."""

    settings = lifetime_settings(config)
    _, bridge = lifetime_bridge_entry(config, bridge_name)
    record = read_table(record_path) if record_path is not None else None
    model, stations, n_lanes = _lifetime_bridge(config, bridge, modal_path, record)
    fatigue = fatigue_settings(config, bridge, stations)
    curve = SNCurve(**fatigue["curve"]) if fatigue else None
    scale = np.asarray(fatigue["stress_per_moment"]) if fatigue else None
    tables = {r: InfluenceTables.from_bridge(model, r, stations, n_lanes) for r in lt.RESPONSES}
    start = wim_blocks(settings, record)[1] if record is not None else 0.0
    out = []
    for b in blocks:
        table = _block_traffic(settings, config["seed"], b, record, start)
        if len(table) == 0:
            raise ScenarioError(
                "lifetime.block_days",
                f"block {b} of the record has no vehicles: a block must hold traffic for its maximum "
                f"to mean anything (longer blocks, or a denser {settings['traffic']!r} stream)",
            )
        out.append(
            lt.static_block(
                table,
                model.length,
                tables,
                float(settings["time_step"]),
                lead_in_length=float(config["lead_in_length"]),
                critical_per_block=int(settings["critical_events_per_block"]),
                top=int(settings["top_events_per_block"]),
                fatigue_draws=int(settings["fatigue_events_per_block"]) if fatigue else 0,
                rng=lifetime_draw_rng(config["seed"], b),
                curve=curve,
                stress_per_moment=scale,
            )
        )
    return out


def _all_blocks(config: dict, bridge_name: str, modal_path, n_blocks: int, n_workers: int, record_path=None):
    """Every block's static pass, in block order: in this process, or shared among
    ``n_workers`` processes in contiguous runs (forkserver: the parent holds no state a
    fork should copy)."""
    if n_workers <= 1 or n_blocks < 2 * n_workers:
        yield from _block_pass(config, bridge_name, modal_path, list(range(n_blocks)), record_path)
        return

    # runs of about 10 blocks: a worker's results reach the parent as they are done
    runs = [list(r) for r in np.array_split(np.arange(n_blocks), max(n_workers, n_blocks // 10))]
    context = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=n_workers, mp_context=context) as pool:
        jobs = [(config, bridge_name, str(modal_path), r, record_path) for r in runs]
        for part in pool.map(_block_pass, *zip(*jobs)):
            yield from part


def lifetime_static_stage(
    config: dict,
    bridge_name: str,
    modal_path,
    output,
    events_output,
    summary_output,
    n_workers: int = 1,
    traffic_path=None,
) -> Path:
    """The static pass of the lifetime record on one bridge (module docstring), on
    ``n_workers`` processes.

    Writes ``output`` (NetCDF: block maxima, kept event peaks, static damage per block),
    ``events_output`` (Parquet: the vehicles of the critical and fatigue events, their
    ``event_id`` numbered over the record, with ``block``) and ``summary_output`` (CSV:
    one row per kept event, its block, whether it is critical and its fatigue draws).
    ``traffic_path``: the traffic stage's table of a WIM ``lifetime.traffic`` entry, whose
    days are the blocks."""

    settings = lifetime_settings(config)
    _, bridge = lifetime_bridge_entry(config, bridge_name)
    model, stations, _ = _lifetime_bridge(config, bridge, modal_path)
    fatigue = fatigue_settings(config, bridge, stations)
    responses = list(lt.RESPONSES)
    if settings["wim"]:
        if traffic_path is None:
            raise ScenarioError("lifetime.traffic", "a WIM record needs the traffic stage's table")
        n_blocks = wim_blocks(settings, read_table(traffic_path))[0]
    else:
        n_blocks, traffic_path = n_lifetime_blocks(settings), None
    seconds = float(settings["block_days"]) * DAY
    top = int(settings["top_events_per_block"])
    n_st = stations.size
    maxima = np.zeros((n_blocks, len(responses), n_st))
    maxima_event = np.zeros((n_blocks, len(responses), n_st), np.int64)
    top_peaks = np.full((n_blocks, top, len(responses), n_st), np.nan)
    damage = np.full((n_blocks, n_st), np.nan)
    n_vehicles = np.zeros(n_blocks, np.int64)
    n_events = np.zeros(n_blocks, np.int64)
    kept_vehicles, kept_events = [], []
    offset = 0
    for b, res in enumerate(
        _all_blocks(config, bridge_name, modal_path, n_blocks, int(n_workers), traffic_path)
    ):
        maxima[b], maxima_event[b] = res.maxima, res.maxima_event + offset
        top_peaks[b] = np.moveaxis(res.top_peaks, 0, 1)
        damage[b] = res.static_damage
        n_vehicles[b], n_events[b] = res.n_vehicles, res.n_events
        ids = res.summary["event_id"].to_numpy()
        critical_ids = set(res.critical.tolist())
        draws = (
            pd.Series(res.fatigue_events).value_counts() if res.fatigue_events.size else pd.Series(dtype=int)
        )
        probability = dict(zip(res.fatigue_events.tolist(), res.fatigue_probability.tolist()))
        events = pd.DataFrame(
            {
                "event_id": ids + offset,
                "block": b,
                "block_event": ids,
                "critical": [int(i in critical_ids) for i in ids],
                "fatigue_draws": [int(draws.get(i, 0)) for i in ids],
                "fatigue_probability": [float(probability.get(i, np.nan)) for i in ids],
                "n_vehicles": res.summary["n_vehicles"].to_numpy(),
                "event_type": res.summary["event_type"].to_numpy(),
            }
        )
        vehicles = res.vehicles.copy()
        vehicles["event_id"] = vehicles["event_id"] + offset
        if not settings["wim"]:  # a sampled block numbers its vehicles from 0; a WIM record over the record
            vehicles["vehicle_id"] = vehicles["vehicle_id"] + int(n_vehicles[:b].sum())
        vehicles["block"] = b
        kept_vehicles.append(vehicles)
        kept_events.append(events)
        offset += res.n_events
        if b % max(1, n_blocks // 10) == 0:
            logging.info(
                "block %d/%d: %d vehicles, %d events, %d critical, %d fatigue draws",
                b + 1,
                n_blocks,
                res.n_vehicles,
                res.n_events,
                res.critical.size,
                res.fatigue_events.size,
            )
    block = np.arange(n_blocks)
    coords = {
        "block": ("block", block, {"long_name": "block of the lifetime record", "units": "1"}),
        "response": ("response", responses),
        "station": ("station", stations, {"units": "m", "long_name": "output station along the deck"}),
        "rank": ("rank", np.arange(1, top + 1), {"long_name": "rank of the event peak in its block"}),
    }
    unit = {"bending_moment": "N m", "displacement": "m"}
    ds = xr.Dataset(
        {
            "block_maximum": (
                ("block", "response", "station"),
                maxima,
                {
                    "long_name": "static block maximum: the effect of largest magnitude, signed "
                    "(moment sagging positive, displacement upward positive)",
                    "units": "N m (bending_moment), m (displacement)",
                },
            ),
            "block_maximum_event": (
                ("block", "response", "station"),
                maxima_event,
                {"long_name": "event_id (over the record) of the block maximum"},
            ),
            "top_event_peaks": (
                ("block", "rank", "response", "station"),
                top_peaks,
                {
                    "long_name": "magnitudes of the block's largest static event peaks, decreasing",
                    "units": "N m (bending_moment), m (displacement)",
                },
            ),
            "static_fatigue_damage": (
                ("block", "station"),
                damage,
                {"units": "1", "long_name": "Miner damage of the block's static moment history"},
            ),
            "n_vehicles": ("block", n_vehicles, {"units": "1"}),
            "n_events": (
                "block",
                n_events,
                {"units": "1", "long_name": "multiple-presence events of the block"},
            ),
        },
        coords=coords,
        attrs={
            "title": "bridgevbi lifetime static pass",
            "bridge_name": bridge_name,
            "block_s": seconds,
            "days_per_year": float(settings["days_per_year"]),
            "block_days": float(settings["block_days"]),
            "time_step_s": float(settings["time_step"]),
            "traffic": settings["traffic"],
            "vehicles_per_day": float(n_vehicles.sum() / (n_blocks * settings["block_days"])),
            "seed_rule": (
                f"block b: the WIM record's vehicles entering in its b-th {seconds:g} s; "
                if settings["wim"]
                else ""
            )
            + "block b's traffic (a sampled record): sample_traffic(seed=the first 32-bit word of "
            f"SeedSequence(study_seed, spawn_key={LIFETIME.spawn_key} + (b,))); its fatigue draws: "
            "default_rng(SeedSequence(study_seed, spawn_key=(3, b, 1)))",
            "units": json.dumps(unit),
            "fatigue_curve": json.dumps(fatigue["curve"]) if fatigue else "",
        },
    )
    all_vehicles = pd.concat(kept_vehicles, ignore_index=True)
    all_vehicles.attrs = {
        "bridge_length_m": float(model.length),
        "lead_in_length_m": float(config["lead_in_length"]),
    }
    write_frame(pd.concat(kept_events, ignore_index=True), summary_output)
    write_frame(all_vehicles, events_output)
    logging.info(
        "%d blocks, %d vehicles (%.0f a day), %d events, %d kept for the dynamic solves",
        n_blocks,
        n_vehicles.sum(),
        ds.attrs["vehicles_per_day"],
        n_events.sum(),
        sum(len(e) for e in kept_events),
    )
    return write_netcdf_atomic(ds, output)


def lifetime_dynamic_stage(
    config: dict,
    bridge_name: str,
    static_path,
    events_path,
    summary_path,
    modal_path,
    output,
    chunk_dir,
    n_workers: int = 1,
    scheduler_address=None,
    log=None,
) -> Path:
    """Solve the kept events of one bridge's lifetime record with the coupled engine on
    each of ``lifetime.road_classes`` and write their summaries (``output``, NetCDF, the
    samples of :func:`bridgevbi.study.runner.run_samples` with ``block``, ``event_id``,
    ``critical``, ``fatigue_draws`` and ``fatigue_probability``; with ``fatigue`` keys each
    sample's Miner damage, dynamic and static).

    Every sample crosses a road surface of its own, generated in the solve from its seed
    (spawn key (4, k, i), :func:`bridgevbi.study.seeds.lifetime_solve_root`): the study's
    stored realizations are as many as its Monte Carlo events, and thousands of kept
    events cycling through them would make the block maxima share surfaces, their
    intervals too narrow and the results depend on ``events_per_bridge``."""
    settings = lifetime_settings(config)
    index, bridge = lifetime_bridge_entry(config, bridge_name)
    vehicles = read_frame(events_path)
    events = read_frame(summary_path).set_index("event_id")
    bridge_section = sample_bridge_section(bridge, modal_path)
    output_section = sample_output_section(bridge)
    ids = sorted(vehicles["event_id"].unique())
    road: dict[str, Any] = {"approach_length": float(config["lead_in_length"])}
    if config.get("track_spacing") is not None:
        road["track_spacing"] = config["track_spacing"]
        if config.get("coherence") is not None:
            road["coherence"] = config["coherence"]
    per_class = {
        c: events_to_scenarios(
            vehicles, bridge_section, {**road, "roughness": c}, dict(config["solver"]), output_section
        )
        for c in settings["road_classes"]
    }
    scenarios, metadata = [], []
    for k, eid in enumerate(ids):
        row = events.loc[eid]
        for c in settings["road_classes"]:
            scenarios.append(per_class[c][k])
            metadata.append(
                {
                    "bridge": bridge_name,
                    "event_id": int(eid),
                    "block": int(row["block"]),
                    "road_class": c,
                    "critical": int(row["critical"]),
                    "fatigue_draws": int(row["fatigue_draws"]),
                    "fatigue_probability": float(row["fatigue_probability"]),
                }
            )
    with xr.open_dataset(static_path) as sds:
        stations = sds["station"].values.tolist()
    fatigue = fatigue_settings(config, bridge, stations)
    if fatigue is not None:
        fatigue = {
            "curve": fatigue["curve"],
            "stress_per_moment": [fatigue["stress_per_moment"]] * len(scenarios),
        }
    samples = run_samples(
        scenarios,
        chunk_dir,
        chunk_size=int(config["chunk_size"]),
        n_workers=n_workers,
        scheduler_address=scheduler_address,
        metadata=metadata,
        log=log,
        seed=lifetime_solve_root(config["seed"], index),
        input_files=[str(Path(modal_path).resolve())],
        fatigue=fatigue,
    )
    samples.attrs["bridge_name"] = bridge_name
    samples.attrs["title"] = "bridgevbi lifetime: the critical and fatigue events solved with dynamics"
    samples.attrs["seed_rule"] = (
        "road roughness of sample i: generated in the solve from "
        f"SeedSequence(study_seed, spawn_key=(4, {index}, i)) (bridgevbi.study.seeds.lifetime_solve_root)"
    )
    return write_netcdf_atomic(samples, output)


def _sense(maxima: np.ndarray) -> int:
    """+1 or −1: the sign of the larger of the block maxima's largest positive and negative
    values (sagging or hogging, upward or downward)."""
    return 1 if np.max(maxima, initial=0.0) >= -np.min(maxima, initial=0.0) else -1


def dynamic_block_maxima(samples: xr.Dataset, n_blocks: int, road_class: str, response: str) -> np.ndarray:
    """(n_blocks, n_st) the largest dynamic peak magnitude of each block's solved critical
    events on ``road_class`` (NaN for a block without one)."""
    peak = samples[f"peak_{response}"].values
    block = samples["block"].values.astype(int)
    use = (samples["road_class"].values.astype(str) == road_class) & (
        samples["critical"].values.astype(int) == 1
    )
    out = np.full((n_blocks, peak.shape[-1]), np.nan)
    for b in range(n_blocks):
        rows = use & (block == b)
        if rows.any():
            out[b] = np.nanmax(peak[rows], axis=0)
    return out


def winner_rank(samples: xr.Dataset, n_blocks: int, road_class: str, response: str) -> np.ndarray:
    """(n_blocks, n_st) the static rank (1 = the largest static peak at the station, by the
    engine's static response) among the block's solved critical events of the event that
    gives the dynamic block maximum (0 for a block without one).  A maximum often given by
    the k-th event says the (k + 1)-th, unsolved, would sometimes give it: k is short."""
    peak = samples[f"peak_{response}"].values
    static = samples[f"peak_static_{response}"].values
    block = samples["block"].values.astype(int)
    use = (samples["road_class"].values.astype(str) == road_class) & (
        samples["critical"].values.astype(int) == 1
    )
    out = np.zeros((n_blocks, peak.shape[-1]), np.int64)
    for b in range(n_blocks):
        rows = np.flatnonzero(use & (block == b))
        if rows.size == 0:
            continue
        for j in range(peak.shape[-1]):
            if not np.isfinite(peak[rows, j]).any():
                continue
            win = rows[np.nanargmax(peak[rows, j])]
            out[b, j] = 1 + int(np.sum(static[rows, j] > static[win, j]))
    return out


def bridge_extremes(static: xr.Dataset, dynamic: xr.Dataset, settings: dict, rng: np.random.Generator):
    """The statistics of one bridge's lifetime (module docstring of
    :mod:`bridgevbi.extremes.lifetime`).

    Returns
    -------
    stats : xarray.Dataset
        The block maxima (static and per road class), the fitted parameters, the return
        levels with their intervals and the dynamic ratio, and the fatigue figures.
    extremes, fatigue : DataFrame
        The rows of the study tables.
    """
    periods = [float(t) for t in settings["return_periods_years"]]
    n_blocks = static.sizes["block"]
    blocks_per_year = float(settings["days_per_year"]) / float(settings["block_days"])
    years = n_blocks / blocks_per_year
    es = lt.ExtremeSettings(
        blocks_per_year=blocks_per_year,
        return_periods=periods,
        threshold_quantile=float(settings["threshold_quantile"]),
        confidence=float(settings["confidence"]),
        bootstrap_samples=int(settings["bootstrap_samples"]),
    )
    classes = list(settings["road_classes"])
    cases = ["static"] + [f"dynamic {c}" for c in classes]
    responses = [str(r) for r in static["response"].values]
    stations = static["station"].values
    n_r, n_st, n_c, n_t = len(responses), stations.size, len(cases), len(periods)
    maxima = np.full((n_c, n_blocks, n_r, n_st), np.nan)
    params = np.full((n_c, 3, n_r, n_st), np.nan)
    level = np.full((n_c, n_t, n_r, n_st), np.nan)
    lower, upper = level.copy(), level.copy()
    ratio = np.full((len(classes), n_t, n_r, n_st), np.nan)
    ratio_lo, ratio_hi = ratio.copy(), ratio.copy()
    gpd = np.full((4, n_r, n_st), np.nan)  # threshold, scale, shape, exceedances a year
    gpd_level = np.full((3, n_t, n_r, n_st), np.nan)
    mean_daf = np.full((len(classes), n_r, n_st), np.nan)
    sense = np.zeros((n_r, n_st), np.int64)
    opposite = np.zeros((n_r, n_st))  # share of the static block maxima of the other sense
    last_rank = np.full((len(classes), n_r, n_st), np.nan)  # blocks won by the k-th or a lower event
    rows = []
    for i, r in enumerate(responses):
        for j in range(n_st):
            signed = static["block_maximum"].values[:, i, j]
            sense[i, j] = _sense(signed)
            maxima[0, :, i, j] = np.abs(signed)
            opposite[i, j] = float(np.mean(np.sign(signed) == -sense[i, j]))
            if opposite[i, j] > 0.05:
                logging.warning(
                    "%s at x = %g m: %.0f %% of the static block maxima are of the other sense; the "
                    "fits take the largest magnitude in either sense and mix the two there",
                    r,
                    float(stations[j]),
                    100 * opposite[i, j],
                )
        for k, c in enumerate(classes):
            maxima[k + 1, :, i, :] = dynamic_block_maxima(dynamic, n_blocks, c, r)
            ranks = winner_rank(dynamic, n_blocks, c, r)
            last_rank[k, i] = np.mean(ranks >= int(settings["critical_events_per_block"]), axis=0)
            use = (dynamic["road_class"].values.astype(str) == c) & (
                dynamic["critical"].values.astype(int) == 1
            )
            if use.any():
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)  # no DAF where the response vanishes
                    mean_daf[k, i] = np.nanmean(dynamic[f"daf_{r}"].values[use], axis=0)
        complete = lt.complete_above(static["top_event_peaks"].values[:, :, i, :])
        for j in range(n_st):
            if np.nanmax(maxima[0, :, i, j]) <= 1e-9 * np.nanmax(maxima[0, :, i, :]):
                continue  # the response vanishes here (a displacement over a support): no rows
            fits = {}
            for ci in range(n_c):
                got = lt.gev_levels(maxima[ci, :, i, j], es)
                fits[ci] = got
                if got["fit"] is not None:
                    params[ci, :, i, j] = (got["fit"].location, got["fit"].scale, got["fit"].shape)
                    level[ci, :, i, j], lower[ci, :, i, j], upper[ci, :, i, j] = (
                        got["level"],
                        got["lower"],
                        got["upper"],
                    )
            threshold = max(float(np.quantile(maxima[0, :, i, j], es.threshold_quantile)), float(complete[j]))
            pot = lt.gpd_levels(static["top_event_peaks"].values[:, :, i, j], threshold, years, es)
            if pot["fit"] is not None:
                gpd[:, i, j] = (threshold, pot["fit"].scale, pot["fit"].shape, pot["fit"].rate)
                gpd_level[:, :, i, j] = (pot["level"], pot["lower"], pot["upper"])
            for k in range(len(classes)):
                if fits[0]["fit"] is None or fits[k + 1]["fit"] is None:
                    continue
                ratio[k, :, i, j] = level[k + 1, :, i, j] / level[0, :, i, j]
                ratio_lo[k, :, i, j], ratio_hi[k, :, i, j] = lt.ratio_interval(
                    maxima[0, :, i, j], maxima[k + 1, :, i, j], es, rng
                )
            for ci, case in enumerate(cases):
                for ti, t in enumerate(periods):
                    row = {
                        "response": r,
                        "station_m": float(stations[j]),
                        "sense": int(sense[i, j]),
                        "case": case,
                        "n_blocks": int(np.sum(np.isfinite(maxima[ci, :, i, j]))),
                        "gev_location": params[ci, 0, i, j],
                        "gev_scale": params[ci, 1, i, j],
                        "gev_shape": params[ci, 2, i, j],
                        "return_period_years": t,
                        "return_level": level[ci, ti, i, j],
                        "return_level_lower": lower[ci, ti, i, j],
                        "return_level_upper": upper[ci, ti, i, j],
                        "largest_block_maximum": float(np.nanmax(maxima[ci, :, i, j]))
                        if np.isfinite(maxima[ci, :, i, j]).any()
                        else np.nan,
                        "opposite_sense_share": opposite[i, j],
                    }
                    if ci == 0:
                        row.update(
                            {
                                "gpd_threshold": gpd[0, i, j],
                                "gpd_scale": gpd[1, i, j],
                                "gpd_shape": gpd[2, i, j],
                                "gpd_exceedances_per_year": gpd[3, i, j],
                                "gpd_return_level": gpd_level[0, ti, i, j],
                                "gpd_return_level_lower": gpd_level[1, ti, i, j],
                                "gpd_return_level_upper": gpd_level[2, ti, i, j],
                            }
                        )
                    else:
                        k = ci - 1
                        row.update(
                            {
                                "dynamic_ratio": ratio[k, ti, i, j],
                                "dynamic_ratio_lower": ratio_lo[k, ti, i, j],
                                "dynamic_ratio_upper": ratio_hi[k, ti, i, j],
                                "mean_daf_critical_events": mean_daf[k, i, j],
                                "maximum_from_rank_k_share": last_rank[k, i, j],
                            }
                        )
                    rows.append(row)
    extremes = pd.DataFrame(rows)
    fatigue_rows, fatigue_vars = _fatigue(
        static,
        dynamic,
        classes,
        years,
        es.confidence,
        int(settings["bootstrap_samples"]),
        rng,
        int(settings["fatigue_events_per_block"]),
    )
    stats = xr.Dataset(
        {
            "block_maximum": (
                ("case", "block", "response", "station"),
                maxima,
                {
                    "long_name": "block maximum magnitude, the largest in either sense (static; dynamic: the "
                    "largest of the block's solved critical events)",
                    "units": "N m | m",
                },
            ),
            "sense": (
                ("response", "station"),
                sense,
                {"long_name": "+1 sagging / upward, -1 hogging / downward: the sign of the static extremes"},
            ),
            "gev_location": (("case", "response", "station"), params[:, 0]),
            "gev_scale": (("case", "response", "station"), params[:, 1]),
            "gev_shape": (
                ("case", "response", "station"),
                params[:, 2],
                {"long_name": "GEV shape xi (Coles' sign: > 0 heavy upper tail)"},
            ),
            "return_level": (("case", "return_period", "response", "station"), level),
            "return_level_lower": (("case", "return_period", "response", "station"), lower),
            "return_level_upper": (("case", "return_period", "response", "station"), upper),
            "dynamic_ratio": (
                ("road_class", "return_period", "response", "station"),
                ratio,
                {"long_name": "characteristic dynamic over characteristic static effect"},
            ),
            "dynamic_ratio_lower": (("road_class", "return_period", "response", "station"), ratio_lo),
            "dynamic_ratio_upper": (("road_class", "return_period", "response", "station"), ratio_hi),
            "gpd_threshold": (("response", "station"), gpd[0]),
            "gpd_scale": (("response", "station"), gpd[1]),
            "gpd_shape": (("response", "station"), gpd[2]),
            "gpd_exceedances_per_year": (("response", "station"), gpd[3], {"units": "1/year"}),
            "gpd_return_level": (("return_period", "response", "station"), gpd_level[0]),
            "gpd_return_level_lower": (("return_period", "response", "station"), gpd_level[1]),
            "gpd_return_level_upper": (("return_period", "response", "station"), gpd_level[2]),
            "mean_daf_critical_events": (("road_class", "response", "station"), mean_daf),
            **fatigue_vars,
        },
        coords={
            "case": cases,
            "block": static["block"].values,
            "response": responses,
            "station": ("station", stations, {"units": "m"}),
            "return_period": ("return_period", periods, {"units": "year"}),
            "road_class": classes,
        },
        attrs={
            "title": "bridgevbi lifetime extremes",
            "bridge_name": str(static.attrs.get("bridge_name", "")),
            "blocks_per_year": blocks_per_year,
            "record_years": years,
            "confidence": es.confidence,
            "interval_method": "profile likelihood (return levels); paired bootstrap of the blocks, "
            "percentile (dynamic ratio, dynamic fatigue factor)",
            "units": "bending_moment N m, displacement m (magnitudes, the largest in either sense)",
        },
    )
    return stats, extremes, pd.DataFrame(fatigue_rows)


def _fatigue(static, dynamic, classes, years, confidence, n_boot, rng, n_per_block):
    """Fatigue rows and variables: the record's static damage a year, and per road class
    the dynamic fatigue factor of eq. (1) of :mod:`bridgevbi.extremes.lifetime` with its
    bootstrap interval, the dynamic damage a year and the lives, and the per-event share:
    the static damage of the events counted one by one (estimated from the draws) over
    the record's, whose rainflow also pairs the peaks and valleys of different events
    (about 1 on a simple span, lower where the influence line changes sign)."""
    stations = static["station"].values
    if "fatigue_damage" not in dynamic or not np.isfinite(static["static_fatigue_damage"].values).any():
        return [], {}
    record = static["static_fatigue_damage"].values  # (block, station)
    static_year = np.nansum(record, axis=0) / years
    draws = dynamic["fatigue_draws"].values.astype(int)
    dff = np.full((len(classes), 3, stations.size), np.nan)
    share = np.full((len(classes), 3, stations.size), np.nan)
    rows = []
    for k, c in enumerate(classes):
        use = (dynamic["road_class"].values.astype(str) == c) & (draws > 0)
        rep = np.repeat(np.flatnonzero(use), draws[use])
        dyn = dynamic["fatigue_damage"].values[rep]
        sta = dynamic["static_fatigue_damage"].values[rep]
        p = dynamic["fatigue_probability"].values[rep]
        blocks = dynamic["block"].values[rep].astype(int)
        for j in range(stations.size):
            dff[k, :, j] = lt.hansen_hurwitz_ratio(dyn[:, j], sta[:, j], p, blocks, confidence, n_boot, rng)
            if k == 0:  # a static quantity: the same draws on every class, estimated once
                per_block = (
                    np.bincount(blocks, weights=sta[:, j] / p, minlength=record.shape[0]) / n_per_block
                )
                share[:, :, j] = lt.block_ratio(per_block, record[:, j], confidence, n_boot, rng)
            dynamic_year = dff[k, 0, j] * static_year[j]
            rows.append(
                {
                    "station_m": float(stations[j]),
                    "road_class": c,
                    "static_damage_per_year": static_year[j],
                    "static_life_years": 1.0 / static_year[j] if static_year[j] > 0 else np.inf,
                    "dynamic_fatigue_factor": dff[k, 0, j],
                    "dff_lower": dff[k, 1, j],
                    "dff_upper": dff[k, 2, j],
                    "dynamic_damage_per_year": dynamic_year,
                    "dynamic_life_years": 1.0 / dynamic_year if dynamic_year > 0 else np.nan,
                    "fatigue_draws": int(rep.size),
                    "per_event_share": share[k, 0, j],
                    "per_event_share_lower": share[k, 1, j],
                    "per_event_share_upper": share[k, 2, j],
                }
            )
    variables = {
        "static_fatigue_damage_per_year": ("station", static_year, {"units": "1/year"}),
        "dynamic_fatigue_factor": (
            ("road_class", "station"),
            dff[:, 0],
            {"long_name": "Hansen-Hurwitz ratio of dynamic to static Miner damage"},
        ),
        "dynamic_fatigue_factor_lower": (("road_class", "station"), dff[:, 1]),
        "dynamic_fatigue_factor_upper": (("road_class", "station"), dff[:, 2]),
        "per_event_share": (
            ("road_class", "station"),
            share[:, 0],
            {"long_name": "static damage of the events counted one by one (from the draws) / the record's"},
        ),
    }
    return rows, variables


def extremes_stage(config: dict, static: dict, dynamic: dict, outputs: dict, tables: dict) -> list[Path]:
    """The statistics of every bridge (``outputs``: ``{bridge: NetCDF path}``) and the
    study tables (``tables``: ``{"extremes": stem, "fatigue": stem}``, CSV and Markdown),
    from ``static`` and ``dynamic``, ``{bridge: path}`` of the two lifetime stages."""

    settings = lifetime_settings(config)
    written = []
    frames: dict[str, list[pd.DataFrame]] = {"extremes": [], "fatigue": []}
    for name, path in outputs.items():
        rng = lifetime_statistics_rng(config["seed"], [x["name"] for x in config["bridges"]].index(name))
        with xr.open_dataset(static[name]) as s, xr.open_dataset(dynamic[name]) as d:
            s, d = s.load(), d.load()
        stats, ext, fat = bridge_extremes(s, d, settings, rng)
        stats.attrs["vehicles_per_day"] = s.attrs.get("vehicles_per_day", np.nan)
        written.append(write_netcdf_atomic(stats, path))
        for key, frame in (("extremes", ext), ("fatigue", fat)):
            if len(frame):
                frames[key].append(frame.assign(bridge=name)[["bridge"] + list(frame.columns)])
    metadata = {
        "record": f"{n_lifetime_blocks(settings)} blocks of {settings['block_days']:g} days "
        f"({settings['days_per_year']:g} days a year) from traffic entry {settings['traffic']!r}",
        "critical_events_per_block": int(settings["critical_events_per_block"]),
        "road_classes": ", ".join(settings["road_classes"]),
        "confidence": float(settings["confidence"]),
        "units": "SI: bending moment N m, displacement m; magnitudes, the largest in either sense "
        "(sense +1 sagging / upward, -1 hogging / downward)",
    }
    for key, stem in tables.items():
        frame = pd.concat(frames[key], ignore_index=True) if frames[key] else pd.DataFrame()
        written.extend(write_table(frame, stem, markdown=_markdown(key, frame), metadata=metadata))
    return written


def _spans(lower, upper) -> list[str]:
    """Intervals of ratios as text, empty where a bound is missing."""
    return [
        f"{lo:.3f}–{hi:.3f}" if np.isfinite(lo) and np.isfinite(hi) else "" for lo, hi in zip(lower, upper)
    ]


def _markdown(key: str, frame: pd.DataFrame) -> pd.DataFrame:
    """The headline rows of a lifetime table in engineering units (kN m, mm), with notes."""
    if frame.empty:
        out = pd.DataFrame(
            {"note": ["no rows: the study has no fatigue keys" if key == "fatigue" else "no rows"]}
        )
        return out
    if key == "fatigue":
        out = pd.DataFrame(
            {
                "bridge": frame["bridge"],
                "station [m]": frame["station_m"],
                "road class": frame["road_class"],
                "static damage / year": frame["static_damage_per_year"],
                "DFF": frame["dynamic_fatigue_factor"],
                "DFF interval": _spans(frame["dff_lower"], frame["dff_upper"]),
                "dynamic damage / year": frame["dynamic_damage_per_year"],
                "dynamic life [years]": frame["dynamic_life_years"],
                "draws": frame["fatigue_draws"],
                "per-event share": frame["per_event_share"],
                "share interval": _spans(frame["per_event_share_lower"], frame["per_event_share_upper"]),
            }
        )
        out.attrs["notes"] = [
            "Static damage / year: rainflow of every block's static moment history (EN 1993-1-9 curve, "
            "stress = M / W).",
            "DFF: dynamic over static Miner damage of the events, estimated from events drawn with "
            "probability proportional to their cubed static moment peak (Hansen-Hurwitz ratio); interval: "
            "bootstrap of the blocks. Empty where no drawn event reaches the cut-off limit statically.",
            "Dynamic damage / year = DFF x static damage / year.",
            "Per-event share: the static damage of the events counted one by one (estimated from the draws) "
            "over the record's, whose rainflow also pairs peaks and valleys of different events. About 1 on "
            "a simple span; below 1 where the influence line changes sign (a continuous girder's span), "
            "where the DFF, measured per event, is also applied to the cycles that span events.",
        ]
        return out
    factor = np.where(frame["response"] == "bending_moment", 1e-3, 1e3)
    unit = np.where(frame["response"] == "bending_moment", "kN m", "mm")

    def fmt(v: float) -> str:
        if not np.isfinite(v):
            return "open"
        return f"{v:.0f}" if abs(v) >= 1000 else f"{v:.4g}"

    out = pd.DataFrame(
        {
            "bridge": frame["bridge"],
            "response": frame["response"],
            "station [m]": frame["station_m"],
            "sense": frame["sense"].map({1: "+", -1: "-"}),
            "case": frame["case"],
            "T [years]": frame["return_period_years"],
            "return level": [f"{fmt(f * v)} {u}" for f, v, u in zip(factor, frame["return_level"], unit)],
            "interval": [
                f"{fmt(f * lo)}–{fmt(f * hi)}"  # an open side (NaN) reads "open"
                for f, lo, hi in zip(factor, frame["return_level_lower"], frame["return_level_upper"])
            ],
            "dynamic ratio": frame.get("dynamic_ratio", pd.Series(np.nan, index=frame.index)),
            "ratio interval": _spans(
                frame.get("dynamic_ratio_lower", pd.Series(np.nan, index=frame.index)),
                frame.get("dynamic_ratio_upper", pd.Series(np.nan, index=frame.index)),
            ),
            "mean DAF (critical events)": frame.get(
                "mean_daf_critical_events", pd.Series(np.nan, index=frame.index)
            ),
        }
    )
    out.attrs["notes"] = [
        "Return levels from GEV fits of the block maxima (static; dynamic: the largest of each block's "
        "critical events solved with the coupled engine), intervals by profile likelihood.",
        "Dynamic ratio: dynamic over static return level at the same period; interval by a paired "
        "bootstrap of the blocks.",
        "sense: + sagging moment / upward displacement, - hogging / downward, the sign of most static "
        "block maxima; the levels are magnitudes, the largest in either sense. Near a point of "
        "contraflexure both senses occur and the fits mix them: opposite_sense_share in the CSV says "
        "how often (a warning in the extremes log above 5 %).",
        "A response that vanishes at a station (the displacement over a support) has no rows.",
        "maximum_from_rank_k_share (CSV): the share of blocks whose dynamic maximum came from the "
        "k-th largest static event solved, or a lower one critical elsewhere; where it is large, "
        "unsolved events would sometimes win and the dynamic levels are low: raise "
        "critical_events_per_block.",
        "The GPD fits of the static event peaks are in the CSV (gpd_*); the event-average DAF of the "
        "Monte Carlo study and the code values are in daf_summary.md and code_comparison.md.",
    ]
    return out


def governing(stats: xr.Dataset, response: str = "bending_moment") -> int:
    """The station (index) of the largest static return level of ``response`` at the
    longest return period: the one each bridge's figures show."""
    level = stats["return_level"].sel(case="static", response=response).isel(return_period=-1).values
    if not np.isfinite(level).any():
        level = stats["block_maximum"].sel(case="static", response=response).max("block").values
    return int(np.nanargmax(level))


def extremes_figures_stage(config: dict, stats: dict, static: dict, outputs: dict) -> None:
    """The figures of each bridge (``outputs``: ``{bridge: {figure: path}}`` for
    :data:`EXTREME_FIGURES`) at its governing moment station (:func:`governing`)."""
    # deferred: matplotlib, which only the figures job needs
    from bridgevbi.extremes import plots

    settings = lifetime_settings(config)
    for name, paths in outputs.items():
        ds = xr.load_dataset(stats[name])
        top = xr.load_dataset(static[name])["top_event_peaks"]
        j = governing(ds)
        station = float(ds["station"].values[j])
        unit = ("kN m", 1e-3)
        where = f"{name}, bending moment at x = {station:g} m"
        maxima = ds["block_maximum"].sel(response="bending_moment").isel(station=j)
        fits = {}
        for case in ds["case"].values:
            x = maxima.sel(case=case).values
            x = x[np.isfinite(x)]
            if x.size >= 10 and np.ptp(x) > 0:
                fits[str(case)] = fit_gev(x)
        per_year = float(ds.attrs["blocks_per_year"])
        periods = [float(t) for t in settings["return_periods_years"]]
        bounds = {
            case: list(
                zip(
                    ds["return_level_lower"].sel(case=case, response="bending_moment").isel(station=j).values,
                    ds["return_level_upper"].sel(case=case, response="bending_moment").isel(station=j).values,
                )
            )
            for case in fits
        }
        plots.plot_return_levels(
            fits,
            per_year,
            periods,
            unit=unit,
            confidence=float(ds.attrs["confidence"]),
            path=paths["return_levels"],
            title=where,
            intervals=bounds,
        )
        plots.plot_qq_panels(fits, unit=unit, path=paths["gev_qq"], title=where)
        peaks = top.sel(response="bending_moment").isel(station=j).values.ravel()
        peaks = peaks[np.isfinite(peaks)]
        u = float(ds["gpd_threshold"].sel(response="bending_moment").isel(station=j))
        floor = float(lt.complete_above(top.sel(response="bending_moment").values[:, :, j : j + 1])[0])
        grid = np.linspace(max(floor, np.quantile(peaks, 0.05)), np.quantile(peaks, 0.995), 60)
        plots.plot_mean_residual_life(
            peaks,
            grid,
            chosen=u if np.isfinite(u) else None,
            unit=unit,
            path=paths["mean_residual_life"],
            title=where,
        )
        plots.plot_dynamic_vs_static(
            maxima.sel(case="static").values,
            {
                str(c).removeprefix("dynamic "): maxima.sel(case=c).values
                for c in ds["case"].values
                if c != "static"
            },
            unit=unit,
            path=paths["dynamic_vs_static"],
            title=where,
        )
