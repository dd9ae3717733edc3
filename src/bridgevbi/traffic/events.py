"""Multiple-presence events: cutting a traffic stream into what a DAF study simulates.

**Presence.** With constant speeds, vehicle i is on the deck from its front axle reaching
the entry end (``entry_time_s``) until its rear axle leaves the far end,
``entry_time_s + (bridge_length + L_i)/speed``, L_i its axle-set length (sum of the axle
spacings), for either direction.

**Events.** An event is a set of vehicles whose presence intervals overlap, transitively
(connected components of the overlap graph; intervals that only touch do not overlap).
Each event gets its own time origin: t = 0 is the latest time at which every vehicle of the
event is still at least ``lead_in_length`` before its deck entry, so the vehicle that
reaches that point first (with equal speeds: the first to enter) has its front axle exactly
``lead_in_length`` before the deck and every vehicle vibrates on the approach before it
enters.  Vehicles of other events are not included.

**Pair relations** (only pairs on the deck together, i.e. with overlapping presence):

* ``opposing``: different directions;
* ``following``: same lane and direction;
* ``side_by_side``: different lanes, same direction, and at some time while both are on the
  deck their axle sets overlap longitudinally (the front axles are less than the length of
  the vehicle behind apart);
* ``staggered``: different lanes, same direction, never side by side while both are on the
  deck.

**Event type**: ``platoon`` for the fixed-size platoons of ``cut_events(method="platoon")``
(the pair counts are still given); otherwise ``single`` (one vehicle); the pair relation when all
pairs on the deck
together have the same one (e.g. three vehicles following each other in one lane:
``following``); otherwise ``multiple``.  The summary also gives the number of pairs of each
relation (``n_following`` …) and ``governing_relation``, the first present in the order
side_by_side, following, staggered, opposing (Nassif & Liu 2004: side-by-side trucks govern
the design stresses, following trucks give the highest and opposing ones the lowest
dynamic amplification).
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd

from bridgevbi.config.schema import schema_default
from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.table import COLUMNS, _kind, make_table, validate_table
from bridgevbi.traffic.vehicles import vehicles_from_records
from bridgevbi.vehicles.database import load_vehicle_database

#: Event types, in the order of :func:`event_statistics`.
EVENT_TYPES = ("single", "following", "side_by_side", "staggered", "opposing", "multiple", "platoon")
RELATIONS = ("side_by_side", "following", "staggered", "opposing")  # governing order

#: Default lead-in [m]: the scenario schema's ``road.approach_length``, so that an event's
#: first vehicle starts where the simulated road does.
DEFAULT_LEAD_IN = schema_default("scenario", "road.approach_length")


def _positive(value, key, allow_zero=False):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected a number [m], got {value!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ScenarioError(
            key, f"expected a {'non-negative' if allow_zero else 'positive'} length [m], got {value!r}"
        )
    return v


def vehicle_lengths(table: pd.DataFrame) -> np.ndarray:
    """Axle-set length [m] of each row: the sum of its axle spacings."""
    return np.array([math.fsum(s) for s in table["axle_spacings_m"]], dtype=float)


def presence(table: pd.DataFrame, bridge_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] each vehicle's front axle enters the deck and its rear axle leaves it."""
    t_in = table["entry_time_s"].to_numpy(float)
    t_out = t_in + (bridge_length + vehicle_lengths(table)) / table["speed_mps"].to_numpy(float)
    return t_in, t_out


def _max_on_deck(t_in, t_out) -> int:
    times = np.concatenate([t_in, t_out])
    step = np.concatenate([np.ones(t_in.size), -np.ones(t_out.size)])
    order = np.lexsort((step, times))  # at equal times a leaving vehicle goes first
    return int(np.max(np.cumsum(step[order])))


