"""Import of modal models exported from finite-element programs (ANSYS, SAP2000, OpenSees).

Two formats carry the same content; see README "Modal file format".

NetCDF (``*.nc``), variables (the layout of :meth:`ModalBridge.to_dataset`):
    ``frequency(mode)`` [Hz]; ``mode_shape(lane, x, mode)`` or ``mode_shape(x, mode)``
    (vertical ordinates along each lane's wheel path, upward positive); optional
    ``damping_ratio(mode)`` [-], ``modal_mass(mode)`` [kg] (then the shapes are divided by
    √modal_mass so that φᵀMφ = 1), ``mode_slope``, ``mode_moment(lane, x, mode)``
    [N m per unit q], ``influence_displacement`` / ``influence_bending_moment``
    ``(lane, influence_station, x)``.

CSV, a mapping ``{shapes: FILE, frequencies: FILE, influence: FILE, moments: FILE,
mass_per_length: m}`` (the last three optional):
    ``shapes``: columns ``lane`` (optional, default 0), ``x`` [m], then one column per mode
    named ``mode_1``, ``mode_2``, … ; ``frequencies``: columns ``mode``, ``frequency`` [Hz],
    optional ``damping_ratio``, ``modal_mass`` [kg]; ``influence``: long format with columns
    ``lane``, ``response`` (``displacement`` or ``bending_moment``), ``station`` [m],
    ``x`` [m], ``value`` (response at ``station`` per unit downward force at ``x``);
    ``moments``: the layout of ``shapes`` with the modal bending moments (sagging positive,
    per unit modal coordinate of the shapes as given; divided by √modal_mass like them);
    ``mass_per_length`` [kg/m], one value or one per span: the mass that turns moment
    influence lines into modal moments when ``moments`` is not given (default: inferred
    from the orthonormality of the modes, see :mod:`bridgevbi.bridge`, eq. 3–4).

Slopes, when not given, come from a not-a-knot cubic spline through the ordinates.  All
input is checked; problems raise :class:`~bridgevbi.errors.ScenarioError` naming the file
and the field.  Plausibility: a deck longer than :data:`~bridgevbi.bridge.LONGEST_DECK`
(x in millimetres) is refused; shapes that imply an implausible mass per length (not
mass-normalised, no ``modal_mass``) give a :class:`~bridgevbi.bridge.ModalModelWarning`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypedDict

import numpy as np
import pandas as pd
import scipy.interpolate
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from bridgevbi.bridge.modal import (
    LONGEST_DECK,
    RESPONSES,
    STATION_TOLERANCE,
    FloatArray,
    IntArray,
    ModalBridge,
    _fmt,
    detect_supports,
)
from bridgevbi.bridge.normalisation import (
    check_normalisation,
    with_moments_from_influence,
)
from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.validate import check_keys


def spline_slopes(x: FloatArray, mode_shape: FloatArray) -> FloatArray:
    """dφ/dx from a cubic spline through the ordinates, per lane and mode.

    Parameters
    ----------
    x : ndarray (n_points,) [m]
    mode_shape : ndarray (n_lanes, n_points, n_modes)
    """
    slope: FloatArray
    if x.size < 4:
        slope = np.gradient(mode_shape, x, axis=1)
        return slope
    spline = scipy.interpolate.CubicSpline(x, mode_shape, axis=1)
    slope = spline(x, 1)
    return slope


class ModalArrays(TypedDict):
    """The checked arrays of a modal model (:func:`validate_modal_arrays`)."""

    x: FloatArray  # (n_points,) [m], increasing
    frequency: FloatArray  # (n_modes,) [Hz], ascending
    damping_ratio: FloatArray  # (n_modes,) [-]
    mode_shape: FloatArray  # (n_lanes, n_points, n_modes) [kg^-1/2], mass-normalised
    order: IntArray  # the modes' sort permutation (file order -> ascending)


def validate_modal_arrays(
    x: ArrayLike,
    frequency: ArrayLike,
    mode_shape: ArrayLike,
    damping_ratio: ArrayLike | None = None,
    modal_mass: ArrayLike | None = None,
    key: str = "modal_file",
    frequency_key: str | None = None,
    rotation_shape: ArrayLike | None = None,
    lateral_shape: ArrayLike | None = None,
) -> ModalArrays:
    """Check and normalise the arrays of a modal model.

    ``rotation_shape`` and ``lateral_shape`` (x, mode), a spine model's rotations and
    lateral ordinates in file order: a mode with them but no vertical ordinate is a
    torsional or lateral mode (which tyres with lateral springs excite), not a missing column.

    ``key`` prefixes the errors of ``x`` and ``mode_shape``; ``frequency_key`` (default
    ``key``) those of ``frequency``, ``damping_ratio`` and ``modal_mass``, which a CSV model
    gives in its own file.

    Returns a dict (:class:`ModalArrays`) with ``x``, ``frequency``, ``damping_ratio``,
    ``mode_shape`` (3-D, mass-normalised, modes sorted by frequency) and ``order`` (the
    sort permutation).
    """
    fkey = key if frequency_key is None else frequency_key
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ScenarioError(f"{key}.x", "expected at least two stations [m] in a 1-D array")
    if not np.all(np.isfinite(x)):
        raise ScenarioError(f"{key}.x", "stations must be finite numbers [m]")
    dx = np.diff(x)
    if np.any(dx == 0):
        dup = x[1:][dx == 0][0]
        raise ScenarioError(f"{key}.x", f"duplicate station x = {dup:g} m")
    if np.any(dx < 0):
        raise ScenarioError(f"{key}.x", "stations must be sorted in increasing x")
    if x[-1] - x[0] > LONGEST_DECK:
        raise ScenarioError(
            f"{key}.x",
            f"the deck would be {x[-1] - x[0]:.6g} m long "
            f"(x = {x[0]:g} .. {x[-1]:g}); x must be in metres "
            f"(decks over {LONGEST_DECK:g} m are refused)",
        )
    freq = np.atleast_1d(np.asarray(frequency, dtype=float))
    if freq.ndim != 1 or freq.size == 0:
        raise ScenarioError(f"{fkey}.frequency", "expected a 1-D array of frequencies [Hz]")
    if not np.all(np.isfinite(freq)) or np.any(freq <= 0):
        raise ScenarioError(f"{fkey}.frequency", "frequencies must be finite and positive [Hz]")
    shape = np.asarray(mode_shape, dtype=float)
    if shape.ndim == 2:
        shape = shape[None]
    if shape.ndim != 3 or shape.shape[1:] != (x.size, freq.size):
        raise ScenarioError(
            f"{key}.mode_shape",
            f"expected shape (lane, x, mode) = (n_lanes, {x.size}, {freq.size}), got "
            f"{tuple(np.asarray(mode_shape).shape)}",
        )
    if not np.all(np.isfinite(shape)):
        raise ScenarioError(f"{key}.mode_shape", "mode shape ordinates must be finite")
    moving = np.any(shape != 0.0, axis=(0, 1))
    for other in (rotation_shape, lateral_shape):
        if other is not None and np.shape(other) == (x.size, freq.size):
            moving |= np.any(np.asarray(other, float) != 0.0, axis=0)
    still = np.flatnonzero(~moving)
    if still.size:
        # a vertical shape that is zero along every lane: a lateral or torsional mode of a
        # spatial model (it does not act in the planar engine), or columns left empty
        warn_input(
            f"{key}.mode_shape",
            f"mode(s) {', '.join(str(int(m) + 1) for m in still)} (of {freq.size}, in file order) "
            "have no vertical ordinate along any lane, so no vehicle excites them; check "
            "that the file is complete",
        )
    if damping_ratio is None:
        zeta = np.zeros(freq.size)
    else:
        zeta = np.atleast_1d(np.asarray(damping_ratio, dtype=float))
        if zeta.size == 1:
            zeta = np.repeat(zeta, freq.size)
        if zeta.shape != freq.shape or not np.all(np.isfinite(zeta)) or np.any(zeta < 0) or np.any(zeta >= 1):
            raise ScenarioError(f"{fkey}.damping_ratio", f"expected {freq.size} finite ratios in [0, 1)")
    if modal_mass is not None:
        mm = np.atleast_1d(np.asarray(modal_mass, dtype=float))
        if mm.shape != freq.shape or not np.all(np.isfinite(mm)) or np.any(mm <= 0):
            raise ScenarioError(f"{fkey}.modal_mass", f"expected {freq.size} positive masses [kg]")
        shape = shape / np.sqrt(mm)
    check_normalisation(x, shape, f"{key}.mode_shape", modal_mass is not None)
    order = np.argsort(freq, kind="stable")
    return {
        "x": x,
        "frequency": freq[order],
        "damping_ratio": zeta[order],
        "mode_shape": shape[..., order],
        "order": order,
    }


def _read_csv(path: Path, key: str, required: Iterable[str]) -> pd.DataFrame:
    if not path.is_file():
        raise ScenarioError(key, f"file not found: {path}")
    try:
        df = pd.read_csv(path)
    except Exception as exc:  # pandas raises many types for malformed files
        raise ScenarioError(key, f"cannot read CSV {path}: {exc}") from None
    missing = [c for c in required if c not in df.columns]
    if missing:
        raise ScenarioError(key, f"{path.name} lacks column(s) {missing}; has {list(df.columns)}")
    numeric = df.apply(pd.to_numeric, errors="coerce")
    bad = df.columns[numeric.isna().any() & ~df.isna().any()].tolist()
    if "response" in df.columns:
        bad = [c for c in bad if c != "response"]
        numeric["response"] = df["response"]
    if bad:
        raise ScenarioError(key, f"{path.name}: non-numeric values in column(s) {bad}")
    return numeric


def _read_mode_table(
    path: Path, key: str, mode_numbers: Sequence[int] | None = None
) -> tuple[FloatArray, FloatArray, list[int]]:
    """A table in the ``shapes`` layout: stations x [m] and the (lane, x, mode) array, with
    the mode numbers (sorted).  ``mode_numbers``, when given, must be matched."""
    table = _read_csv(path, key, ["x"])
    mode_cols = [c for c in table.columns if c.startswith("mode_")]
    if not mode_cols:
        raise ScenarioError(key, "no mode columns (expected mode_1, mode_2, …)")
    try:
        numbers = sorted(int(c.split("_", 1)[1]) for c in mode_cols)
    except ValueError:
        raise ScenarioError(key, f"mode columns must be named mode_<n>, got {mode_cols}") from None
    if mode_numbers is not None and numbers != list(mode_numbers):
        raise ScenarioError(key, f"mode columns {numbers} do not match the shapes' {list(mode_numbers)}")
    if table[mode_cols + ["x"]].isna().any().any():
        raise ScenarioError(key, "empty or non-finite cells")
    if "lane" not in table.columns:
        table["lane"] = 0
    lanes = sorted(table["lane"].astype(int).unique())
    if lanes != list(range(len(lanes))):
        raise ScenarioError(key, f"lanes must be numbered 0, 1, …; got {lanes}")
    x: FloatArray | None = None
    arrays = []
    for lane in lanes:
        part = table[table["lane"].astype(int) == lane]
        xl = part["x"].to_numpy(float)
        if x is None:
            x = xl
        elif xl.shape != x.shape or not np.allclose(xl, x):
            raise ScenarioError(key, "every lane must use the same stations x")
        arrays.append(part[[f"mode_{n}" for n in numbers]].to_numpy(float))
    table_3d = np.stack(arrays)
    assert x is not None  # one lane at least, or np.stack has refused the empty list
    return x, table_3d, numbers


def read_modal_csv(spec: Mapping[str, Any], base_dir: Path, key: str = "bridge.modal_file") -> ModalBridge:
    """Read the CSV form of a modal model (see module docstring)."""
    for req in ("shapes", "frequencies"):
        if req not in spec:
            raise ScenarioError(key, f"missing {req!r} (path of a CSV file)")
    check_keys(spec, ("shapes", "frequencies", "influence", "moments", "mass_per_length"), key)
    x, shape, numbers = _read_mode_table(base_dir / spec["shapes"], f"{key}.shapes")
    freqs = _read_csv(base_dir / spec["frequencies"], f"{key}.frequencies", ["mode", "frequency"])
    freqs = freqs.set_index("mode")
    if numbers != sorted(freqs.index.astype(int).tolist()):
        raise ScenarioError(
            f"{key}.frequencies",
            f"modes {sorted(freqs.index.astype(int).tolist())} do not match the shape columns {numbers}",
        )
    fr = freqs.loc[numbers]
    modal_mass = fr["modal_mass"].to_numpy(float) if "modal_mass" in fr else None
    arrays = validate_modal_arrays(
        x=x,
        frequency=fr["frequency"].to_numpy(float),
        mode_shape=shape,
        damping_ratio=fr["damping_ratio"].to_numpy(float) if "damping_ratio" in fr else None,
        modal_mass=modal_mass,
        key=f"{key}.shapes",
        frequency_key=f"{key}.frequencies",
    )
    order = arrays["order"]
    n_lanes = arrays["mode_shape"].shape[0]
    moment: FloatArray | None = None
    if spec.get("moments"):
        xm, moment, _ = _read_mode_table(base_dir / spec["moments"], f"{key}.moments", numbers)
        if xm.shape != x.shape or not np.allclose(xm, x) or moment.shape[0] != n_lanes:
            raise ScenarioError(f"{key}.moments", "expected the lanes and stations x of the shapes")
        if modal_mass is not None:
            moment = moment / np.sqrt(modal_mass)
        moment = moment[..., order]
    influence: dict[str, FloatArray] = {}
    station: FloatArray | None = None
    if spec.get("influence"):
        influence, station = _read_influence_csv(
            base_dir / spec["influence"], arrays["x"], n_lanes, f"{key}.influence"
        )
    bridge = ModalBridge(
        x=arrays["x"],
        frequency=arrays["frequency"],
        damping_ratio=arrays["damping_ratio"],
        mode_shape=arrays["mode_shape"],
        mode_slope=spline_slopes(arrays["x"], arrays["mode_shape"]),
        mode_moment=moment,
        influence_station=station,
        influence=influence,
        supports=detect_supports(arrays["x"], arrays["mode_shape"]),
        name=str(spec["shapes"]),
        attrs={"source": f"CSV {spec['shapes']}"},
    )
    return with_moments_from_influence(bridge, spec.get("mass_per_length"), key)


def _read_influence_csv(
    path: Path, x: FloatArray, n_lanes: int, key: str
) -> tuple[dict[str, FloatArray], FloatArray | None]:
    df = _read_csv(path, key, ["lane", "response", "station", "x", "value"])
    unknown = set(df["response"]) - set(RESPONSES)
    if unknown:
        raise ScenarioError(key, f"unknown response(s) {sorted(unknown)}; expected {list(RESPONSES)}")
    lanes = sorted(df["lane"].astype(int).unique())
    if lanes[0] < 0 or lanes[-1] >= n_lanes:
        raise ScenarioError(key, f"lanes {[int(v) for v in lanes]}; the shapes have lanes 0..{n_lanes - 1}")
    stations = np.unique(df["station"].to_numpy(float))
    influence: dict[str, FloatArray] = {}
    for resp, part in df.groupby("response"):
        arr = np.full((n_lanes, stations.size, x.size), np.nan)
        for (lane, st), rows in part.groupby(["lane", "station"]):
            rows = rows.sort_values("x")
            xs = rows["x"].to_numpy(float)
            if np.any(np.diff(xs) <= 0):
                raise ScenarioError(key, f"lane {lane} station {st}: x must be strictly increasing")
            arr[int(lane), np.searchsorted(stations, st)] = np.interp(
                x, xs, rows["value"].to_numpy(float), left=0.0, right=0.0
            )
        if np.isnan(arr).any():
            lane, row = np.argwhere(np.isnan(arr[:, :, 0]))[0]
            raise ScenarioError(
                key,
                f"{resp}: no line for lane {lane} at station "
                f"{stations[row]:g} m (every lane needs every station)",
            )
        influence[resp] = arr
    checked, influence = validate_influence(stations, influence, x, n_lanes, key)
    return influence, checked


def validate_influence(
    station: ArrayLike | None, influence: dict[str, FloatArray], x: FloatArray, n_lanes: int, key: str
) -> tuple[FloatArray | None, dict[str, FloatArray]]:
    """Check influence stations (finite, increasing, on the deck) and the tables' shapes
    (lane, influence_station, x) and values; returns ``(station, influence)``."""
    if not influence:
        return (None if station is None else np.asarray(station, float)), {}
    if station is None:
        raise ScenarioError(f"{key}.influence_station", "influence lines without their stations")
    station = np.atleast_1d(np.asarray(station, float))
    if not np.all(np.isfinite(station)) or np.any(np.diff(station) <= 0):
        raise ScenarioError(f"{key}.influence_station", "expected finite, strictly increasing stations [m]")
    off = station[(station < x[0] - 1e-9) | (station > x[-1] + 1e-9)]
    if off.size:
        raise ScenarioError(
            f"{key}.influence_station",
            f"station(s) {', '.join(f'{v:g}' for v in off)} m lie off the deck "
            f"[{x[0]:g}, {x[-1]:g}] m (same units as x: metres)",
        )
    for resp, arr in influence.items():
        want = (n_lanes, station.size, x.size)
        if arr.shape != want:
            raise ScenarioError(
                f"{key}.influence_{resp}",
                f"expected shape (lane, influence_station, x) = {want}, got {arr.shape}",
            )
        if not np.all(np.isfinite(arr)):
            raise ScenarioError(f"{key}.influence_{resp}", "values must be finite")
    return station, influence


def load_modal_file(
    spec: object, base_dir: str | os.PathLike[str] = ".", key: str = "bridge.modal_file"
) -> ModalBridge:
    """Load a modal model from a NetCDF path or a CSV mapping (module docstring)."""
    base = Path(base_dir)
    if isinstance(spec, dict):
        return read_modal_csv(spec, base, key)
    if not isinstance(spec, (str, Path)):
        raise ScenarioError(key, "expected a NetCDF path or a mapping {shapes, frequencies}")
    path = base / spec
    if not path.is_file():
        raise ScenarioError(key, f"file not found: {path}")
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except Exception as exc:
        raise ScenarioError(key, f"cannot read NetCDF {path}: {exc}") from None
    return from_dataset(ds, key=key)


def _parse_numbers(value: object) -> FloatArray | None:
    """A list of numbers from an attribute (comma-separated string or numbers)."""
    if value is None:
        return None
    if isinstance(value, str):
        value = [v for v in value.replace(" ", "").split(",") if v]
    try:
        return np.atleast_1d(np.asarray(value, dtype=float))
    except ValueError:
        return None


def from_dataset(
    ds: xr.Dataset, key: str = "modal_file", mass_per_length: ArrayLike | None = None
) -> ModalBridge:
    """Build a :class:`ModalBridge` from its xarray representation (see ``to_dataset``).

    ``modal_mass(mode)`` [kg], when present, divides the shapes, slopes and moments (so
    that φᵀMφ = 1).  Supports come from the attribute ``supports_m`` (or ``spans_m``, span
    lengths from ``x[0]``), or else from :func:`detect_supports`.  Without ``mode_moment``
    but with moment influence lines, μ_n at the influence stations follows from
    :func:`with_moments_from_influence` (mass per length from ``mass_per_length``, the
    attribute ``mass_per_length_kg_m``, or inferred).
    """
    for required in ("frequency", "mode_shape", "x"):
        if required not in ds.variables:
            raise ScenarioError(key, f"missing variable {required!r}")
    x = np.asarray(ds["x"].values, float)

    def get(name: str, dims: tuple[str, ...]) -> FloatArray | None:
        """Variable ``name`` with dims ``dims`` (a missing leading ``lane`` is added)."""
        if name not in ds:
            return None
        var = ds[name]
        if dims[0] == "lane" and "lane" not in var.dims:
            var = var.expand_dims(lane=[0])
        if set(var.dims) != set(dims):
            raise ScenarioError(
                f"{key}.{name}", f"expected dimensions {dims} (or without 'lane'), got {var.dims}"
            )
        return np.asarray(var.transpose(*dims).values, float)

    lxm = ("lane", "x", "mode")
    shape = get("mode_shape", lxm)
    modal_mass = get("modal_mass", ("mode",))
    frequency = get("frequency", ("mode",))
    # present: the required variables are checked above
    assert shape is not None and frequency is not None
    arrays = validate_modal_arrays(
        x=x,
        frequency=frequency,
        mode_shape=shape,
        damping_ratio=get("damping_ratio", ("mode",)),
        modal_mass=modal_mass,
        key=key,
        rotation_shape=get("rotation_shape", ("x", "mode")),
        lateral_shape=get("lateral_shape", ("x", "mode")),
    )
    order = arrays["order"]
    scale = 1.0 if modal_mass is None else 1.0 / np.sqrt(modal_mass[order])

    def modal(name: str, dims: tuple[str, ...], n_rows: int) -> FloatArray | None:
        want = (arrays["mode_shape"].shape[0], n_rows, order.size)
        return _modal_field(get, name, dims, want, order, scale, key)

    slope = modal("mode_slope", lxm, x.size)
    if slope is None:
        slope = spline_slopes(arrays["x"], arrays["mode_shape"])
    spine: dict[str, Any] = dict(_spine_arrays(get, arrays, order, scale, key))
    spine.update(_grid_arrays(ds, get, arrays, order, scale, key))
    station = np.asarray(ds["influence_station"].values, float) if "influence_station" in ds.coords else None
    influence: dict[str, FloatArray] = {}
    for resp in RESPONSES:
        arr = get(f"influence_{resp}", ("lane", "influence_station", "x"))
        if arr is not None:
            influence[resp] = arr

    n_lanes = arrays["mode_shape"].shape[0]
    station, influence = validate_influence(station, influence, x, n_lanes, key)
    slopes: dict[str, FloatArray] = {}
    for resp in influence:
        arr = get(f"influence_slope_{resp}", ("lane", "influence_station", "x"))
        if arr is not None:
            slopes[resp] = validate_influence(station, {f"slope_{resp}": arr}, x, n_lanes, key)[1][
                f"slope_{resp}"
            ]
    supports = _parse_numbers(ds.attrs.get("supports_m"))
    spans = _parse_numbers(ds.attrs.get("spans_m"))
    if supports is None and spans is not None:
        supports = x[0] + np.concatenate([[0.0], np.cumsum(spans)])
    if supports is None:
        supports = detect_supports(x, arrays["mode_shape"])
    elif (
        supports.size < 2
        or np.any(np.diff(supports) <= 0)
        or supports[0] < x[0] - STATION_TOLERANCE
        or supports[-1] > x[-1] + STATION_TOLERANCE
    ):
        raise ScenarioError(
            f"{key}.supports_m",
            f"expected increasing supports [m] on the deck [{x[0]:g}, {x[-1]:g}] m, got {_fmt(supports)}",
        )
    bridge = ModalBridge(
        x=arrays["x"],
        frequency=arrays["frequency"],
        damping_ratio=arrays["damping_ratio"],
        mode_shape=arrays["mode_shape"],
        mode_slope=slope,
        mode_moment=modal("mode_moment", lxm, x.size),
        influence_station=station,
        influence=influence,
        influence_slope=slopes,
        influence_mode_moment=(
            modal("influence_mode_moment", ("lane", "influence_station", "mode"), station.size)
            if station is not None
            else None
        ),
        supports=supports,
        name=str(ds.attrs.get("name", "imported")),
        attrs=dict(ds.attrs),
        **spine,
    )
    if bridge.influence_mode_moment is None:
        if mass_per_length is None:
            mass_per_length = _parse_numbers(ds.attrs.get("mass_per_length_kg_m"))
        bridge = with_moments_from_influence(bridge, mass_per_length, key)
    return bridge


def _modal_field(
    get: Callable[[str, tuple[str, ...]], FloatArray | None],
    name: str,
    dims: tuple[str, ...],
    want: tuple[int, ...],
    order: NDArray[np.intp],
    scale: float | FloatArray,
    key: str,
) -> FloatArray | None:
    """Variable ``name`` (dims ``dims``, last one ``mode``) checked for its shape ``want``
    and finite values, its modes in frequency order and scaled by ``scale`` (1/√modal_mass);
    None when the file does not have it."""
    arr = get(name, dims)
    if arr is None:
        return None
    if arr.shape != want:
        raise ScenarioError(f"{key}.{name}", f"expected shape {dims} = {want}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"{key}.{name}", "values must be finite")
    return arr[..., order] * scale


def _spine_arrays(
    get: Callable[[str, tuple[str, ...]], FloatArray | None],
    arrays: Mapping[str, Any],
    order: NDArray[np.intp],
    scale: float | FloatArray,
    key: str,
) -> dict[str, FloatArray | None]:
    """A spine model's rotation and lateral shapes and slopes, dims (x, mode), in the modes'
    order and normalisation (``rotation_shape`` [rad kg^-1/2], ``lateral_shape``
    [kg^-1/2]; slopes from a spline when absent), or an empty dict for a planar model."""
    out: dict[str, FloatArray | None] = {}
    x = arrays["x"]
    for family in ("rotation", "lateral"):
        values = {}
        for part in ("shape", "slope"):
            name = f"{family}_{part}"
            values[part] = _modal_field(get, name, ("x", "mode"), (x.size, order.size), order, scale, key)
        if values["shape"] is None:
            if values["slope"] is not None:
                raise ScenarioError(f"{key}.{family}_slope", f"given without {family}_shape")
            continue
        if arrays["mode_shape"].shape[0] != 1:
            raise ScenarioError(
                f"{key}.{family}_shape",
                "a spine model has the vertical ordinates of its reference line only (mode_shape "
                f"with one lane), got {arrays['mode_shape'].shape[0]} lanes",
            )
        if values["slope"] is None:
            values["slope"] = spline_slopes(x, values["shape"][None])[0]
        out[f"{family}_shape"], out[f"{family}_slope"] = values["shape"], values["slope"]
    if "lateral_shape" in out and "rotation_shape" not in out:
        raise ScenarioError(
            f"{key}.rotation_shape", "a spine model with lateral shapes needs rotation_shape too"
        )
    for name in ("torsion_influence", "torsion_influence_slope"):
        # static, not modal: no mode order, no normalisation
        value = get(name, ("influence_station", "x"))
        if value is None:
            continue
        if "rotation_shape" not in out:
            raise ScenarioError(
                f"{key}.{name}", "only a spine model (with rotation_shape) has torsion influence lines"
            )
        if value.shape[1] != x.size or not np.all(np.isfinite(value)):
            raise ScenarioError(f"{key}.{name}", f"expected finite values on the {x.size} points of x")
        out[name] = value
    if "torsion_influence_slope" in out and "torsion_influence" not in out:
        raise ScenarioError(f"{key}.torsion_influence_slope", "given without torsion_influence")
    return out


def _grid_arrays(
    ds: xr.Dataset,
    get: Callable[[str, tuple[str, ...]], FloatArray | None],
    arrays: Mapping[str, Any],
    order: NDArray[np.intp],
    scale: float | FloatArray,
    key: str,
) -> dict[str, FloatArray | None]:
    """A grillage model's girder lines: ``girder_offset(lane)`` [m] (increasing), with
    ``girder_rotation(lane, x, mode)`` [rad kg^-1/2] (θx = ∂w/∂y on each line) and optional
    ``girder_rotation_slope`` (else from a spline), in the modes' order and normalisation;
    an empty dict for a model without them."""
    if "girder_offset" not in ds.variables:
        if "girder_rotation" in ds.variables:
            raise ScenarioError(
                f"{key}.girder_offset", "missing: girder_rotation needs the girder lines' y [m]"
            )
        return {}
    offset = np.asarray(ds["girder_offset"].values, float)
    n_lanes = arrays["mode_shape"].shape[0]
    if offset.shape != (n_lanes,) or not np.all(np.isfinite(offset)) or np.any(np.diff(offset) <= 0):
        raise ScenarioError(
            f"{key}.girder_offset",
            f"expected {n_lanes} increasing finite offsets [m] (one per lane), got {offset}",
        )
    out: dict[str, FloatArray | None] = {"girder_offset": offset}
    x = arrays["x"]
    for name in ("girder_rotation", "girder_rotation_slope"):
        want = (n_lanes, x.size, order.size)
        out[name] = _modal_field(get, name, ("lane", "x", "mode"), want, order, scale, key)
    if out["girder_rotation"] is None:
        raise ScenarioError(
            f"{key}.girder_rotation", "missing: a model with girder lines needs their rotations"
        )
    if out["girder_rotation_slope"] is None:
        out["girder_rotation_slope"] = spline_slopes(x, out["girder_rotation"])
    influence: dict[str, FloatArray] = {}
    for resp in RESPONSES:
        name = f"girder_influence_{resp}"
        if name not in ds.variables:
            continue
        dims = ("output_lane", "influence_station", "lane", "x", "influence_part")
        var = ds[name]
        if set(var.dims) != set(dims) or "influence_station" not in ds.coords:
            raise ScenarioError(
                f"{key}.{name}", f"expected dimensions {dims} with an influence_station coordinate"
            )
        arr = np.asarray(var.transpose(*dims).values, float)
        table_shape = (n_lanes, ds.sizes["influence_station"], n_lanes, x.size, 3)
        if arr.shape != table_shape or not np.all(np.isfinite(arr)):
            raise ScenarioError(
                f"{key}.{name}", f"expected finite values of shape {table_shape}, got {arr.shape}"
            )
        influence[resp] = arr
    if influence:
        # their stations are the file's influence_station coordinate, read with the others
        out["girder_influence"] = influence  # type: ignore[assignment]
    return out
