r"""Engine scenario vehicles from traffic: table rows, or smoothed automaton trajectories.

:func:`table_to_vehicles` turns rows of a traffic table (:mod:`bridgevbi.traffic.table`)
into scenario vehicles that reproduce the axle loads, spacings and gross weight exactly,
moving at constant speed; :func:`trajectories_to_vehicles` turns cellular-automaton
trajectories, smoothed by :mod:`bridgevbi.traffic.smoothing`, into vehicles whose position
follows a ``trajectory`` of (time, x) samples.

Automaton trajectories (:func:`trajectories_to_vehicles`)
-------------------------------------------------------
A lap :math:`k` of a vehicle whose smoothed front has travelled :math:`x` along the ring of
length :math:`L_\mathrm{ring}` is at the road coordinate :math:`s = x - kL_\mathrm{ring}`
(0 at the start of the first approach, increasing in the direction of travel).  With the
approach length :math:`a` (default :math:`(L_\mathrm{ring} - (x_e - x_s))/2` for a deck
from :math:`x_s` to :math:`x_e`) the deck coordinate of the front axle is

* direction +1: :math:`x = x_s - a + s`,
* direction −1: :math:`x = x_e + a - s` (the deck coordinate decreases).

Every lap of the smoothed ring, from ``run_in`` before the road start to ``run_out`` after
its end, is one engine vehicle.  The engine lane comes from ``direction_layout`` (default:
direction +1 on lanes 0 … n−1, direction −1 on n … 2n−1) applied to the smoothed lane in
which the front reaches the deck: the engine keeps one wheel path per vehicle, so a lane
change on the deck is not represented.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.table import COLUMNS, validate_table
from bridgevbi.vehicles.database import load_vehicle_database, scale_to_gross_weight
from bridgevbi.vehicles.model import GRAVITY


def representable(entry: dict, axle_loads_N, axle_spacings_m) -> str | None:
    """Why a database model cannot carry these axle loads and spacings, or None if it can.

    The builders need every suspension to carry a positive load (axle load above the axle's
    own weight) and, for a tractor semi-trailer, a positive kingpin load with the tractor body
    mass scaled with the gross weight (as :func:`table_to_vehicles` does).
    """
    p = entry["parameters"]
    loads = np.asarray(axle_loads_N, float)
    spac = np.asarray(axle_spacings_m, float)
    if loads.size != len(p["axle_loads"]):
        return f"the model has {len(p['axle_loads'])} axles, not {loads.size}"
    masses = np.asarray(p["axle_masses"], float)
    sprung = loads - GRAVITY * masses
    if np.any(sprung <= 0):
        i = int(np.argmax(sprung <= 0))
        return (
            f"axle {i + 1} load {loads[i] / 1e3:.3f} kN is below the axle's own weight "
            f"{GRAVITY * masses[i] / 1e3:.3f} kN"
        )
    if entry["model"] == "tractor_semitrailer":
        nt = int(p["tractor_axles"])
        w0 = float(np.sum(p["axle_loads"]))
        mt = float(p["tractor_body_mass"]) * loads.sum() / w0
        if sprung[:nt].sum() - GRAVITY * mt <= 0:
            return "the tractor body outweighs the tractor axle loads (no kingpin load)"
        if _kingpin(p, spac) < 0:
            return "the kingpin would lie ahead of the front axle"
    return None


def _kingpin(p: dict, spacings) -> float:
    """Kingpin [m behind the front axle] at the database's distance ahead of the last tractor axle."""
    nt = int(p["tractor_axles"])
    lead = float(np.sum(p["axle_spacings"][: nt - 1])) - float(p["kingpin_position"])
    return float(np.sum(spacings[: nt - 1])) - lead


