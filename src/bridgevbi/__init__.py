"""bridgevbi: vehicle–bridge dynamic interaction under random traffic.

The public API (each name documented where it is defined):

========================  ======================================================================
one event                 :func:`simulate` (scenario mapping or YAML path → xarray Dataset),
                          :func:`load_scenario` (validated scenario mapping)
bridge                    :func:`build_bridge` (a scenario's ``bridge`` section),
                          :func:`beam_modal_model` (multi-span beam), :func:`load_modal_file`
                          (imported modes), :class:`ModalBridge`
vehicles                  :func:`build_vehicle` (a scenario's vehicle entry),
                          :func:`vehicle_from_database`, :func:`load_vehicle_database`
road                      :func:`build_road_profile` (a scenario's ``road`` section),
                          :func:`generate_roughness` (ISO 8608)
traffic                   :func:`sample_traffic` (Monte Carlo stream), :func:`read_wim_csv`,
                          :func:`cut_events`, :func:`events_to_scenarios`,
                          :func:`table_to_vehicles`
study                     :func:`run_samples` (many events, resumable, in parallel),
                          :func:`combine_chunks`, :func:`combine_histories`
errors                    :class:`ScenarioError`, :class:`InputWarning`, :class:`OutputError`
========================  ======================================================================

Names load on first use, so ``import bridgevbi`` stays cheap (no numba, dask or
matplotlib until a name that needs them is used).
"""

import importlib

from bridgevbi._version import __version__
from bridgevbi.errors import InputWarning, OutputError, ScenarioError

_EXPORTS = {
    "simulate": "bridgevbi.simulation",
    "load_scenario": "bridgevbi.config.loading",
    "build_bridge": "bridgevbi.bridge.build",
    "beam_modal_model": "bridgevbi.bridge.beam",
    "load_modal_file": "bridgevbi.bridge.modal_import",
    "ModalBridge": "bridgevbi.bridge.modal",
    "build_vehicle": "bridgevbi.vehicles.database",
    "vehicle_from_database": "bridgevbi.vehicles.database",
    "load_vehicle_database": "bridgevbi.vehicles.database",
    "build_road_profile": "bridgevbi.road.profile",
    "generate_roughness": "bridgevbi.road.iso8608",
    "sample_traffic": "bridgevbi.traffic.sampler",
    "read_wim_csv": "bridgevbi.traffic.wim",
    "cut_events": "bridgevbi.traffic.events",
    "events_to_scenarios": "bridgevbi.traffic.events",
    "table_to_vehicles": "bridgevbi.traffic.vehicles",
    "run_samples": "bridgevbi.study.runner",
    "combine_chunks": "bridgevbi.study.runner",
    "combine_histories": "bridgevbi.study.runner",
}

__all__ = sorted([*_EXPORTS, "InputWarning", "OutputError", "ScenarioError", "__version__"])


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value  # later look-ups skip this function
        return value
    raise AttributeError(f"module 'bridgevbi' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
