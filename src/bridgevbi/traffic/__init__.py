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

from bridgevbi._lazy import lazy_exports

# automaton and smoothing load numba, plots load matplotlib: only when one of their names is used
__getattr__, __dir__, __all__ = lazy_exports(
    __name__,
    {
        "AutomatonResult": ".automaton",
        "automaton_config": ".automaton",
        "automaton_trajectories": ".automaton",
        "cut_events": ".events",
        "event_statistics": ".events",
        "events_to_scenarios": ".events",
        "fit_empty_loaded": ".sampler",
        "fundamental_diagram": ".automaton",
        "make_table": ".table",
        "plot_space_time": ".plots",
        "plot_traffic_sample": ".plots",
        "read_table": ".table",
        "read_wim_csv": ".wim",
        "sample_traffic": ".sampler",
        "simulate_automaton": ".automaton",
        "smooth_lane": ".smoothing",
        "smooth_trajectory": ".smoothing",
        "table_to_vehicles": ".vehicles",
        "trajectories_to_vehicles": ".vehicles",
        "validate_table": ".table",
        "write_table": ".table",
    },
)
