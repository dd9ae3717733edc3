"""The stages of a Monte Carlo DAF study, one function each (the Snakemake scripts call them).

traffic  →  modal  →  events  →  roughness  →  design  →  solve  →  tables, figures

* :func:`traffic_stage`: one traffic stream per ``traffic`` entry of the study config
  (Monte Carlo sampler, its seed derived from the study seed, or a WIM file);
* :func:`modal_stage`: the modal dataset of each bridge (built-in beam or the user's modal
  file, validated), written as NetCDF; every solve reads it back, so imported and built-in
  bridges go through the same path;
* :func:`events_stage`: multiple-presence events or platoons cut from each stream for each
  bridge;
* :func:`roughness_stage`: the road roughness realizations of each bridge, every road class,
  written as NetCDF (:mod:`bridgevbi.study.roughness`);
* :func:`design_stage`: the sample design, events × road classes, one scenario per sample
  with its metadata;
* :func:`solve_stage`: the per-sample coupled solves fanned out by
  :func:`bridgevbi.study.runner.run_samples`, aggregated into ``samples.nc``;
* :func:`tables_stage`, :func:`figures_stage`: tables (CSV, Markdown) and figures (PNG).

Seeds (:mod:`bridgevbi.study.seeds`): the study seed's spawn keys (0, ...) seed the
traffic streams, (1, ...) the solves and (2, b, c, r) the roughness realization r of class
c on bridge b, so no two share random numbers; with the roughness stage every sample's surface is one of those
realizations (``roughness_realization`` and ``roughness_seed_spawn_key`` in
``samples.nc``), without it sample i's roughness comes from the i-th child of the solve
root; either way the results do not depend on the number of workers or chunks.
"""

from __future__ import annotations

import csv
import json
import logging
import sys
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from bridgevbi.errors import OutputError, ScenarioError
from bridgevbi.io import write_netcdf_atomic, write_text_atomic
from bridgevbi.study import run_timing
from bridgevbi.study.chunks import combine_histories
from bridgevbi.study.design import Design, deck_extent, deck_length
from bridgevbi.study.roughness import realizations, road_extent
from bridgevbi.study.runner import SampleError, run_samples
from bridgevbi.study.seeds import solve_root, traffic_seed
from bridgevbi.study.timing import TIMING_FIELDS, timing_markdown
from bridgevbi.traffic.events import cut_events, events_to_scenarios
from bridgevbi.traffic.table import loaded_fractions, read_frame, read_table, write_frame, write_table

__all__ = [
    "EXTREME_FIGURES",
    "FIGURES",
    "TABLES",
    "TIMING_FIELDS",
    "WIM_OPTIONS",
    "bridge_events_stage",
    "bridge_scenario_section",
    "deck_extent",
    "deck_length",
    "design_stage",
    "events_stage",
    "figures_stage",
    "fundamental_frequencies",
    "modal_stage",
    "roughness_stage",
    "solve_stage",
    "stage_errors",
    "stage_log",
    "study_lanes",
    "study_tables",
    "study_timing_stage",
    "tables_stage",
    "timing_markdown",
    "traffic_seed",
    "traffic_stage",
    "wim_stream",
]


@contextmanager
def stage_errors(log_path=None):
    """Report bad input of a stage in one line instead of a traceback.

    A :class:`bridgevbi.ScenarioError` (it names the key and what was expected), a
    :class:`bridgevbi.study.runner.SampleError` (it names the sample) or a
    :class:`bridgevbi.errors.OutputError` (a file that could not be written: disk full,
    read-only folder) raised inside the
    block is written to the stage's log file and to standard error as ``error: ...``, and
    the process exits with status 1, so Snakemake marks the job failed and removes its
    outputs.  Other exceptions are bugs and keep their traceback.
    """
    try:
        yield
    except (ScenarioError, SampleError, OutputError) as exc:
        line = f"error: {exc}"
        if log_path is not None:
            with open(log_path, "a", encoding="utf-8") as fh:
                fh.write(line + "\n")
        print(line, file=sys.stderr)
        raise SystemExit(1) from None


