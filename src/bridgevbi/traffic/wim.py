"""Measured traffic: a weigh-in-motion (WIM) style CSV into a traffic table.

The CSV has a header row and one vehicle per row with the columns (others are ignored and
named in the report):

==================  ===========================================================
``timestamp``       ISO 8601 date and time the front axle passed the station, e.g.
                    ``2024-05-01T08:00:03.250`` or with an offset ``…+08:00`` / ``Z``
                    (all rows naive, or all with an offset)
``lane``            lane index, integer >= 0
``direction``       +1 (towards +x) or -1
``speed``           speed [m/s], or [km/h] with ``speed_unit="km/h"``; > 0
``axle_spacings``   axle spacings [m], front to rear, ``;``-separated (n_axles − 1)
``axle_loads``      axle loads [kN], front to rear, ``;``-separated
==================  ===========================================================

The station is taken to be at the deck entry of each direction, so ``entry_time_s`` is the
time after the earliest record (``report["time_origin"]``).  Each vehicle is mapped to the
database model with the same number of axles whose spacings are nearest in the least-squares
sense (ties: the first in ``models`` order) among those that can carry the measured loads
(each axle load above the axle's own weight; for a tractor semi-trailer a positive kingpin
load) and whose weight range fits the record: gross weight within
[0.8 × tare, 1.3 × legal weight] of the class (database ``tare_weight``, ``legal_weight``;
the margins allow for WIM weighing errors of 10–15 %, COST 323 accuracy classes B(10)–C(15),
lighter tares than assumed and overloading; assumption).  A record that fits no class's
weight range is matched on geometry alone and listed in ``report["weight_outside_class"]``.
Two-axle records thus go to ``car``, ``van`` or ``M1`` by weight as well as wheelbase.  The
row keeps its measured spacings and loads, so the engine vehicle has the model's suspension
and masses on the measured geometry and loads.

**Misfit.** The RMS difference between the measured spacings and the model's,
``spacing_misfit_m`` (a table column and ``report["spacing_misfit_m"]``), says how well the
model's suspension layout stands for the vehicle.  Rows above ``misfit_warning_m`` (1.0 m by
default: most of a tandem spread, i.e. a different axle arrangement rather than a longer or
shorter vehicle of the same layout) are listed in ``report["misfits"]`` and announced with a
:class:`UserWarning`.

Bad rows (unreadable fields, impossible values, axle counts without a model) are reported
with their line numbers in the file (the header is line 1).  By default they raise one
:class:`ScenarioError` listing them, which ends with how to skip them (``skip_hint``: the
CLI says ``--skip-bad-rows``, a study ``bad_rows: skip``); with ``bad_rows="skip"`` they are
left out and listed in the report.
"""

from __future__ import annotations

import csv
import math
import warnings
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.traffic.sampler import TVDUM_CLASSES, legal_weight_kN
from bridgevbi.traffic.table import make_table
from bridgevbi.traffic.vehicles import representable
from bridgevbi.vehicles.database import load_vehicle_database

REQUIRED = ("timestamp", "lane", "direction", "speed", "axle_spacings", "axle_loads")
#: Default candidate models: the light vehicles and the TVDUM classes.
DEFAULT_MODELS = ("car", "van") + TVDUM_CLASSES
#: Gross weight range of a class, as factors of its tare and legal weight (module docstring).
WEIGHT_BAND = (0.8, 1.3)
DEFAULT_MISFIT_WARNING = 1.0  # [m] RMS spacing misfit (module docstring)
_SPEED_FACTOR = {"m/s": 1.0, "km/h": 1.0 / 3.6}
_MAX_SPACING = 30.0  # [m]; larger values are taken as a unit error (mm, cm)
_MAX_LISTED = 50


class _Bad(Exception):
    pass


def _numbers(text: str, name: str, unit: str) -> list[float]:
    parts = [p.strip() for p in text.split(";")] if text.strip() else []
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise _Bad(f"{name}: expected ';'-separated numbers [{unit}], got {text!r}") from None
    if not all(math.isfinite(v) and v > 0 for v in vals):
        raise _Bad(f"{name}: expected positive finite numbers [{unit}], got {text!r}")
    return vals