def vehicle_parameters(entry: dict, axle_loads_N, axle_spacings_m) -> dict:
    """Overrides of a database entry that give it these axle loads [N] and spacings [m].

    ``axle_loads`` and ``axle_spacings`` are replaced; the tractor body mass (and any pitch
    inertia given directly) are scaled with the gross weight as the database's
    ``gross_weight`` override does; with changed spacings the kingpin keeps its distance ahead
    of the last tractor axle.
    """
    p = entry["parameters"]
    loads = [float(v) for v in axle_loads_N]
    spac = [float(v) for v in axle_spacings_m]
    out: dict[str, Any] = {"axle_loads": loads, "axle_spacings": spac}
    scaled = scale_to_gross_weight(p, math.fsum(loads))
    for name in ("tractor_body_mass", "pitch_inertia", "tractor_pitch_inertia", "trailer_pitch_inertia"):
        if name in p and scaled[name] != p[name]:
            out[name] = scaled[name]
    if entry["model"] == "tractor_semitrailer" and spac != [float(s) for s in p["axle_spacings"]]:
        out["kingpin_position"] = _kingpin(p, spac)
    return out


def table_to_vehicles(table: pd.DataFrame, time_origin: float = 0.0, database=None) -> list[dict]:
    """Engine scenario vehicles (README, scenario format) reproducing each row of ``table``.

    Parameters
    ----------
    table : DataFrame
        A traffic table.
    time_origin : float
        Stream time [s] that becomes t = 0 of the scenario: ``position`` is the front-axle x
        at that time, ``position_m + direction × speed_mps × time_origin``.
    database : path, optional
        Vehicle database (default: the package's ``data/vehicles/database.yaml``).

    Returns
    -------
    list of dict
        ``{model, parameters, speed, position, direction, lane}`` per row, in table order;
        ``parameters`` from :func:`vehicle_parameters` (axle loads converted to N).
    """
    validate_table(table)
    return vehicles_from_rows(table, time_origin, load_vehicle_database(database))


def vehicles_from_rows(
    table: pd.DataFrame, time_origin: float, db: Mapping[str, dict[str, Any]]
) -> list[dict[str, Any]]:
    """:func:`table_to_vehicles` for a table already validated, with the database loaded.

    :func:`bridgevbi.traffic.events.events_to_scenarios` validates a whole stream once and
    loads the database once for its hundreds of events; ``db`` is only read (the parameters
    returned are new objects).
    """
    return vehicles_from_records(list(table[list(COLUMNS)].itertuples(index=False)), time_origin, db)


def vehicles_from_records(
    records: Sequence[Any], time_origin: float, db: Mapping[str, dict[str, Any]]
) -> list[dict[str, Any]]:
    """:func:`vehicles_from_rows` for the rows as named tuples with the fields of
    :data:`~bridgevbi.traffic.table.COLUMNS` (``DataFrame.itertuples`` of a whole stream,
    taken once: per event it cost most of the design stage)."""
    out = []
    for i, row in enumerate(records):
        if row.model not in db:
            raise ScenarioError(
                f"table[{i}].model", f"unknown database id {row.model!r}; expected one of {sorted(db)}"
            )
        entry = db[row.model]
        if "axle_loads" not in entry["parameters"]:
            raise ScenarioError(f"table[{i}].model", f"{row.model} is not defined by axle loads")
        loads = [1e3 * float(v) for v in row.axle_loads_kN]
        why = representable(entry, loads, row.axle_spacings_m)
        if why:
            raise ScenarioError(f"table[{i}].axle_loads_kN", f"model {row.model} cannot carry them: {why}")
        out.append(
            {
                "model": row.model,
                "parameters": vehicle_parameters(entry, loads, row.axle_spacings_m),
                "speed": float(row.speed_mps),
                "position": float(row.position_m + row.direction * row.speed_mps * time_origin),
                "direction": int(row.direction),
                "lane": int(row.lane),
            }
        )
    return out


def _laps(t, s, L, run_in, run_out):
    """(lap, slice) of every lap of one vehicle: samples with -run_in <= s - lap L <= L + run_out,
    widened by one sample each side."""
    out = []
    for lap in range(math.floor((s[0] - L - run_out) / L), math.floor((s[-1] + run_in) / L) + 1):
        inside = np.nonzero((s - lap * L >= -run_in) & (s - lap * L <= L + run_out))[0]
        if inside.size:
            k0, k1 = max(inside[0] - 1, 0), min(inside[-1] + 1, s.size - 1)
            if k1 > k0:
                out.append((lap, slice(k0, k1 + 1)))
    return out