def _relation(i, j, t_in, t_out, lane, direction, speed, length) -> str | None:
    ta, tb = max(t_in[i], t_in[j]), min(t_out[i], t_out[j])
    if not ta < tb:
        return None
    if direction[i] != direction[j]:
        return "opposing"
    if lane[i] == lane[j]:
        return "following"
    # distance travelled from the entry end; d = s_i - s_j is linear in t
    d = [speed[i] * (t - t_in[i]) - speed[j] * (t - t_in[j]) for t in (ta, tb)]
    if max(d) >= -length[j] and min(d) <= length[i]:
        return "side_by_side"
    return "staggered"


def _presence_groups(order, t_in, t_out, vehicles_per_event=None, lane=None) -> list[list[int]]:
    """Connected components of the overlap graph of the presence intervals."""
    groups: list[list[int]] = []
    current: list[int] = []
    reach = -np.inf
    for k in order:
        if current and t_in[k] >= reach:
            groups.append(current)
            current, reach = [], -np.inf
        current.append(k)
        reach = max(reach, t_out[k])
    if current:
        groups.append(current)
    return groups


def platoon_window(t_in, lane) -> tuple[float, float]:
    """Stream times [s] between which every lane has traffic: from the latest first deck
    entry of a lane to the earliest last one (the whole stream for one lane)."""
    lanes = np.unique(lane)
    if lanes.size == 0:
        return -np.inf, np.inf
    start = max(float(t_in[lane == k].min()) for k in lanes)
    end = min(float(t_in[lane == k].max()) for k in lanes)
    return start, end


def _platoon_groups(order, t_in, t_out, vehicles_per_event=None, lane=None) -> list[list[int]]:
    """Consecutive runs of ``vehicles_per_event`` vehicles in entry order, cut only from
    the vehicles that enter while every lane has traffic (:func:`platoon_window`): at the
    end of a stream the lane that runs out last would otherwise fill the last platoons on
    its own, a lighter, one-lane loading that the stream does not have.  A shorter last run
    is dropped too: a platoon sample has a fixed size."""
    n = _count(vehicles_per_event, "vehicles_per_event")
    if lane is not None:
        start, end = platoon_window(t_in, lane)
        order = order[(t_in[order] >= start) & (t_in[order] <= end)]
    return [order[i : i + n].tolist() for i in range(0, len(order) - n + 1, n)]


def _count(value, key) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ScenarioError(key, f"expected a positive integer number of vehicles, got {value!r}")
    return int(value)


#: How a stream is cut into events, by name (``cut_events(method=...)``).
GROUPINGS = {"presence": _presence_groups, "platoon": _platoon_groups}