#: Keys of a study ``traffic`` entry that only a WIM stream takes, and their defaults.
WIM_OPTIONS = {"bad_rows": "error", "speed_unit": "m/s", "misfit_warning": 1.0}


def traffic_stage(
    sampler_config: dict | None,
    study_seed: int,
    index: int,
    n_streams: int,
    output,
    wim: dict | None = None,
    stream: str = "",
    base_dir=".",
) -> Path:
    """Write one traffic stream's table (Parquet): sampled, or read from a WIM file.

    Parameters
    ----------
    sampler_config : dict or None
        The entry's ``sampler`` (its seed is replaced by :func:`traffic_seed`); None or {}
        with ``wim``.
    wim : dict, optional
        ``{"wim": path, "bad_rows", "speed_unit", "misfit_warning"}`` of a WIM entry
        (:func:`bridgevbi.traffic.wim.read_wim_csv`); the path is relative to ``base_dir``
        (the workflow directory).  A WIM stream has no seed.  Skipped rows and records whose
        axle spacings misfit their model are logged (``logging``) and kept in the table's
        ``attrs["wim_report"]``.
    stream : str
        The stream's name, for error keys ``traffic[<stream>].<key>``.
    """
    if wim is not None:
        if sampler_config:
            raise ScenarioError(f"traffic[{stream}]", "give either sampler or wim, not both")
        return write_table(wim_stream(wim, stream, base_dir), output)
    # deferred: the sampler pulls in scipy.stats (about 1 s), which only a sampled stream needs
    from bridgevbi.traffic.sampler import sample_traffic

    config = dict(sampler_config or {})
    config.pop("method", None)
    table = sample_traffic(config, seed=traffic_seed(study_seed, index, n_streams))
    return write_table(table, output)


def wim_stream(entry: dict, stream: str = "", base_dir="."):
    """The traffic table of a study's WIM entry (see :func:`traffic_stage`)."""
    # deferred: the WIM reader pulls in scipy.stats (about 1 s), which only a WIM stream needs
    from bridgevbi.traffic.wim import read_wim_csv

    unknown = sorted(set(entry) - set(WIM_OPTIONS) - {"wim"})
    if unknown:
        raise ScenarioError(
            f"traffic[{stream}].{unknown[0]}", f"not a WIM option; expected {sorted(WIM_OPTIONS)}"
        )
    opts = {**WIM_OPTIONS, **{k: v for k, v in entry.items() if k in WIM_OPTIONS}}
    path = Path(base_dir) / str(entry["wim"])
    log = logging.getLogger("bridgevbi.study")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # logged row by row below
            table, report = read_wim_csv(
                path,
                bad_rows=opts["bad_rows"],
                speed_unit=opts["speed_unit"],
                misfit_warning_m=opts["misfit_warning"],
                skip_hint=f"traffic[{stream}].bad_rows: skip",
            )
    except ScenarioError as exc:
        key = {
            "bad_rows": "bad_rows",
            "speed_unit": "speed_unit",
            "misfit_warning_m": "misfit_warning",
            "wim": "wim",
            "models": "wim",
        }.get(exc.key)
        if key is None:  # a file-level message keyed by the path
            raise ScenarioError(f"traffic[{stream}].wim", f"{exc.key}: {exc.message}") from None
        raise ScenarioError(f"traffic[{stream}].{key}", exc.message) from None
    log.info(
        "WIM %s: %d rows, %d vehicles, %d bad rows skipped, models %s",
        path,
        report["rows"],
        report["vehicles"],
        report["skipped"],
        report["models"],
    )
    for bad in report["bad_rows"]:
        log.warning("WIM %s line %d skipped: %s", path, bad["line"], bad["message"])
    for m in report["misfits"]:
        log.warning(
            "WIM %s line %d: axle spacings misfit model %s by %.2f m RMS",
            path,
            m["line"],
            m["model"],
            m["misfit_m"],
        )
    if not len(table):
        raise ScenarioError(f"traffic[{stream}].wim", f"{path}: no vehicles")
    return table