def trajectories_to_vehicles(
    trajectories: pd.DataFrame,
    classes_to_models,
    bridge_start: float,
    bridge_end: float,
    direction_layout=None,
    *,
    approach_length=None,
    road_length=None,
    window=None,
    run_in: float = 150.0,
    run_out: float = 30.0,
    smooth: bool = True,
    **smooth_options,
):
    """Engine scenario vehicles, one per passage over the road, from automaton trajectories.

    Parameters
    ----------
    trajectories : pandas.DataFrame
        Output of :func:`~bridgevbi.traffic.automaton.simulate_automaton` (all vehicles of
        each direction present).
    classes_to_models : mapping
        Automaton class → database id (``"M2"``) or ``{"model": ..., "parameters": {...}}``.
    bridge_start, bridge_end : float
        Deck ends x_s < x_e [m].
    direction_layout : mapping, optional
        ``{1: [engine lane of automaton lane 0, 1, …], -1: [...]}``; default direction +1 on
        lanes 0 … n−1 and −1 on n … 2n−1.
    approach_length : float, optional
        Road before the deck [m]; default (ring length − deck length)/2.
    road_length : float, optional
        Ring length [m]; default ``trajectories.attrs["road_length"]``.
    window : (float, float), optional
        Times [t0, t1] [s]: the passages on the road (road coordinate 0 ≤ s ≤ ring length
        + run_out) at some time in it are returned, with engine time t − t0.  Default the
        whole record — give a window for long records: the smoothing keeps
        (duration / dt_out) × vehicles samples of each direction in memory.  Smoothing
        starts ``run_in`` / (highest speed) + 1 s before t0 when the record allows, so that
        passages entering at t0 have their run-in.
    run_in, run_out : float
        Each passage's samples start ``run_in`` before the road (s < 0, off the engine's
        road) and end ``run_out`` after it, which should exceed the longest vehicle so
        that its rear leaves the road [m].
    smooth : bool
        Smooth with :func:`smooth_lane` (else raw cell positions — only for checks: the
        engine would see the speed jump by 7.5 m/s).
    **smooth_options
        Passed on to :func:`smooth_lane` (``dt_out``, ``max_acceleration``, …).

    Returns
    -------
    vehicles : list of dict
        Scenario vehicles ``{model, [parameters], direction, lane, trajectory: {time,
        position}}``: engine times [s] and deck positions of the front axle [m].
    passages : pandas.DataFrame
        One row per vehicle in the same order: ``vehicle_id``, ``lap``, ``class``,
        ``model``, ``direction``, ``ring_lane`` (lane of the smoothed vehicle on the ring
        when its front reaches the deck), ``lane`` (engine lane), ``t_enter``, ``t_leave``
        (engine times [s] at which the front reaches the start and the end of the deck; NaN
        if not within the samples).
    """
    # numba, deferred: table_to_vehicles (every events job) must not compile or load it
    from bridgevbi.traffic.smoothing import _road_length, smooth_lane

    L = _road_length(trajectories, road_length)
    try:
        x_s, x_e = float(bridge_start), float(bridge_end)
    except (TypeError, ValueError):
        raise ScenarioError("bridge_start", "expected numbers bridge_start < bridge_end [m]") from None
    if not (np.isfinite(x_s) and np.isfinite(x_e) and x_e > x_s):
        raise ScenarioError("bridge_end", f"expected bridge_start < bridge_end [m], got {x_s}, {x_e}")
    deck = x_e - x_s
    ap = (L - deck) / 2.0 if approach_length is None else float(approach_length)
    if not np.isfinite(ap) or ap < 0 or 2 * ap + deck > L * (1 + 1e-9):
        raise ScenarioError(
            "approach_length",
            f"approach + deck + approach must fit in the ring of {L} m (deck {deck} m, approach {ap} m)",
        )
    if not isinstance(classes_to_models, dict):
        raise ScenarioError(
            "classes_to_models", "expected a mapping class -> database id or {model, parameters}"
        )
    n_lanes = int(trajectories.attrs.get("lanes", int(trajectories["lane"].max()) + 1))
    if direction_layout is None:
        direction_layout = {1: list(range(n_lanes)), -1: list(range(n_lanes, 2 * n_lanes))}
    t_all = trajectories["time_s"].to_numpy(dtype=float)
    if window is None:
        t0, t1 = float(t_all.min()), float(t_all.max())
    else:
        try:
            t0, t1 = (float(w) for w in window)
        except (TypeError, ValueError):
            raise ScenarioError("window", "expected (t0, t1) [s]") from None
        if not t1 > t0:
            raise ScenarioError("window", f"expected t0 < t1 [s], got {window!r}")
    vmax = float(trajectories["speed_mps"].max()) if "speed_mps" in trajectories else 40.0
    early = run_in / max(vmax, 1.0) + 1.0
    vehicles, rows = [], []
    for direction, part in trajectories.groupby("direction", sort=False):
        direction = int(direction)
        if direction not in direction_layout:
            raise ScenarioError("direction_layout", f"no lanes given for direction {direction}")
        layout = list(direction_layout[direction])
        sel = part[(part["time_s"] >= t0 - early - 1e-9) & (part["time_s"] <= t1 + 1e-9)].copy()
        sel.attrs = dict(trajectories.attrs)
        if smooth:
            sm = smooth_lane(sel, road_length=L, **smooth_options)
        else:
            sm = sel.sort_values(["vehicle_id", "time_s"], kind="stable")
        for vid, g in sm.groupby("vehicle_id", sort=True):
            t_v = g["time_s"].to_numpy()
            s_v = g["position_m"].to_numpy()
            lane_v = g["lane"].to_numpy()
            klass = str(g["class"].iloc[0]) if "class" in g else None
            for lap, sl in _laps(t_v, s_v, L, run_in, run_out):
                t, s = t_v[sl], s_v[sl] - lap * L
                road = (s >= 0.0) & (s <= L + run_out)
                if not road.any() or t[road][-1] < t0 or t[road][0] > t1:
                    continue
                on = np.nonzero(s >= ap)[0]
                ring_lane = int(lane_v[sl][on[0] if on.size else 0])
                if not 0 <= ring_lane < len(layout):
                    raise ScenarioError(
                        "direction_layout",
                        f"direction {direction} has no engine lane for automaton lane {ring_lane}",
                    )
                spec = classes_to_models.get(klass)
                if isinstance(spec, str):
                    veh: dict[str, Any] = {"model": spec}
                elif isinstance(spec, dict) and isinstance(spec.get("model"), str):
                    veh = {"model": spec["model"]}
                    if spec.get("parameters"):
                        veh["parameters"] = dict(spec["parameters"])
                else:
                    raise ScenarioError(
                        f"classes_to_models.{klass}",
                        f"no model for class {klass!r}; expected a database id or "
                        f"{{model: id, parameters: {{...}}}}",
                    )
                deck_x = x_s - ap + s if direction == 1 else x_e + ap - s
                veh.update(
                    direction=direction,
                    lane=int(layout[ring_lane]),
                    trajectory={"time": (t - t0).tolist(), "position": deck_x.tolist()},
                )
                vehicles.append(veh)
                rows.append(
                    {
                        "vehicle_id": int(vid),
                        "lap": int(lap),
                        "class": klass,
                        "model": veh["model"],
                        "direction": direction,
                        "ring_lane": ring_lane,
                        "lane": veh["lane"],
                        "t_enter": _crossing(t - t0, s, ap),
                        "t_leave": _crossing(t - t0, s, ap + deck),
                    }
                )
    return vehicles, pd.DataFrame(
        rows,
        columns=[
            "vehicle_id",
            "lap",
            "class",
            "model",
            "direction",
            "ring_lane",
            "lane",
            "t_enter",
            "t_leave",
        ],
    )


def _crossing(t, s, level):
    """First time [s] at which s reaches ``level`` (linear between samples), NaN if never."""
    k = np.nonzero(s >= level)[0]
    if k.size == 0:
        return float("nan")
    j = k[0]
    if j == 0:
        return float(t[0]) if s[0] == level else float("nan")
    return float(t[j - 1] + (level - s[j - 1]) / (s[j] - s[j - 1]) * (t[j] - t[j - 1]))