def cut_events(
    table: pd.DataFrame,
    bridge_length: float,
    lead_in_length: float = DEFAULT_LEAD_IN,
    method: str = "presence",
    vehicles_per_event: int | None = None,
    every_lane: bool = True,
):
    """Cut a traffic stream into multiple-presence events (``method="presence"``) or into
    platoons of a fixed number of consecutive vehicles (``method="platoon"``).

    ``presence`` gives the events of the module docstring: every vehicle of the stream
    belongs to exactly one event and each event starts and ends with an empty deck, so
    the simulation of an event is the stream's own response.  It suits free-flowing
    traffic; in dense (TVDUM *general* or *busy*) traffic the deck is never empty and the
    whole stream becomes one event.

    ``platoon`` is the sample of Li et al. (2018, TVDUM): each event is a run of
    ``vehicles_per_event`` vehicles consecutive in deck-entry order (over all lanes),
    simulated from an empty deck; vehicles of the neighbouring platoons are left out, so
    the first and last vehicles of a platoon cross a lightly loaded deck.  A platoon long
    against the deck makes this edge effect small.  Platoons are cut only from the vehicles
    that enter while every lane of the stream has traffic (:func:`platoon_window`; the lanes
    of a fixed-count stream run out at different times when their speeds or densities
    differ), and a shorter remainder is dropped; the summary's ``attrs`` count the vehicles
    left out.

    Parameters
    ----------
    table : DataFrame
        A traffic table (constant speeds).
    bridge_length : float
        Deck length [m] (deck from x = 0 to x = bridge_length).
    lead_in_length : float
        Approach [m] ahead of the deck entry that each event's first vehicle starts on;
        default :data:`DEFAULT_LEAD_IN`.
    method : {"presence", "platoon"}
        How the stream is grouped into events (:data:`GROUPINGS`).
    vehicles_per_event : int, optional
        Platoon size [vehicles]; required by ``platoon``, ignored by ``presence``.
    every_lane : bool
        ``platoon`` only: cut platoons only while every lane has traffic (default); False
        cuts the whole stream, one-lane tail included.

    Returns
    -------
    vehicles_by_event : DataFrame
        The table's rows sorted by event and entry time with ``event_id`` added, and
        ``entry_time_s`` and ``position_m`` re-referenced to the event's t = 0 (so each
        event is itself a traffic table; ``table_to_vehicles(rows)`` places it);
        ``stream_entry_time_s`` keeps the stream's entry time.  ``attrs`` add
        ``bridge_length_m`` and ``lead_in_length_m``.
    summary : DataFrame
        One row per event: ``event_id``, ``event_type``, ``n_vehicles``, ``max_on_deck``
        (most vehicles on the deck at once), ``total_weight_kN``, ``start_time_s`` (stream
        time of the first deck entry), ``duration_s`` (first entry to last exit),
        ``time_origin_s`` (stream time of the event's t = 0), ``n_following``,
        ``n_side_by_side``, ``n_staggered``, ``n_opposing`` (pairs on the deck together),
        ``governing_relation``, ``n_lanes`` (lanes with a vehicle in the event).  ``attrs``:
        ``bridge_length_m``, ``lead_in_length_m``, ``n_lanes_stream``,
        ``vehicles_left_out`` (stream vehicles in no event: platoon only) and, for
        platoons, ``platoon_window_s`` [start, end].

    Extra columns of ``table`` (``loaded_fraction`` …) are kept in ``vehicles_by_event``.
    """
    validate_table(table)
    if "event_id" in table.columns:
        raise ScenarioError("table.event_id", "the table is already cut into events; give the stream")
    bridge_length = _positive(bridge_length, "bridge_length")
    lead_in_length = _positive(lead_in_length, "lead_in_length", allow_zero=True)
    t_in, t_out = presence(table, bridge_length)
    lane = table["lane"].to_numpy()
    direction = table["direction"].to_numpy()
    speed = table["speed_mps"].to_numpy(float)
    length = vehicle_lengths(table)
    weight = table["gross_weight_kN"].to_numpy(float)

    try:
        grouping = GROUPINGS[method]
    except (KeyError, TypeError):
        raise ScenarioError("method", f"expected one of {sorted(GROUPINGS)}, got {method!r}") from None
    order = np.lexsort((np.arange(len(table)), t_in))
    groups = grouping(order, t_in, t_out, vehicles_per_event, lane if every_lane else None)

    rows, event_ids, t0s, summary = [], [], [], []
    for eid, members in enumerate(groups):
        m = np.asarray(members)
        t0 = float(np.min(t_in[m] - lead_in_length / speed[m]))
        counts = dict.fromkeys(RELATIONS, 0)
        active: list[int] = []  # members on the deck when the next one enters
        for k in m:  # m is in entry order
            active = [a for a in active if t_out[a] > t_in[k]]
            for a in active:
                rel = _relation(a, k, t_in, t_out, lane, direction, speed, length)
                if rel:
                    counts[rel] += 1
            active.append(k)
        present = [r for r in RELATIONS if counts[r]]
        if method == "platoon":
            etype = "platoon"
        else:
            etype = "single" if m.size == 1 else (present[0] if len(present) == 1 else "multiple")
        summary.append(
            {
                "event_id": eid,
                "event_type": etype,
                "n_vehicles": int(m.size),
                "max_on_deck": _max_on_deck(t_in[m], t_out[m]),
                "total_weight_kN": math.fsum(weight[m]),
                "start_time_s": float(t_in[m].min()),
                "duration_s": float(t_out[m].max() - t_in[m].min()),
                "time_origin_s": t0,
                **{f"n_{r}": counts[r] for r in ("following", "side_by_side", "staggered", "opposing")},
                "governing_relation": present[0] if present else "none",
                "n_lanes": int(np.unique(lane[m]).size),
            }
        )
        rows.extend(m.tolist())
        event_ids.extend([eid] * m.size)
        t0s.extend([t0] * m.size)

    idx = np.asarray(rows, dtype=int)
    t0_arr = np.asarray(t0s, float)
    sub = table.iloc[idx] if idx.size else table.iloc[[]]
    cols = {c: sub[c].tolist() for c in COLUMNS}
    t_rel = t_in[idx] - t0_arr
    cols["entry_time_s"] = t_rel
    d, v = direction[idx], speed[idx]
    cols["position_m"] = np.where(d > 0, -v * t_rel, bridge_length + v * t_rel)
    attrs = {
        **copy.deepcopy(table.attrs),
        "bridge_length_m": bridge_length,
        "lead_in_length_m": lead_in_length,
    }
    extra = {
        c: (_kind(table[c]), sub[c].tolist())
        for c in table.columns
        if c not in COLUMNS and c != "stream_entry_time_s"
    }
    extra.update({"event_id": ("int64", event_ids), "stream_entry_time_s": ("float64", t_in[idx])})
    vehicles = make_table(cols, attrs=attrs, extra=extra)
    columns = [
        "event_id",
        "event_type",
        "n_vehicles",
        "max_on_deck",
        "total_weight_kN",
        "start_time_s",
        "duration_s",
        "time_origin_s",
        "n_following",
        "n_side_by_side",
        "n_staggered",
        "n_opposing",
        "governing_relation",
        "n_lanes",
    ]
    summary = pd.DataFrame(summary, columns=columns).astype(
        {
            "event_id": "int64",
            "n_vehicles": "int64",
            "max_on_deck": "int64",
            "n_following": "int64",
            "n_side_by_side": "int64",
            "n_staggered": "int64",
            "n_opposing": "int64",
            "n_lanes": "int64",
            "total_weight_kN": "float64",
            "start_time_s": "float64",
            "duration_s": "float64",
            "time_origin_s": "float64",
        }
    )
    summary.attrs.update(
        {
            "bridge_length_m": bridge_length,
            "lead_in_length_m": lead_in_length,
            "n_lanes_stream": int(np.unique(lane).size),
            "vehicles_left_out": int(len(table) - idx.size),
        }
    )
    if method == "platoon" and every_lane:
        summary.attrs["platoon_window_s"] = [float(v) for v in platoon_window(t_in, lane)]
    return vehicles, summary


