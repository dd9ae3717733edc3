"""Command-line interface of bridgevbi.

``bridgevbi simulate SCENARIO.yaml -o EVENT.nc``
    one traffic event;
``bridgevbi traffic CONFIG.yaml -o TRAFFIC.parquet [--plot FIG.png]``
    a traffic stream: Monte Carlo table (``method: monte_carlo``) or cellular-automaton
    trajectories (``method: cellular_automaton``);
``bridgevbi events TRAFFIC.parquet --bridge-length L -o EVENTS.parquet [--platoon N]``
    multiple-presence events (or platoons of N vehicles) cut from a stream, with their
    summary and statistics;
``bridgevbi wim WIM.csv -o TRAFFIC.parquet``
    weigh-in-motion records as a traffic table;
``bridgevbi vehicles``
    the vehicle database with its frequencies;
``bridgevbi warmup``
    compile the numba kernels into the machine's cache (once per machine; a study does it
    itself, run it on each machine of an external dask cluster).

Invalid input ends with one line ``error: <key>: <what was expected>`` on standard error,
exit status 2, and no output file.
"""

from __future__ import annotations

import argparse
import sys
import warnings

from bridgevbi.errors import InputWarning, OutputError, ScenarioError


def _simulate(args) -> int:
    from bridgevbi.io import summary_lines, write_netcdf_atomic
    from bridgevbi.simulation import simulate

    ds = simulate(args.scenario)
    if args.output:
        write_netcdf_atomic(ds, args.output)
    if not args.quiet:
        for line in summary_lines(ds):
            print(line)
        if args.output:
            print(f"wrote {args.output}")
    return 0


def _vehicles(args) -> int:
    from bridgevbi.vehicles.database import load_vehicle_database, vehicle_from_database
    from bridgevbi.vehicles.model import characteristic_frequencies

    for vid, entry in load_vehicle_database(args.database).items():
        model = vehicle_from_database(vid, path=args.database)
        f = characteristic_frequencies(model)
        fmt = lambda v: ", ".join(f"{x:.2f}" for x in v) or "-"  # noqa: E731
        n_axles = (
            model.n_vertical_contacts // 2 if model.is_spatial else model.n_contacts
        )  # two wheels an axle
        print(
            f"{vid:14s} {n_axles} axles {model.gross_weight / 1e3:7.1f} kN  "
            f"bounce {fmt(f['bounce'])} Hz; pitch {fmt(f['pitch'])} Hz; axle hop {fmt(f['axle_hop'])} Hz"
            + (f"; roll {fmt(f['roll'])} Hz" if f["roll"] else "")
            + f"  {entry.get('description', '')}"
        )
    return 0


def _load_config(path):
    from bridgevbi.config.loading import read_yaml_checked

    data = read_yaml_checked(path, "config")
    if not isinstance(data, dict):
        raise ScenarioError("config", "expected a mapping at the top level")
    return data


TRAFFIC_METHODS = ("monte_carlo", "cellular_automaton")


def _traffic(args) -> int:
    # deferred, as every command's modules are: jsonschema and pandas (0.1 s and 0.4 s)
    from bridgevbi.config.schema import schema_default
    from bridgevbi.traffic.table import write_frame, write_table

    config = _load_config(args.config)
    method = config.pop("method", schema_default("traffic", "method"))
    if method not in TRAFFIC_METHODS:
        raise ScenarioError("method", f"expected one of {list(TRAFFIC_METHODS)}, got {method!r}")
    if method == "monte_carlo":
        from bridgevbi.traffic.sampler import sample_traffic

        table = sample_traffic(config, seed=args.seed)
        write_table(table, args.output)
        if args.plot:
            from bridgevbi.traffic.plots import plot_traffic_sample

            plot_traffic_sample(table, path=args.plot)
        print(f"{len(table)} vehicles in {table['lane'].nunique()} lane(s) -> {args.output}")
    else:
        from bridgevbi.traffic.automaton import automaton_trajectories

        if args.seed is not None:
            config["seed"] = args.seed
        traj = automaton_trajectories(config)
        write_frame(traj, args.output)
        if args.plot:
            from bridgevbi.traffic.plots import plot_space_time

            t0 = float(traj["time_s"].min())
            # a few minutes show the jam waves; a day of them is a grey blur
            plot_space_time(traj, path=args.plot, time_range=(t0, t0 + 300.0))
        print(f"{traj['vehicle_id'].nunique()} vehicles, {traj['time_s'].nunique()} steps -> {args.output}")
    return 0


def _events(args) -> int:
    from bridgevbi.traffic.events import DEFAULT_LEAD_IN, cut_events, event_statistics
    from bridgevbi.traffic.table import read_table, write_frame

    table = read_table(args.traffic)
    grouping = {"method": "platoon", "vehicles_per_event": args.platoon} if args.platoon is not None else {}
    lead_in = DEFAULT_LEAD_IN if args.lead_in is None else args.lead_in
    vehicles, summary = cut_events(table, args.bridge_length, lead_in_length=lead_in, **grouping)
    if len(summary) == 0:
        key = "--platoon" if args.platoon is not None else "traffic"
        raise ScenarioError(
            key,
            f"no event in the {len(table)} vehicles of {args.traffic}"
            + (f": a platoon needs {args.platoon} of them in every lane" if args.platoon is not None else ""),
        )
    write_frame(vehicles, args.output)
    summary_path = args.summary or str(args.output).rsplit(".", 1)[0] + "_summary.csv"
    write_frame(summary, summary_path)
    duration = table.attrs.get("stream_duration_s")
    if duration is None:
        duration = float(table["entry_time_s"].max() - table["entry_time_s"].min()) or 1.0
    stats = event_statistics(summary, float(duration))
    print(f"{len(summary)} events from {len(table)} vehicles -> {args.output}, {summary_path}")
    print(stats.to_string(index=False))
    return 0