def _parse_row(rec: dict, speed_factor: float) -> dict:
    ts = rec["timestamp"].strip()
    try:
        stamp = datetime.fromisoformat(ts.replace("Z", "+00:00") if ts.endswith("Z") else ts)
    except ValueError:
        raise _Bad(f"timestamp: expected ISO 8601 (e.g. 2024-05-01T08:00:03.25), got {ts!r}") from None
    try:
        lane = int(rec["lane"].strip())
    except ValueError:
        raise _Bad(f"lane: expected an integer >= 0, got {rec['lane']!r}") from None
    if lane < 0:
        raise _Bad(f"lane: expected an integer >= 0, got {lane}")
    try:
        direction = int(rec["direction"].strip())
    except ValueError:
        direction = None
    if direction not in (1, -1):
        raise _Bad(f"direction: expected 1 or -1, got {rec['direction']!r}")
    try:
        speed = float(rec["speed"]) * speed_factor
    except ValueError:
        raise _Bad(f"speed: expected a number, got {rec['speed']!r}") from None
    if not (math.isfinite(speed) and speed > 0):
        raise _Bad(f"speed: expected a positive speed, got {rec['speed']!r}")
    spacings = _numbers(rec["axle_spacings"], "axle_spacings", "m")
    loads = _numbers(rec["axle_loads"], "axle_loads", "kN")
    if len(loads) < 1:
        raise _Bad("axle_loads: expected at least one axle load [kN]")
    if len(spacings) != len(loads) - 1:
        raise _Bad(
            f"axle_spacings: expected {len(loads) - 1} spacings for {len(loads)} axle loads, "
            f"got {len(spacings)}"
        )
    if any(s > _MAX_SPACING for s in spacings):
        raise _Bad(
            f"axle_spacings: {max(spacings)} m is not a plausible axle spacing "
            f"(> {_MAX_SPACING:g} m); expected metres"
        )
    return {
        "stamp": stamp,
        "lane": lane,
        "direction": direction,
        "speed": speed,
        "spacings": spacings,
        "loads": loads,
    }


def _in_weight_band(entry: dict, gross_kN: float) -> bool:
    """Whether a gross weight [kN] lies in the class's range (True without tare/legal data)."""
    if "tare_weight" not in entry or "legal_weight" not in entry:
        return True
    return (
        WEIGHT_BAND[0] * entry["tare_weight"] / 1e3
        <= gross_kN
        <= WEIGHT_BAND[1] * entry["legal_weight"] / 1e3
    )


def _nearest_model(spacings, loads_kN, candidates, db) -> tuple[str, float, bool]:
    """(model id, RMS spacing misfit [m], whether the weight fits the class) of the nearest
    representable model, preferring those whose weight range holds the record."""
    n = len(loads_kN)
    same = [m for m in candidates if len(db[m]["parameters"]["axle_loads"]) == n]
    if not same:
        counts = sorted({len(db[m]["parameters"]["axle_loads"]) for m in candidates})
        raise _Bad(f"axle_loads: no database model with {n} axles (models have {counts})")
    s = np.asarray(spacings, float)
    misfit = [
        float(np.sqrt(np.mean((s - np.asarray(db[m]["parameters"]["axle_spacings"])) ** 2))) if n > 1 else 0.0
        for m in same
    ]
    gross = math.fsum(loads_kN)
    fits = [_in_weight_band(db[m], gross) for m in same]
    reasons, fallback = [], None
    # stable sort: weight-compatible classes first, then by misfit, ties in ``models`` order
    for k in sorted(range(len(same)), key=lambda i: (not fits[i], misfit[i])):
        m = same[k]
        why = representable(db[m], [1e3 * v for v in loads_kN], spacings)
        if why is None:
            if fits[k]:
                return m, misfit[k], True
            if fallback is None:
                fallback = (m, misfit[k], False)
        else:
            reasons.append(f"{m}: {why}")
    if fallback is not None:
        return fallback
    raise _Bad("axle_loads: no model with this axle count can carry the loads (" + "; ".join(reasons) + ")")


#: Above these the record is probably in another unit: 45 m/s (162 km/h) for a median
#: speed, 300 kN for one axle (legal single axles are 100-130 kN; 300 kN is a heavy permit
#: load's, e.g. a 30 t axle line).
PLAUSIBLE_SPEED_MPS = 45.0
PLAUSIBLE_AXLE_LOAD_KN = 300.0