def event_statistics(summary: pd.DataFrame, stream_duration_s: float) -> pd.DataFrame:
    """Counts of each event type, per hour, with vehicles on the deck and total weights.

    Parameters
    ----------
    summary : DataFrame
        The summary of :func:`cut_events`.
    stream_duration_s : float
        Duration [s] of the stream the events were cut from.

    Returns
    -------
    DataFrame
        One row per type of :data:`EVENT_TYPES` and a last row ``all``: ``event_type``,
        ``count``, ``per_hour``, ``fraction``, ``mean_n_vehicles``, ``mean_max_on_deck``,
        ``max_on_deck``, ``mean_total_weight_kN``, ``max_total_weight_kN`` (NaN/0 without
        events of the type).
    """
    try:
        duration = float(stream_duration_s)
    except (TypeError, ValueError):
        raise ScenarioError(
            "stream_duration_s", f"expected a duration [s], got {stream_duration_s!r}"
        ) from None
    if not (math.isfinite(duration) and duration > 0):
        raise ScenarioError(
            "stream_duration_s", f"expected a positive duration [s], got {stream_duration_s!r}"
        )
    missing = [c for c in ("event_type", "n_vehicles", "max_on_deck", "total_weight_kN") if c not in summary]
    if missing:
        raise ScenarioError("summary", f"missing columns {missing}; expected the summary of cut_events")
    total = len(summary)
    out = []
    for etype in EVENT_TYPES + ("all",):
        s = summary if etype == "all" else summary[summary["event_type"] == etype]
        n = len(s)
        out.append(
            {
                "event_type": etype,
                "count": n,
                "per_hour": n * 3600.0 / duration,
                "fraction": n / total if total else float("nan"),
                "mean_n_vehicles": float(s["n_vehicles"].mean()) if n else float("nan"),
                "mean_max_on_deck": float(s["max_on_deck"].mean()) if n else float("nan"),
                "max_on_deck": int(s["max_on_deck"].max()) if n else 0,
                "mean_total_weight_kN": float(s["total_weight_kN"].mean()) if n else float("nan"),
                "max_total_weight_kN": float(s["total_weight_kN"].max()) if n else float("nan"),
            }
        )
    return pd.DataFrame(out)