#: Keys of a study bridge entry that are not its scenario ``bridge`` section: its name, and
#: the output stations and girder (the scenario's ``output``).
_BRIDGE_OUTPUT_KEYS = ("name", "stations", "girder")


def bridge_scenario_section(bridge: dict) -> dict:
    """The scenario ``bridge`` section of a study bridge entry (without name, stations and
    output girder)."""
    return {k: v for k, v in bridge.items() if k not in _BRIDGE_OUTPUT_KEYS}


def modal_stage(bridge: dict, output, base_dir=".") -> Path:
    """Build or import a bridge's modal model and write it as the study's modal dataset.

    A built-in beam's output ``stations`` become nodes of its mesh, so that its influence
    lines are exact there (:func:`bridgevbi.simulation.build_bridge`)."""
    # deferred: the beam model pulls in scipy.linalg (about 0.5 s), which only this stage needs
    from bridgevbi.bridge.build import build_bridge

    spec = bridge_scenario_section(bridge)
    model, spans = build_bridge(spec, Path(base_dir), 1, bridge.get("stations"))
    name = bridge.get("name", "bridge")
    stations = bridge.get("stations")
    if stations:
        # an imported model's deck is known only now: its stations are checked here, before
        # any solve (a built-in beam's are checked with the config)
        for j, x in enumerate(stations):
            if not model.start <= float(x) <= model.end:
                raise ScenarioError(
                    f"bridges[{name}].stations[{j}]",
                    f"{x} m is off the deck of the modal model [{model.start:g}, {model.end:g}] m",
                )
        try:
            model.check_stations(stations)
        except ScenarioError as exc:
            raise ScenarioError(f"bridges[{name}].stations", exc.message) from None
    ds = model.to_dataset()
    ds.attrs["bridge_name"] = str(bridge.get("name", "bridge"))
    if spans:
        ds.attrs["spans_m"] = ",".join(f"{s:g}" for s in spans)
    return write_netcdf_atomic(ds, output)


def roughness_stage(config: dict, bridge_name: str, modal_path, output, summaries=()) -> Path:
    """Write the road roughness realizations of one bridge (:mod:`bridgevbi.study.roughness`).

    ``config["roughness_realizations"]`` per class (default: as many as the bridge has
    events in the design, at most ``events_per_bridge`` from each stream of
    ``summaries``, the event summary files of its streams, so that every sample has its
    own surface), one profile per lane of the study's traffic, over the deck, the
    approaches (``lead_in_length``) and a margin.  The seeds are the study's roughness
    stream (:data:`bridgevbi.study.seeds.ROUGHNESS`), keyed by the bridge's position in
    ``config["bridges"]``.
    """
    names = [b["name"] for b in config["bridges"]]
    if bridge_name not in names:
        raise ScenarioError("bridges", f"no bridge named {bridge_name!r}")
    n = config.get("roughness_realizations")
    if n is None:
        per = int(config["events_per_bridge"])
        n = (
            max(1, sum(min(per, len(read_frame(p))) for p in summaries))
            if summaries
            else per * len(config["traffic"])
        )
    ds = realizations(
        config["seed"],
        names.index(bridge_name),
        config["road_classes"],
        int(n),
        study_lanes(config),
        *road_extent(*deck_extent(modal_path), config["lead_in_length"]),
        track_spacing=config.get("track_spacing"),
        coherence=config.get("coherence"),
    )
    ds.attrs["bridge_name"] = bridge_name
    return write_netcdf_atomic(ds, output)


