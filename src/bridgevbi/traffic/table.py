"""The traffic table: one row per vehicle of a traffic stream, and its files.

A traffic table is a :class:`pandas.DataFrame` with exactly these columns (units in the
names):

=================  =========  ==============================================================
column             dtype      meaning
=================  =========  ==============================================================
``vehicle_id``     int64      identifier, unique in the table
``lane``           int64      lane index (the scenario's ``vehicles[].lane``)
``direction``      int64      +1 travels towards +x, −1 towards −x
``model``          str        vehicle database id (``M1`` … ``M7``, ``DIVINE_steel`` …)
``gross_weight_kN`` float64   gross vehicle weight [kN]
``axle_loads_kN``  list       static axle loads [kN], front to rear
``axle_spacings_m`` list      axle spacings [m], front to rear (n_axles − 1 entries)
``speed_mps``      float64    constant speed [m/s], > 0
``entry_time_s``   float64    time [s] after the stream start at which the front axle reaches
                              the deck's entry end in its direction of travel (x = 0 for
                              direction +1, x = bridge length for −1)
``position_m``     float64    front-axle x [m] at t = 0 of the stream, on a road whose deck
                              starts at x = 0: −speed·entry_time for +1,
                              bridge_length + speed·entry_time for −1
=================  =========  ==============================================================

``entry_time_s`` is the primary quantity; ``position_m`` follows from it and the bridge
length the table was made for (``table.attrs["bridge_length_m"]``).  Tables may carry
further scalar columns: ``loaded_fraction`` (gross weight over the class's legal weight
[-], from the sampler and the WIM reader), ``spacing_misfit_m`` (WIM: RMS misfit [m] of the
measured axle spacings to the matched model's), ``event_id`` (the events of
:mod:`bridgevbi.traffic.events`); :func:`bridgevbi.traffic.events.cut_events` keeps them.

Files: Parquet (lists stored natively; the units and ``table.attrs`` in the schema metadata
under the key ``bridgevbi``, the unit of each column also in its field metadata) or CSV
(lists as ``;``-joined numbers, floats written with ``repr`` so they read back bit for bit;
a first line ``# bridgevbi: {json}`` holds the same metadata).  Both readers return a frame
identical to the one written.  Files are written to a temporary file beside the destination
and renamed onto it, so a failed write never leaves a partial file.

:func:`bridgevbi.traffic.vehicles.table_to_vehicles` turns rows into engine scenario vehicles.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from bridgevbi.errors import ScenarioError
from bridgevbi.io import write_atomic
from bridgevbi.vehicles.database import load_vehicle_database

#: The columns of a traffic table, in order.
COLUMNS = (
    "vehicle_id",
    "lane",
    "direction",
    "model",
    "gross_weight_kN",
    "axle_loads_kN",
    "axle_spacings_m",
    "speed_mps",
    "entry_time_s",
    "position_m",
)


#: Unit of each column.
UNITS = {
    "vehicle_id": "-",
    "lane": "-",
    "direction": "+1 towards +x, -1 towards -x",
    "model": "vehicle database id",
    "gross_weight_kN": "kN",
    "axle_loads_kN": "kN",
    "axle_spacings_m": "m",
    "speed_mps": "m/s",
    "entry_time_s": "s",
    "position_m": "m",
    "event_id": "-",
    "stream_entry_time_s": "s",
    "loaded_fraction": "1 (gross weight / legal weight of the class)",
    "spacing_misfit_m": "m (RMS of measured minus model axle spacings)",
}


_DTYPES = {
    "vehicle_id": "int64",
    "lane": "int64",
    "direction": "int64",
    "model": "str",
    "gross_weight_kN": "float64",
    "axle_loads_kN": "list",
    "axle_spacings_m": "list",
    "speed_mps": "float64",
    "entry_time_s": "float64",
    "position_m": "float64",
}


_FORMAT = "bridgevbi.traffic_table"


_META_KEY = b"bridgevbi"


def _series(values, kind: str, name: str) -> pd.Series:
    if kind == "list":
        return pd.Series([[float(x) for x in v] for v in values], dtype=object, name=name)
    if kind == "str":
        return pd.Series([str(v) for v in values], dtype=str, name=name)
    if kind == "bool":
        return pd.Series(np.asarray(values, dtype=bool), name=name)
    return pd.Series(np.asarray(values, dtype=kind), name=name)


def make_table(columns: dict, attrs: dict | None = None, extra: dict | None = None) -> pd.DataFrame:
    """A traffic table from ``{column: values}`` with the documented dtypes.

    Parameters
    ----------
    columns : dict
        One sequence per column of :data:`COLUMNS` (lists of floats for the list columns).
    attrs : dict, optional
        JSON-serialisable metadata kept in ``table.attrs`` and in the files.
    extra : dict, optional
        Further columns ``{name: (kind, values)}``, kind one of int64, float64, str, bool.
    """
    missing = [c for c in COLUMNS if c not in columns]
    if missing:
        raise ScenarioError("table", f"missing columns {missing}; a traffic table has {list(COLUMNS)}")
    data = {c: _series(columns[c], _DTYPES[c], c) for c in COLUMNS}
    for name, (kind, values) in (extra or {}).items():
        data[name] = _series(values, kind, name)
    df = pd.DataFrame(data)
    df.attrs.update(attrs or {})
    return df


def _kind(series: pd.Series) -> str:
    if series.name in _DTYPES:
        return _DTYPES[series.name]
    if pd.api.types.is_bool_dtype(series):
        return "bool"
    if pd.api.types.is_integer_dtype(series):
        return "int64"
    if pd.api.types.is_float_dtype(series):
        return "float64"
    first = next((v for v in series if v is not None), None)
    if isinstance(first, (list, tuple, np.ndarray)):
        return "list"
    if first is None or isinstance(first, str):
        return "str"
    raise ScenarioError(f"table.{series.name}", f"unsupported column type {series.dtype}")


def validate_table(table, key: str = "table") -> pd.DataFrame:
    """Check that ``table`` is a traffic table (columns, types, physical consistency).

    Returns the table; raises :class:`ScenarioError` naming ``key[row].column``.
    """
    if not isinstance(table, pd.DataFrame):
        raise ScenarioError(key, "expected a pandas DataFrame (a traffic table)")
    missing = [c for c in COLUMNS if c not in table.columns]
    if missing:
        raise ScenarioError(key, f"missing columns {missing}; a traffic table has {list(COLUMNS)}")
    if table["vehicle_id"].duplicated().any():
        dup = table["vehicle_id"][table["vehicle_id"].duplicated()].iloc[0]
        raise ScenarioError(f"{key}.vehicle_id", f"duplicate vehicle_id {dup}; expected unique ids")

    def first_bad(mask, column, message):
        bad = np.nonzero(mask)[0]
        if bad.size:
            i = int(bad[0])
            raise ScenarioError(f"{key}[{i}].{column}", f"{message}, got {table[column].iloc[i]!r}")

    for column in ("vehicle_id", "lane", "direction"):
        if not pd.api.types.is_integer_dtype(table[column]):
            raise ScenarioError(f"{key}.{column}", f"expected integers, got dtype {table[column].dtype}")
    first_bad(~np.isin(table["direction"].to_numpy(), (1, -1)), "direction", "expected 1 or -1")
    first_bad(table["lane"].to_numpy() < 0, "lane", "expected an integer >= 0")
    for column in ("gross_weight_kN", "speed_mps", "entry_time_s", "position_m"):
        if not pd.api.types.is_float_dtype(table[column]):
            raise ScenarioError(f"{key}.{column}", f"expected numbers, got dtype {table[column].dtype}")
        first_bad(~np.isfinite(table[column].to_numpy()), column, "expected a finite number")
    first_bad(~(table["speed_mps"].to_numpy() > 0), "speed_mps", "expected a speed > 0 [m/s]")
    gross = table["gross_weight_kN"].to_numpy()
    for i, (loads, spac) in enumerate(zip(table["axle_loads_kN"], table["axle_spacings_m"])):
        k = f"{key}[{i}]"
        try:
            loads = [float(x) for x in loads]
            ok = len(loads) >= 1 and all(0 < x < math.inf for x in loads)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ScenarioError(f"{k}.axle_loads_kN", "expected a list of positive axle loads [kN]")
        try:
            spac = [float(x) for x in spac]
            ok = len(spac) == len(loads) - 1 and all(0 < x < math.inf for x in spac)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ScenarioError(
                f"{k}.axle_spacings_m",
                f"expected {len(loads) - 1} positive spacings [m] (one fewer than the axles)",
            )
        total = math.fsum(loads)
        if not abs(gross[i] - total) <= 1e-9 * max(gross[i], 1.0):
            raise ScenarioError(
                f"{k}.gross_weight_kN", f"expected the sum of the axle loads {total!r} kN, got {gross[i]!r}"
            )
    return table


def _metadata(df: pd.DataFrame) -> dict:
    kinds = {c: _kind(df[c]) for c in df.columns}
    try:
        attrs = json.loads(json.dumps(df.attrs))
    except (TypeError, ValueError):
        raise ScenarioError("table.attrs", "expected JSON-serialisable metadata") from None
    return {
        "format": _FORMAT,
        "version": 1,
        "columns": list(df.columns),
        "dtypes": kinds,
        "units": {c: UNITS[c] for c in df.columns if c in UNITS},
        "attrs": attrs,
    }


def _atomic(path, write) -> Path:
    """Call ``write(tmp_path)`` and rename the result onto ``path`` (bridgevbi.io)."""
    return write_atomic(path, write)


def _format_of(path, fmt):
    fmt = fmt or Path(path).suffix.lower().lstrip(".")
    if fmt in ("parquet", "pq"):
        return "parquet"
    if fmt == "csv":
        return "csv"
    raise ScenarioError("output", f"{path}: expected a .parquet or .csv file (or give format)")


def write_frame(df: pd.DataFrame, path, format: str | None = None) -> Path:
    """Write any frame of scalar and list-of-float columns atomically (Parquet or CSV)."""
    meta = _metadata(df)
    if _format_of(path, format) == "parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        arrow_type = {
            "int64": pa.int64(),
            "float64": pa.float64(),
            "bool": pa.bool_(),
            "str": pa.string(),
            "list": pa.list_(pa.float64()),
        }
        fields, arrays = [], []
        for c in df.columns:
            kind = meta["dtypes"][c]
            values = df[c].tolist() if kind in ("list", "str") else df[c].to_numpy()
            if kind == "list":
                values = [[float(x) for x in v] for v in values]
            unit = meta["units"].get(c)
            fields.append(pa.field(c, arrow_type[kind], metadata={"unit": unit} if unit else None))
            arrays.append(pa.array(values, type=arrow_type[kind]))
        schema = pa.schema(fields, metadata={_META_KEY: json.dumps(meta)})
        table = pa.Table.from_arrays(arrays, schema=schema)
        return _atomic(path, lambda tmp: pq.write_table(table, tmp))

    def cell(v, kind):
        if kind == "list":
            return ";".join(repr(float(x)) for x in v)
        if kind == "float64":
            return repr(float(v))
        return str(v)

    def write(tmp):
        with open(tmp, "w", newline="") as fh:
            fh.write("# bridgevbi: " + json.dumps(meta) + "\n")
            w = csv.writer(fh)
            w.writerow(df.columns)
            kinds = [meta["dtypes"][c] for c in df.columns]
            for row in df.itertuples(index=False):
                w.writerow([cell(v, k) for v, k in zip(row, kinds)])

    return _atomic(path, write)


def _parse_cell(text: str, kind: str, key: str):
    try:
        if kind == "list":
            return [float(x) for x in text.split(";")] if text.strip() else []
        if kind == "float64":
            return float(text)
        if kind == "int64":
            return int(text)
        if kind == "bool":
            if text not in ("True", "False"):
                raise ValueError
            return text == "True"
        return text
    except ValueError:
        raise ScenarioError(key, f"expected {kind}, got {text!r}") from None


def read_frame(path) -> pd.DataFrame:
    """Read a frame written by :func:`write_frame` (the same dtypes and ``attrs``)."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("table", f"file not found: {path}")
    fmt = _format_of(path, None)
    if fmt == "parquet":
        import pyarrow.parquet as pq

        try:
            table = pq.read_table(path)
        except Exception as exc:  # pyarrow raises several types for broken files
            raise ScenarioError("table", f"{path}: not a readable Parquet file ({exc})") from None
        raw = (table.schema.metadata or {}).get(_META_KEY)
        meta = json.loads(raw) if raw else {}
        kinds = meta.get("dtypes", {})
        data = {}
        for c in table.column_names:
            kind = kinds.get(c) or _DTYPES.get(c)
            col = table.column(c)
            if kind is None:
                kind = (
                    "list"
                    if str(col.type).startswith(("list", "large_list"))
                    else ("str" if str(col.type) in ("string", "large_string") else None)
                )
            values = col.to_pylist() if kind in ("list", "str") or kind is None else col.to_numpy()
            data[c] = _series(values, kind, c) if kind else pd.Series(values, name=c)
        df = pd.DataFrame(data)
    else:
        with open(path, newline="") as fh:
            first = fh.readline()
            meta = {}
            if first.startswith("# bridgevbi:"):
                meta = json.loads(first[len("# bridgevbi:") :])
            else:
                fh.seek(0)
            reader = csv.reader(fh)
            header = next(reader, None)
            if header is None:
                raise ScenarioError("table", f"{path}: empty CSV file")
            kinds = [meta.get("dtypes", {}).get(c) or _DTYPES.get(c, "str") for c in header]
            cols: list[list[object]] = [[] for _ in header]
            for row in reader:
                if len(row) != len(header):
                    raise ScenarioError(
                        "table",
                        f"{path}, line {reader.line_num}: expected {len(header)} fields, got {len(row)}",
                    )
                for j, (text, kind) in enumerate(zip(row, kinds)):
                    cols[j].append(_parse_cell(text, kind, f"{path}, line {reader.line_num}, {header[j]}"))
        df = pd.DataFrame({c: _series(v, k, c) for c, v, k in zip(header, cols, kinds)})
    if meta.get("columns"):
        df = df[meta["columns"]]
    df.attrs.update(meta.get("attrs", {}))
    return df


def write_table(table: pd.DataFrame, path, format: str | None = None) -> Path:
    """Validate and write a traffic table to ``path`` (``.parquet`` or ``.csv``), atomically."""
    validate_table(table)
    return write_frame(table, path, format)


def read_table(path) -> pd.DataFrame:
    """Read and validate a traffic table written by :func:`write_table`."""
    return validate_table(read_frame(path), key=str(path))


def loaded_fractions(table: pd.DataFrame, database=None) -> np.ndarray:
    """Each vehicle's gross weight over its class's legal weight [-]: the table's
    ``loaded_fraction`` column, or (tables written without it) from the database's
    ``legal_weight``; NaN for a class without one."""
    if "loaded_fraction" in table.columns:
        return table["loaded_fraction"].to_numpy(float)
    db = load_vehicle_database(database)
    legal = np.array([float(db.get(m, {}).get("legal_weight", np.nan)) / 1e3 for m in table["model"]])
    return table["gross_weight_kN"].to_numpy(float) / legal