def events_to_scenarios(
    vehicles_by_event: pd.DataFrame,
    bridge: dict,
    road: dict,
    solver: dict,
    output: dict,
    seed: int = 0,
    database=None,
) -> list[dict]:
    """One complete engine scenario (README, scenario format) per event.

    Parameters
    ----------
    vehicles_by_event : DataFrame
        From :func:`cut_events`.
    bridge, road, solver, output : dict
        The scenario sections, the same for every event.  Without ``road.approach_length``
        the approach is the events' lead-in length, so each event's first vehicle starts on
        the simulated road.
    seed : int
        Scenario seed (road roughness); the same for every event, as the bridge has one
        road surface.
    database : path, optional
        Vehicle database, also written into the scenarios as ``vehicle_database``.

    Returns
    -------
    list of dict
        Scenarios named ``event_<id>``, in event order, for :func:`bridgevbi.simulate`.
    """
    if not isinstance(vehicles_by_event, pd.DataFrame) or "event_id" not in vehicles_by_event:
        raise ScenarioError("vehicles_by_event", "expected the vehicles_by_event table of cut_events")
    for name, sec in (("bridge", bridge), ("road", road), ("solver", solver), ("output", output)):
        if not isinstance(sec, dict):
            raise ScenarioError(name, "expected a mapping (the scenario section)")
    length = vehicles_by_event.attrs.get("bridge_length_m")
    if length is not None and "spans" in bridge:
        try:
            total = math.fsum(float(s) for s in bridge["spans"])
        except (TypeError, ValueError):
            raise ScenarioError("bridge.spans", "expected span lengths [m]") from None
        if abs(total - float(length)) > 1e-9 * max(1.0, float(length)):
            raise ScenarioError(
                "bridge.spans",
                f"the spans add up to {total:g} m but the events were cut for a {float(length):g} m deck",
            )
    road = copy.deepcopy(road)
    if "approach_length" not in road:
        road["approach_length"] = float(vehicles_by_event.attrs.get("lead_in_length_m", DEFAULT_LEAD_IN))
    # Without its attrs: pandas deep-copies a frame's attrs into every column and row it hands
    # out (3.8 million deepcopy calls, most of the design stage's time on the default study),
    # and the rows' values are all a scenario takes.
    plain = vehicles_by_event.copy(deep=False)
    plain.attrs = {}
    validate_table(plain, "vehicles_by_event")
    db = load_vehicle_database(database)
    out = []
    # the rows of each event in table order, the events by id (as groupby(sort=True)),
    # taken from the table once
    records = list(plain[list(COLUMNS)].itertuples(index=False))
    ids = plain["event_id"].to_numpy()
    order = np.argsort(ids, kind="stable")
    event_ids, first = np.unique(ids[order], return_index=True)
    bounds = [*first.tolist(), ids.size]
    for k, eid in enumerate(event_ids):
        rows = [records[j] for j in order[bounds[k] : bounds[k + 1]]]
        scenario = {
            "name": f"event_{int(eid)}",
            "seed": int(seed),
            "bridge": copy.deepcopy(bridge),
            "vehicles": vehicles_from_records(rows, 0.0, db),
            "road": copy.deepcopy(road),
            "solver": copy.deepcopy(solver),
            "output": copy.deepcopy(output),
        }
        if database is not None:
            scenario["vehicle_database"] = str(database)
        out.append(scenario)
    return out