def study_lanes(config: dict, base_dir=".") -> int:
    """Number of lanes of the study's traffic: one more than the highest lane index of
    any stream (lane 0 for a stream without ``lanes``; a WIM stream's lanes from its file,
    relative to ``base_dir``)."""
    highest = 0
    for traffic in config["traffic"]:
        if traffic.get("wim"):
            highest = max(highest, _wim_highest_lane(Path(base_dir) / str(traffic["wim"])))
            continue
        for lane in (traffic.get("sampler") or {}).get("lanes") or [{"lane": 0}]:
            highest = max(highest, int(lane.get("lane", 0)))
    return highest + 1


def _wim_highest_lane(path) -> int:
    """Highest valid lane index in a WIM CSV's ``lane`` column (bad values are the traffic
    stage's to report), 0 if there is none."""
    highest = 0
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            for rec in csv.DictReader(fh, skipinitialspace=True):
                try:
                    highest = max(highest, int(str(rec.get("lane", "")).strip()))
                except ValueError:
                    continue
    except OSError:
        pass
    return highest


def events_stage(
    traffic_path,
    modal_path,
    output,
    summary_output,
    lead_in_length=50.0,
    events: dict | None = None,
    stream: str = "",
):
    """Cut a traffic stream into events for one bridge; write vehicles and summary.

    ``events`` is the stream's ``events`` config entry, ``{"method": "presence"}``
    (default) or ``{"method": "platoon", "vehicles_per_event": n}``
    (:func:`bridgevbi.traffic.events.cut_events`); ``stream`` names the stream in errors."""
    events = dict(events or {})
    method = events.pop("method", "presence")
    n = events.pop("vehicles_per_event", None)
    if events:
        raise ScenarioError(
            f"traffic[{stream}].events", f"unknown keys {sorted(events)}; expected method, vehicles_per_event"
        )
    table = read_table(traffic_path)
    try:
        vehicles, summary = cut_events(
            table, deck_length(modal_path), lead_in_length=lead_in_length, method=method, vehicles_per_event=n
        )
    except ScenarioError as exc:
        if exc.key not in ("method", "vehicles_per_event"):
            raise
        raise ScenarioError(f"traffic[{stream}].events.{exc.key}", exc.message) from None
    if summary.empty:
        raise ScenarioError(
            f"traffic[{stream}].events.vehicles_per_event"
            if method == "platoon"
            else f"traffic[{stream}].sampler",
            f"the stream of {len(table)} vehicles gives no events"
            + (f" (a platoon needs {n} vehicles)" if method == "platoon" else ""),
        )
    write_frame(summary, summary_output)
    return write_frame(vehicles, output)


