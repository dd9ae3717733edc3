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

from typing import TYPE_CHECKING

from bridgevbi._lazy import lazy_exports
from bridgevbi._version import __version__ as __version__
from bridgevbi.errors import InputWarning as InputWarning
from bridgevbi.errors import OutputError as OutputError
from bridgevbi.errors import ScenarioError as ScenarioError

if TYPE_CHECKING:
    # The lazy names below as a type checker sees them (nothing is imported at run time);
    # the same names and modules as the mapping.
    from bridgevbi.bridge.beam import beam_modal_model as beam_modal_model
    from bridgevbi.bridge.build import build_bridge as build_bridge
    from bridgevbi.bridge.modal import ModalBridge as ModalBridge
    from bridgevbi.bridge.modal_import import load_modal_file as load_modal_file
    from bridgevbi.config.loading import load_scenario as load_scenario
    from bridgevbi.road.iso8608 import generate_roughness as generate_roughness
    from bridgevbi.road.profile import build_road_profile as build_road_profile
    from bridgevbi.simulation import simulate as simulate
    from bridgevbi.study.chunks import combine_chunks as combine_chunks
    from bridgevbi.study.chunks import combine_histories as combine_histories
    from bridgevbi.study.runner import run_samples as run_samples
    from bridgevbi.traffic.events import cut_events as cut_events
    from bridgevbi.traffic.events import events_to_scenarios as events_to_scenarios
    from bridgevbi.traffic.sampler import sample_traffic as sample_traffic
    from bridgevbi.traffic.vehicles import table_to_vehicles as table_to_vehicles
    from bridgevbi.traffic.wim import read_wim_csv as read_wim_csv
    from bridgevbi.vehicles.database import build_vehicle as build_vehicle
    from bridgevbi.vehicles.database import load_vehicle_database as load_vehicle_database
    from bridgevbi.vehicles.database import vehicle_from_database as vehicle_from_database

__getattr__, _, _lazy_names = lazy_exports(
    __name__,
    {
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
        "combine_chunks": "bridgevbi.study.chunks",
        "combine_histories": "bridgevbi.study.chunks",
    },
)

__all__ = sorted([*_lazy_names, "InputWarning", "OutputError", "ScenarioError", "__version__"])


def __dir__() -> list[str]:
    return __all__