def _wim(args) -> int:
    from bridgevbi.traffic.table import write_table
    from bridgevbi.traffic.wim import DEFAULT_MISFIT_WARNING, read_wim_csv

    misfit = DEFAULT_MISFIT_WARNING if args.misfit_warning is None else args.misfit_warning
    with warnings.catch_warnings():
        # the misfits are printed below, one line each; the warning would repeat them
        warnings.filterwarnings("ignore", message=".*fit their model.s axle spacings worse")
        table, report = read_wim_csv(
            args.csv,
            bad_rows="skip" if args.skip_bad_rows else "error",
            speed_unit=args.speed_unit,
            misfit_warning_m=misfit,
            skip_hint="--skip-bad-rows",
        )
    write_table(table, args.output)
    print(f"{len(table)} vehicles -> {args.output}")
    for key, value in report.items():
        if key == "spacing_misfit_m":
            if value:
                print(f"spacing misfit [m RMS]: max {max(value):.3f}, mean {sum(value) / len(value):.3f}")
        elif key == "misfits":
            for m in value:
                print(
                    f"warning: {args.csv}: line {m['line']}: axle spacings misfit model "
                    f"{m['model']} by {m['misfit_m']:.2f} m RMS (> {misfit:g} m)",
                    file=sys.stderr,
                )
        elif value:
            print(f"{key}: {value}")
    return 0


def _warmup(args) -> int:
    from bridgevbi.warmup import describe, warm_up

    print(describe(warm_up()))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bridgevbi", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("simulate", help="simulate one traffic event")
    p.add_argument("scenario", help="scenario YAML file")
    p.add_argument("-o", "--output", help="NetCDF file to write")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing")
    p.set_defaults(func=_simulate)
    t = sub.add_parser("traffic", help="generate a traffic stream (Monte Carlo or cellular automaton)")
    t.add_argument("config", help="traffic configuration YAML (method: monte_carlo | cellular_automaton)")
    t.add_argument("-o", "--output", required=True, help="Parquet or CSV file to write")
    t.add_argument("--seed", type=int, default=None, help="override the configuration's seed")
    t.add_argument(
        "--plot",
        default=None,
        help="also draw the sample (TVDUM Fig. 8 style) or the space-time diagram to this PNG",
    )
    t.set_defaults(func=_traffic)
    e = sub.add_parser("events", help="cut a traffic table into multiple-presence events")
    e.add_argument("traffic", help="traffic table (Parquet or CSV)")
    e.add_argument("--bridge-length", type=float, required=True, help="deck length [m]")
    # the defaults of --lead-in and --misfit-warning are the package's (scenario schema's
    # road.approach_length, traffic.wim.DEFAULT_MISFIT_WARNING), read when the command runs
    # so that building the parser imports neither the schemas nor pandas
    e.add_argument(
        "--lead-in",
        type=float,
        default=None,
        metavar="L",
        help="approach [m] before the first vehicle enters (default: the scenario "
        "schema's road.approach_length)",
    )
    e.add_argument("-o", "--output", required=True, help="vehicles by event (Parquet or CSV)")
    e.add_argument("--summary", default=None, help="event summary file (default: OUTPUT_summary.csv)")
    e.add_argument(
        "--platoon",
        type=int,
        default=None,
        metavar="N",
        help="cut platoons of N consecutive vehicles instead (dense traffic, TVDUM samples)",
    )
    e.set_defaults(func=_events)
    w = sub.add_parser("wim", help="import weigh-in-motion records as a traffic table")
    w.add_argument("csv", help="WIM CSV (timestamp, lane, direction, speed, axle_spacings, axle_loads)")
    w.add_argument("-o", "--output", required=True, help="traffic table to write (Parquet or CSV)")
    w.add_argument(
        "--skip-bad-rows", action="store_true", help="skip and report malformed rows instead of stopping"
    )
    w.add_argument("--speed-unit", default="m/s", choices=["m/s", "km/h"], help="unit of the speed column")
    w.add_argument(
        "--misfit-warning",
        type=float,
        default=None,
        metavar="M",
        help="warn about records whose axle spacings misfit the matched model by more than "
        "M m RMS (default: bridgevbi.traffic.wim.DEFAULT_MISFIT_WARNING)",
    )
    w.set_defaults(func=_wim)
    v = sub.add_parser("vehicles", help="list the vehicle database with frequencies")
    v.add_argument(
        "--database", default=None, help="database YAML (default: the package's data/vehicles/database.yaml)"
    )
    v.set_defaults(func=_vehicles)
    k = sub.add_parser("warmup", help="compile the numba kernels into the machine's cache")
    k.set_defaults(func=_warmup)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    # a warning about the user's input is one line naming the key, like an error; other
    # warnings (from libraries) keep their usual form
    if issubclass(category, InputWarning):
        print(f"warning: {message}", file=sys.stderr)
    else:
        _show_warning(message, category, filename, lineno, file, line)


_show_warning = warnings.showwarning


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    with warnings.catch_warnings():
        warnings.showwarning = _one_line_warning
        warnings.simplefilter("default", InputWarning)  # each distinct warning once
        try:
            return args.func(args)
        except ScenarioError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except OutputError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