@contextmanager
def stage_log(log_path):
    """The part of a job that writes ``log_path``: the package's log records (``logging``)
    go to that file while the block runs, and bad input ends the job there as
    :func:`stage_errors` says.  Lets one job run several stages, each with its own log."""
    handler = logging.FileHandler(log_path, encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(message)s"))
    root = logging.getLogger()
    level = root.level
    root.addHandler(handler)
    root.setLevel(logging.INFO)
    try:
        with stage_errors(log_path):
            yield
    finally:
        root.removeHandler(handler)
        root.setLevel(level)
        handler.close()


def bridge_events_stage(
    bridge: dict, modal_output, modal_log, streams: list[dict], lead_in_length=50.0, base_dir="."
) -> list[Path]:
    """The modal model of one bridge and the events of every traffic stream on it, in one
    job: :func:`modal_stage`, then :func:`events_stage` per stream, each part logging to its
    own file.  The parts are small (a second or less each), and a job of their own cost
    about a second of interpreter start and imports apiece.

    ``streams`` lists, per stream, ``{"name", "traffic", "events", "summary", "config",
    "log"}``: the stream's traffic file, the two outputs, its ``events`` config entry and
    its log file.  Returns the paths written (modal file first)."""
    with stage_log(modal_log):
        written = [modal_stage(bridge, modal_output, base_dir=base_dir)]
        logging.info("wrote %s", written[0])
    for st in streams:
        with stage_log(st["log"]):
            written.append(
                events_stage(
                    st["traffic"],
                    modal_output,
                    st["events"],
                    st["summary"],
                    lead_in_length=lead_in_length,
                    events=st["config"],
                    stream=st["name"],
                )
            )
            logging.info("wrote %s", written[-1])
    return written


def sample_bridge_section(bridge: dict, modal_path) -> dict:
    """The scenario ``bridge`` section of a study sample: the bridge's modal file, with the
    entry's modes, damping and lanes (a spine's or grillage's lane offsets go with every
    sample; the modal file has the deck)."""
    section = {"modal_file": str(Path(modal_path).resolve())}
    for key in ("modes", "damping_ratio", "lanes"):
        if key in bridge:
            section[key] = bridge[key]
    return section


def sample_output_section(bridge: dict) -> dict:
    """The scenario ``output`` section of a study sample on ``bridge``: its stations, and
    for a grillage every girder by default, so that the tables are per girder."""
    section: dict[str, Any] = {"vehicle_response": False}
    if bridge.get("stations"):
        section["stations"] = list(bridge["stations"])
    if "grillage" in bridge:
        girder = bridge.get("girder", "all")
        section["girder"] = [int(girder)] if isinstance(girder, int) else girder
    elif "girder" in bridge:
        section["girder"] = bridge["girder"]
    return section


def design_stage(
    config: dict, events: dict, summaries: dict, modal: dict, output, roughness: dict | None = None
) -> Path:
    """The sample design: for each bridge, its events (at most ``events_per_bridge`` per
    traffic stream, in stream order) × the study's road classes, in the order bridge,
    stream, event, road class: the samples of one event are adjacent, so that a chunk of
    the solve computes the event's set-up and static response once for all its classes
    (:mod:`bridgevbi.study.lean`).

    With ``roughness`` (the realization files of :func:`roughness_stage`), event ``k`` of
    a bridge (counted over its streams in order) crosses realization
    ``k mod n_realizations`` of each class; without, each sample's roughness is generated
    in the solve from the sample's spawned seed.

    Parameters
    ----------
    config : dict
        The validated study config.
    events, summaries : dict
        ``{(bridge, traffic): path}`` of the events tables and their summaries.
    modal : dict
        ``{bridge: path}`` of the modal datasets.
    roughness : dict, optional
        ``{bridge: path}`` of the roughness realization files.
    output : path
        JSON file: ``{"scenarios": [...], "metadata": [...], "keep_histories": [...],
        "input_files": [...]}`` (:class:`bridgevbi.study.design.Design`), its paths relative
        to the folder of ``output``, the study folder.
    """
    scenarios: list[dict] = []
    metadata: list[dict] = []
    keep: list[int] = []
    per = int(config["events_per_bridge"])
    classes = list(config["road_classes"])
    n_streams = len(config["traffic"])
    for bridge in config["bridges"]:
        name = bridge["name"]
        surfaces = None
        if roughness is not None:
            surfaces = str(Path(roughness[name]).resolve())
            with xr.open_dataset(surfaces) as rds:
                n_real = rds.sizes["realization"]
                file_classes = [str(c) for c in rds["road_class"].values]
                seed_keys = rds["seed_spawn_key"].values.astype(str)  # (road_class, realization)
            missing = [c for c in classes if c not in file_classes]
            if missing:
                raise ScenarioError("road_classes", f"{surfaces} has no realizations of class(es) {missing}")
        event_offset = 0
        bridge_section = sample_bridge_section(bridge, modal[name])
        output_section = sample_output_section(bridge)
        first_of_bridge = len(scenarios)
        for t, traffic in enumerate(config["traffic"]):
            tname = traffic["name"]
            # a WIM stream is measured, not sampled: no seed (-1, an integer like the others)
            stream_seed = -1 if traffic.get("wim") else traffic_seed(config["seed"], t, n_streams)
            vehicles = read_frame(events[(name, tname)])
            summary = read_frame(summaries[(name, tname)]).set_index("event_id")
            ids = sorted(vehicles["event_id"].unique())[:per]
            chosen = vehicles[vehicles["event_id"].isin(ids)]
            # samples of one event on every road class side by side: a chunk then solves the
            # event's set-up and static response once for all its classes (study.lean)
            per_class = {
                road_class: list(
                    events_to_scenarios(
                        chosen,
                        bridge_section,
                        {"roughness": road_class, "approach_length": float(config["lead_in_length"])},
                        dict(config["solver"]),
                        output_section,
                    )
                )
                for road_class in classes
            }
            for k, eid in enumerate(ids):
                rows = chosen[chosen["event_id"] == eid]
                fractions = loaded_fractions(rows)
                for road_class in classes:
                    sc = per_class[road_class][k]
                    realization, spawn_key = -1, ""
                    if surfaces is not None:
                        realization = (event_offset + k) % n_real
                        sc["road"]["roughness"] = {
                            "file": surfaces,
                            "class": road_class,
                            "realization": realization,
                        }
                        spawn_key = str(seed_keys[file_classes.index(road_class), realization])
                    scenarios.append(sc)
                    metadata.append(
                        {
                            "bridge": name,
                            "traffic": tname,
                            "event_id": int(eid),
                            "event_type": str(summary.loc[eid, "event_type"]),
                            "road_class": road_class,
                            "speed_kmh": float(3.6 * rows["speed_mps"].mean()),
                            "traffic_seed": stream_seed,
                            "min_loaded_fraction": float(np.min(fractions))
                            if fractions.size
                            else float("nan"),
                            "mean_loaded_fraction": float(np.mean(fractions))
                            if fractions.size
                            else float("nan"),
                            "roughness_realization": int(realization),
                            "roughness_seed_spawn_key": spawn_key,
                        }
                    )
            event_offset += len(ids)
        n_bridge = len(scenarios) - first_of_bridge
        k = min(int(config["keep_histories"]), n_bridge)
        # spread over the bridge's samples (streams and road classes), not the first k
        keep.extend(sorted({first_of_bridge + int(i) for i in np.linspace(0, n_bridge - 1, k)}) if k else [])
    if not scenarios:
        raise ScenarioError("events_per_bridge", "the design has no samples")
    inputs = list(modal.values()) + list((roughness or {}).values())
    design = Design(scenarios, metadata, keep, sorted({str(Path(p).resolve()) for p in inputs}))
    return design.write(output)


def solve_stage(
    design_path,
    samples_output,
    histories_output,
    chunk_dir,
    study_seed: int,
    n_workers: int = 1,
    scheduler_address=None,
    chunk_size: int = 50,
    log=None,
    config: dict | None = None,
    timing_output=None,
):
    """Solve every sample of the design and write ``samples.nc``, ``histories.nc`` and,
    optionally, the timing table (Markdown) for the report.

    The design's relative paths refer to its folder (the study folder) and enter the
    chunk fingerprints as they are, so a study folder that moves keeps its chunks."""
    design = Design.read(design_path)
    samples = run_samples(
        design.scenarios,
        chunk_dir,
        chunk_size=chunk_size,
        n_workers=n_workers,
        scheduler_address=scheduler_address,
        metadata=design.metadata,
        keep_histories=design.keep_histories,
        log=log,
        seed=solve_root(study_seed),
        input_files=design.input_files,
        base_dir=Path(design_path).parent,
    )
    if any(
        "file" in (sc.get("road", {}).get("roughness") or {})
        for sc in design.scenarios
        if isinstance(sc.get("road", {}).get("roughness"), dict)
    ):
        samples.attrs["seed_rule"] = (
            "road roughness of sample i: realization roughness_realization[i] of its road_class in "
            "the bridge's roughness file (results/<study>/roughness/<bridge>.nc), generated with "
            "numpy.random.default_rng(SeedSequence(study_seed, spawn_key=roughness_seed_spawn_key[i])) "
            "by bridgevbi.study.roughness; traffic stream seeds in traffic_seed"
        )
    if config is not None:
        samples.attrs["study_config"] = json.dumps(config, default=str)
    write_netcdf_atomic(samples, samples_output)
    histories = combine_histories(chunk_dir)
    # events of different lengths are padded with NaN to the longest (half of the file in
    # the default study): compressed, the padding costs next to nothing
    write_netcdf_atomic(histories, histories_output, compress=True)
    if timing_output is not None:
        write_text_atomic(timing_output, timing_markdown(samples.attrs))
    return samples


def fundamental_frequencies(modal: dict) -> dict:
    """``{bridge: f1 [Hz]}`` from the modal datasets ``{bridge: path}``."""
    out = {}
    for name, path in modal.items():
        with xr.open_dataset(path) as ds:
            out[name] = float(ds["frequency"].values[0])
    return out


TABLES = ("daf_summary", "multiple_presence", "code_comparison")
#: The table a study with a grillage deck adds (girder distribution factors, per-girder DAFs).
GIRDER_TABLE = "girders"


def study_tables(config: dict) -> list[str]:
    """The tables of a study: :data:`TABLES`, and :data:`GIRDER_TABLE` when one of its
    bridges is a grillage."""
    grillage = any("grillage" in b for b in config.get("bridges", []))
    return list(TABLES) + ([GIRDER_TABLE] if grillage else [])


#: The figures of the lifetime stages, per bridge (:mod:`bridgevbi.study.lifetime`).
EXTREME_FIGURES = ("return_levels", "gev_qq", "mean_residual_life", "dynamic_vs_static")

FIGURES = (
    "daf_by_road_class",
    "daf_vs_speed",
    "daf_vs_weight",
    "dynamic_increment",
    "convergence",
    "solve_time",
    "roughness_psd",
)


def tables_stage(
    samples_path, modal: dict, outputs: dict, n_axles: int = 3, heavy_event_quantile: float = 0.9
):
    """Write the study tables (CSV and Markdown): ``outputs`` maps each name of
    :func:`study_tables` to its path without suffix.  The CSVs hold every group (plain
    :func:`pandas.read_csv`); ``daf_summary.md`` the headline rows per bridge, station and
    response, with the study's settings above them."""
    # deferred: the tables pull in scipy.stats (about 1 s), which only this stage needs
    from bridgevbi.study import tables

    samples = xr.load_dataset(samples_path)
    summary = tables.daf_summary(samples, heavy_event_quantile=heavy_event_quantile)
    frames = {
        "daf_summary": summary,
        "multiple_presence": tables.multiple_presence(samples),
        "code_comparison": tables.code_comparison(
            samples,
            fundamental_frequencies(modal),
            n_axles=n_axles,
            heavy_event_quantile=heavy_event_quantile,
        ),
    }
    metadata = {
        "samples": Path(samples_path).name,
        "number of samples": int(samples.sizes.get("sample", 1)),
        "heavy_event_quantile": float(heavy_event_quantile),
        "bridgevbi_version": samples.attrs.get("bridgevbi_version", ""),
        "git_commit": samples.attrs.get("git_commit", ""),
    }
    if GIRDER_TABLE in outputs:
        frames[GIRDER_TABLE] = tables.girder_distribution(samples, heavy_event_quantile=heavy_event_quantile)
    markdown = {"daf_summary": tables.headline_markdown(summary)}
    return {
        name: tables.write_table(frames[name], outputs[name], markdown=markdown.get(name), metadata=metadata)
        for name in outputs
    }


def study_timing_stage(benchmarks: dict, samples_path, stem, cores: int) -> tuple[Path, Path]:
    """Write the study's timing table (:mod:`bridgevbi.study.run_timing`) to ``stem``.csv
    and ``stem``.md: every job of the last run from its Snakemake benchmark file and the
    ratio of the study's wall time to its kernel time per core."""
    with xr.open_dataset(samples_path) as samples:
        kernel = float(samples.attrs.get("kernel_time_s", np.nan))
        computed = int(samples.attrs.get("n_samples_computed", -1))
    table, summary = run_timing.study_timing(benchmarks, kernel, cores, samples_computed=computed)
    csv_path = write_text_atomic(f"{stem}.csv", table.to_csv())
    md_path = write_text_atomic(f"{stem}.md", run_timing.study_timing_markdown(table, summary))
    logging.info(
        "study wall %.1f s, kernel %.2f core-s on %d cores: wall / (kernel / cores) = %.2f",
        summary["study_wall_s"],
        summary["kernel_time_s"],
        summary["cores"],
        summary["ratio"],
    )
    return csv_path, md_path


def figures_stage(
    samples_path,
    design_path,
    outputs: dict,
    history_outputs: dict,
    seed: int = 0,
    roughness: dict | None = None,
    heavy_event_quantile: float = 0.9,
):
    """Write study figures (PNG): ``outputs`` maps names of :data:`FIGURES` to paths (any
    subset: the workflow draws them in two jobs side by side), ``history_outputs`` bridges
    to the paths of their representative time histories (possibly none);
    ``roughness`` maps each bridge to its roughness realizations file (required for the
    ``roughness_psd`` figure).

    The representative event of a bridge (:func:`bridgevbi.study.figures.representative_samples`:
    the median DAF of its heavy events) is simulated again from ``design_path`` (the
    study's ``design.json``; :func:`bridgevbi.study.figures.resimulate_sample` checks its
    peaks against ``samples.nc``), so it need not be among the stored histories; the
    design's relative paths refer to its folder."""
    # deferred: matplotlib (and scipy.stats through the tables), which only this stage needs
    from bridgevbi.study import figures

    samples = xr.load_dataset(samples_path)
    qh = float(heavy_event_quantile)
    unknown = sorted(set(outputs) - set(FIGURES))
    if unknown:
        raise ValueError(f"unknown figures {unknown}; expected some of {list(FIGURES)}")
    plots = {
        "daf_by_road_class": lambda p: figures.plot_daf_by_road_class(samples, path=p),
        "daf_vs_speed": lambda p: figures.plot_daf_vs_speed(samples, path=p),
        "daf_vs_weight": lambda p: figures.plot_daf_vs_weight(samples, path=p, heavy_event_quantile=qh),
        "dynamic_increment": lambda p: figures.plot_dynamic_increment(
            samples, path=p, heavy_event_quantile=qh
        ),
        # samples are ordered by bridge, stream, event and road class: shuffled for the
        # running mean
        "convergence": lambda p: figures.plot_convergence(samples, shuffle_seed=seed, path=p),
        "solve_time": lambda p: figures.plot_solve_time(samples, path=p),
    }
    for name, path in outputs.items():
        if name in plots:
            plots[name](path)
    if "roughness_psd" in outputs:
        if not roughness:
            raise ScenarioError("roughness", "the roughness_psd figure needs the realization files")
        figures.plot_roughness_psd(
            {b: xr.load_dataset(p) for b, p in roughness.items()}, path=outputs["roughness_psd"]
        )
    if not history_outputs:
        return
    design = Design.read(design_path).resolved(Path(design_path).parent).to_json()
    chosen = figures.representative_samples(samples, heavy_event_quantile=qh)
    governing = figures.governing_stations(samples)
    girders = figures.governing_girders(samples, heavy_event_quantile=qh)
    if "bridge" not in samples.variables and "" in chosen:
        chosen = {b: chosen[""] for b in history_outputs}
        governing = {(b, r): v for b in history_outputs for (_, r), v in governing.items()}
    for bridge, path in history_outputs.items():
        if bridge not in chosen:
            raise ScenarioError("bridges", f"no sample with a finite displacement DAF on bridge {bridge!r}")
        event = figures.resimulate_sample(design, samples, chosen[bridge])
        figures.plot_time_history(
            event,
            sample=chosen[bridge],
            label=bridge,
            station=governing.get((bridge, "displacement")),
            path=path,
            girder=girders.get(bridge),
        )
