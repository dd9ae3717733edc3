"""Random traffic for bridge studies: streams of database vehicles, their tables and events.

* :mod:`~bridgevbi.traffic.table`: the traffic table (one row per vehicle), Parquet and CSV
  files;
* :mod:`~bridgevbi.traffic.vehicles`: engine scenario vehicles from table rows or from
  smoothed automaton trajectories;
* :mod:`~bridgevbi.traffic.sampler`: Monte Carlo streams (TVDUM Table 2 gaps; per-class
  empty/loaded weights, or TVDUM's one lognormal);
* :mod:`~bridgevbi.traffic.wim`: weigh-in-motion CSV import;
* :mod:`~bridgevbi.traffic.events`: multiple-presence events cut from a stream, their
  classification and statistics, and one engine scenario per event;
* :mod:`~bridgevbi.traffic.automaton`: Nagel–Schreckenberg cellular-automaton traffic with
  lane changing, several lanes, both directions, periodic road;
* :mod:`~bridgevbi.traffic.smoothing`: automaton trajectories made smooth (bounded
  acceleration and jerk, no overlap);
* :mod:`~bridgevbi.traffic.plots`: a TVDUM Fig. 8-style sample plot and space–time diagrams.
"""

import importlib

#: Where each public name lives; the submodules load on first use, so that importing one
#: of them (say :mod:`~bridgevbi.traffic.table` in an events job) does not pay for numba
#: (automaton, smoothing) or matplotlib (plots).
_EXPORTS = {
    "AutomatonResult": "automaton", "automaton_config": "automaton",
    "automaton_trajectories": "automaton", "fundamental_diagram": "automaton",
    "simulate_automaton": "automaton",
    "cut_events": "events", "event_statistics": "events", "events_to_scenarios": "events",
    "plot_space_time": "plots", "plot_traffic_sample": "plots",
    "fit_empty_loaded": "sampler", "sample_traffic": "sampler",
    "smooth_lane": "smoothing", "smooth_trajectory": "smoothing",
    "make_table": "table", "read_table": "table", "validate_table": "table",
    "write_table": "table",
    "table_to_vehicles": "vehicles", "trajectories_to_vehicles": "vehicles",
    "read_wim_csv": "wim",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"bridgevbi.traffic.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module 'bridgevbi.traffic' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