def read_wim_csv(
    path,
    bad_rows: str = "error",
    speed_unit: str = "m/s",
    bridge_length: float = 0.0,
    models=None,
    database=None,
    misfit_warning_m: float = DEFAULT_MISFIT_WARNING,
    skip_hint: str = "read_wim_csv(..., bad_rows='skip')",
):
    """Read a WIM-style CSV into a traffic table.

    Parameters
    ----------
    path : str or Path
        The CSV file (columns in the module docstring).
    bad_rows : {"error", "skip"}
        Raise one ScenarioError listing every bad row (default), or leave them out.
    speed_unit : {"m/s", "km/h"}
        Unit of the ``speed`` column.
    bridge_length : float
        Deck length [m]; sets ``position_m`` of direction −1 vehicles.
    models : list of str, optional
        Candidate database ids (default :data:`DEFAULT_MODELS`: car, van, M1–M7).
    database : path, optional
        Vehicle database.
    misfit_warning_m : float
        RMS spacing misfit [m] above which a row is listed in ``report["misfits"]`` and a
        warning is issued.
    skip_hint : str
        How the caller skips bad rows, named at the end of the bad-row error (the CLI passes
        ``--skip-bad-rows``, a study its ``bad_rows: skip`` key).

    Returns
    -------
    table : DataFrame
        The traffic table, sorted by entry time and lane, with the extra columns
        ``loaded_fraction`` (gross weight / the model's legal weight [-]) and
        ``spacing_misfit_m`` [m]; ``attrs``: ``source`` ("wim"), ``file``, ``time_origin``
        (ISO 8601), ``bridge_length_m``, ``wim_report`` (the counts of the report).
    report : dict
        ``rows`` (data rows read), ``vehicles`` (in the table), ``bad_rows`` (list of
        ``{"line", "message"}``), ``skipped`` (bad rows left out), ``models`` (vehicles per
        model), ``spacing_misfit_m`` (RMS misfit of each table row's spacings to its model,
        in table order), ``misfits`` (``{"line", "model", "misfit_m"}`` of the rows above
        ``misfit_warning_m``), ``weight_outside_class`` (lines whose weight fits no
        candidate class's range), ``ignored_columns``, ``time_origin``, ``speed_unit``.
    """
    if bad_rows not in ("error", "skip"):
        raise ScenarioError("bad_rows", f"expected 'error' or 'skip', got {bad_rows!r}")
    if speed_unit not in _SPEED_FACTOR:
        raise ScenarioError("speed_unit", f"expected one of {sorted(_SPEED_FACTOR)}, got {speed_unit!r}")
    try:
        bridge_length = float(bridge_length)
    except (TypeError, ValueError):
        bridge_length = float("nan")
    if not (math.isfinite(bridge_length) and bridge_length >= 0):
        raise ScenarioError("bridge_length", "expected a deck length >= 0 [m]")
    try:
        misfit_warning_m = float(misfit_warning_m)
    except (TypeError, ValueError):
        misfit_warning_m = float("nan")
    if not misfit_warning_m >= 0:
        raise ScenarioError("misfit_warning_m", "expected an RMS spacing misfit >= 0 [m]")
    db = load_vehicle_database(database)
    candidates = list(models) if models is not None else [m for m in DEFAULT_MODELS if m in db]
    for m in candidates:
        if m not in db or "axle_loads" not in db[m]["parameters"]:
            raise ScenarioError(
                "models",
                f"{m!r} is not a database vehicle defined by axle loads; expected ids of {sorted(db)}",
            )
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("wim", f"file not found: {path}")

    try:
        path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ScenarioError(str(path), f"not UTF-8 text (byte {exc.start}); save the file as UTF-8") from None
    good: list[dict[str, Any]] = []
    bad: list[dict[str, Any]] = []
    with open(path, newline="", encoding="utf-8-sig") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None:
            raise ScenarioError(
                str(path), "empty file; expected a header with columns " + ", ".join(REQUIRED)
            )
        header = [h.strip() for h in header]
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            raise ScenarioError(str(path), f"line 1: missing columns {missing}; expected {list(REQUIRED)}")
        col = {c: header.index(c) for c in REQUIRED}
        n_rows = 0
        for fields in reader:
            line = reader.line_num
            if not fields or all(not f.strip() for f in fields):
                continue
            n_rows += 1
            try:
                if len(fields) != len(header):
                    raise _Bad(f"expected {len(header)} fields, got {len(fields)}")
                rec = _parse_row({c: fields[i] for c, i in col.items()}, _SPEED_FACTOR[speed_unit])
                rec["model"], rec["misfit"], rec["weight_fits"] = _nearest_model(
                    rec["spacings"], rec["loads"], candidates, db
                )
                rec["line"] = line
                good.append(rec)
            except _Bad as exc:
                bad.append({"line": line, "message": str(exc)})
    aware = [r["stamp"].tzinfo is not None for r in good]
    if good and any(aware) and not all(aware):
        kind = aware[0]
        for r, a in zip(list(good), aware):
            if a != kind:
                bad.append(
                    {
                        "line": r["line"],
                        "message": "timestamp: mixes times with and without a UTC "
                        "offset; give all rows the same form",
                    }
                )
                good.remove(r)
        bad.sort(key=lambda b: b["line"])
    if bad and bad_rows == "error":
        listed = "; ".join(f"line {b['line']}: {b['message']}" for b in bad[:_MAX_LISTED])
        more = f"; and {len(bad) - _MAX_LISTED} more" if len(bad) > _MAX_LISTED else ""
        raise ScenarioError(str(path), f"{len(bad)} bad row(s): {listed}{more} ({skip_hint} leaves them out)")
    if not good:
        first = f" (first: line {bad[0]['line']}: {bad[0]['message']})" if bad else ""
        raise ScenarioError(str(path), f"no usable record: {n_rows} data row(s), all bad{first}")
    speeds = np.array([r["speed"] for r in good], dtype=float)
    if np.median(speeds) > PLAUSIBLE_SPEED_MPS:
        warn_input(
            str(path),
            f"the median speed is {np.median(speeds):.4g} m/s "
            f"({3.6 * np.median(speeds):.4g} km/h), above {PLAUSIBLE_SPEED_MPS:g} m/s: the "
            f"speed column looks like km/h (speed unit {speed_unit})",
        )
    heavy = [r["line"] for r in good if max(r["loads"]) > PLAUSIBLE_AXLE_LOAD_KN]
    if heavy:
        warn_input(
            str(path),
            f"{len(heavy)} record(s) have an axle load above {PLAUSIBLE_AXLE_LOAD_KN:g} kN "
            f"(first: line {heavy[0]}): axle loads are in kN (tonnes x 9.81)",
        )
    origin = min((r["stamp"] for r in good), default=None)
    t = np.array([(r["stamp"] - origin).total_seconds() for r in good], dtype=float)
    lanes = np.array([r["lane"] for r in good], dtype=int)
    order = np.lexsort((lanes, t)) if good else np.zeros(0, dtype=int)
    rows = [good[i] for i in order]
    t = t[order]
    v = np.array([r["speed"] for r in rows], dtype=float)
    d = np.array([r["direction"] for r in rows], dtype=int)
    cols = {
        "vehicle_id": np.arange(len(rows)),
        "lane": lanes[order],
        "direction": d,
        "model": [r["model"] for r in rows],
        "gross_weight_kN": [math.fsum(r["loads"]) for r in rows],
        "axle_loads_kN": [r["loads"] for r in rows],
        "axle_spacings_m": [r["spacings"] for r in rows],
        "speed_mps": v,
        "entry_time_s": t,
        "position_m": np.where(d > 0, -v * t, bridge_length + v * t),
    }
    origin_text = origin.isoformat() if origin is not None else None
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["model"]] = counts.get(r["model"], 0) + 1
    misfits = [
        {"line": r["line"], "model": r["model"], "misfit_m": r["misfit"]}
        for r in rows
        if r["misfit"] > misfit_warning_m
    ]
    outside = sorted(r["line"] for r in rows if not r["weight_fits"])
    report = {
        "rows": n_rows,
        "vehicles": len(rows),
        "bad_rows": bad,
        "skipped": len(bad) if bad_rows == "skip" else 0,
        "models": counts,
        "spacing_misfit_m": [r["misfit"] for r in rows],
        "misfits": misfits,
        "weight_outside_class": outside,
        "ignored_columns": [h for h in header if h not in REQUIRED],
        "time_origin": origin_text,
        "speed_unit": speed_unit,
    }
    if misfits:
        worst = max(misfits, key=lambda x: x["misfit_m"])
        warnings.warn(
            f"{path}: {len(misfits)} record(s) fit their model's axle spacings worse than "
            f"{misfit_warning_m:g} m RMS (worst: line {worst['line']}, {worst['model']}, "
            f"{worst['misfit_m']:.2f} m); see report['misfits']",
            UserWarning,
            stacklevel=2,
        )
    summary = {
        "rows": n_rows,
        "vehicles": len(rows),
        "skipped": report["skipped"],
        "models": counts,
        "misfit_warning_m": misfit_warning_m,
        "n_misfits": len(misfits),
        "misfit_lines": [x["line"] for x in misfits][:_MAX_LISTED],
        "n_weight_outside_class": len(outside),
        "bad_lines": [b["line"] for b in bad][:_MAX_LISTED],
    }
    legal = np.array([legal_weight_kN(db[r["model"]]) for r in rows], dtype=float)
    table = make_table(
        cols,
        attrs={
            "source": "wim",
            "file": str(path),
            "time_origin": origin_text,
            "bridge_length_m": bridge_length,
            "wim_report": summary,
        },
        extra={
            "loaded_fraction": ("float64", np.asarray(cols["gross_weight_kN"], float) / legal),
            "spacing_misfit_m": ("float64", [r["misfit"] for r in rows]),
        },
    )
    return table, report
