"""The vehicle database: named vehicle models with sourced parameters.

``bridgevbi/data/vehicles/database.yaml``, shipped inside the package and read through
:mod:`importlib.resources` so that a normal (non-editable) install finds it, or a file given
by the user, maps an id (``M1`` … ``M7``
of the TVDUM paper, ``DIVINE_steel``, ``DIVINE_air``) to an entry::

    M2:
      description: three-axle truck (TVDUM Table 1, V6-V8)
      model: rigid_truck                # a key of bridgevbi.vehicles.MODEL_BUILDERS
      parameters: {...}                 # the builder's parameters, SI units
      sources: {axle_loads: "...", suspension_stiffness: "..."}   # where each value comes from
      class: truck                      # free-text vehicle class

A scenario vehicle ``{model: M2, parameters: {...}}`` takes the entry and replaces the
parameters it names (overrides).  The override ``gross_weight`` [N] scales the vehicle to
another weight, as a traffic sampler does: every axle load and the tractor's body mass are
multiplied by W/W_0 (the payload, not the axles, changes), the suspension and tyres stay.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from bridgevbi.config.loading import read_yaml_checked
from bridgevbi.config.schema import schema_default
from bridgevbi.errors import ScenarioError
from bridgevbi.filecache import file_cached
from bridgevbi.validate import number, numbers
from bridgevbi.vehicles.builders import MODEL_BUILDERS
from bridgevbi.vehicles.model import VehicleModel


def default_database_path() -> Path:
    """The package's ``data/vehicles/database.yaml``, or ``$BRIDGEVBI_VEHICLE_DATABASE``.

    The file is package data (``pyproject.toml``), so it is found in an editable checkout and
    in an installed wheel alike; packages are installed unzipped, so the resource is a file.
    """
    env = os.environ.get("BRIDGEVBI_VEHICLE_DATABASE")
    if env:
        return Path(env)
    folder = resources.files("bridgevbi").joinpath("data").joinpath("vehicles")
    return Path(str(folder.joinpath("database.yaml")))


def _load(path: str) -> dict[str, Any]:
    p = Path(path)
    if not p.is_file():
        raise ScenarioError("vehicle_database", f"file not found: {p}")
    return _load_cached(str(p))


@file_cached(maxsize=8)
def _load_cached(path: str) -> dict[str, Any]:
    """The checked database file, read once per process while it is unchanged; shared by
    every caller, who copy what they change."""
    p = Path(path)
    data = read_yaml_checked(p, "vehicle_database")
    if not isinstance(data, dict) or not isinstance(data.get("vehicles"), dict):
        raise ScenarioError("vehicle_database", f"{p}: expected a mapping with key 'vehicles'")
    _resolve_spatial_versions(data["vehicles"])
    for vid, entry in data["vehicles"].items():
        if (
            not isinstance(entry, dict)
            or entry.get("model") not in MODEL_BUILDERS
            or not isinstance(entry.get("parameters"), dict)
        ):
            raise ScenarioError(
                f"vehicle_database.{vid}",
                f"each entry needs model (one of {sorted(MODEL_BUILDERS)}) and a parameters mapping",
            )
    return data


def _resolve_spatial_versions(vehicles: dict[str, Any]) -> None:
    """Entries with ``spatial_of: <id>`` (the spatial version of a planar entry) get that
    entry's parameters, sources and class data under their own (their ``model``, their
    extra parameters and their sources win), so that a spatial version repeats none of its
    planar entry's values."""
    for vid, entry in list(vehicles.items()):
        if not isinstance(entry, dict) or "spatial_of" not in entry:
            continue
        base = vehicles.get(entry["spatial_of"])
        if not isinstance(base, dict) or "spatial_of" in base or not isinstance(base.get("parameters"), dict):
            raise ScenarioError(
                f"vehicle_database.{vid}.spatial_of", "expected the id of a planar entry of this database"
            )
        merged = {k: v for k, v in base.items() if k not in ("description", "model", "parameters", "sources")}
        merged.update(entry)
        merged["parameters"] = {**base["parameters"], **(entry.get("parameters") or {})}
        merged["sources"] = {**(base.get("sources") or {}), **(entry.get("sources") or {})}
        vehicles[vid] = merged


def load_vehicle_database(path: str | os.PathLike[str] | None = None) -> dict[str, dict[str, Any]]:
    """All entries of the database, ``{id: entry}`` (a deep copy)."""
    entries: dict[str, dict[str, Any]] = copy.deepcopy(
        _load(str(path or default_database_path()))["vehicles"]
    )
    return entries


def vehicle_from_database(
    vehicle_id: str,
    overrides: Mapping[str, Any] | None = None,
    path: str | os.PathLike[str] | None = None,
    key: str = "vehicles[].model",
) -> VehicleModel:
    """Build the model of database entry ``vehicle_id`` with parameter ``overrides``."""
    entries = _load(str(path or default_database_path()))["vehicles"]
    if vehicle_id not in entries:
        raise ScenarioError(
            key,
            f"unknown model {vehicle_id!r}; expected one of "
            f"{sorted(MODEL_BUILDERS)} or a database id {sorted(entries)}",
        )
    entry = entries[vehicle_id]
    params = copy.deepcopy(entry["parameters"])
    overrides = dict(overrides or {})
    pkey = key.replace(".model", ".parameters")
    gross = overrides.pop("gross_weight", None)
    params.update(overrides)
    if gross is not None:
        params = scale_to_gross_weight(params, gross, f"{pkey}.gross_weight")
    return MODEL_BUILDERS[entry["model"]](params, key=pkey, name=vehicle_id)


def scale_to_gross_weight(
    params: Mapping[str, Any], gross_weight: object, key: str = "gross_weight"
) -> dict[str, Any]:
    """Parameters with axle loads (and tractor body mass) scaled to ``gross_weight`` [N]."""
    target = number(gross_weight, key, "N", positive=True)
    if "axle_loads" not in params:
        raise ScenarioError(key, "this vehicle is not defined by axle loads; cannot rescale it")
    loads = [
        float(v)
        for v in numbers(params["axle_loads"], f"{key.rsplit('.', 1)[0]}.axle_loads", "axle loads [N]")
    ]
    factor = target / sum(loads)
    out = dict(params)
    out["axle_loads"] = [v * factor for v in loads]
    if "tractor_body_mass" in out:
        out["tractor_body_mass"] = float(out["tractor_body_mass"]) * factor
    for name in ("pitch_inertia", "tractor_pitch_inertia", "trailer_pitch_inertia"):
        if name in out:  # inertia given directly: scale with the body mass
            out[name] = float(out[name]) * factor
    return out


def build_vehicle(
    spec: Mapping[str, Any], key: str, database: str | os.PathLike[str] | None = None
) -> VehicleModel:
    """A vehicle model from a scenario entry (builder name or database id)."""
    name = spec["model"]
    # absent (or None, [] from a Python caller): the schema's default, no parameters
    params = spec.get("parameters") or schema_default("scenario", "vehicles.parameters")
    if name in MODEL_BUILDERS:
        return MODEL_BUILDERS[name](params, key=f"{key}.parameters", name=name)
    return vehicle_from_database(name, params, path=database, key=f"{key}.model")
