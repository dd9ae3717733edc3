"""The sample design of a study (``design.json``) and the files its scenarios refer to.

``design.json`` holds one scenario and one metadata dict per sample, the samples whose time
histories are kept and the input files whose contents enter the chunk fingerprints.  Its
paths (each scenario's ``bridge.modal_file`` and ``road.roughness.file``, the input files)
are relative to the folder of ``design.json``, the study folder, and are resolved against
it when the design is read for solving (:meth:`Design.resolved`): a checkout that moves
keeps its design, its fingerprints and therefore its solved chunks.
"""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import xarray as xr

from bridgevbi.io import write_json_atomic


@dataclass(frozen=True)
class Design:
    """What ``design.json`` holds.

    Attributes
    ----------
    scenarios : list of dict
        One :func:`bridgevbi.simulate` scenario per sample.
    metadata : list of dict
        Per sample, the scalars stored with its summary (same keys in every dict).
    keep_histories : list of int
        Samples whose time histories are stored.
    input_files : list of str
        Files the scenarios refer to (modal datasets, roughness realizations).
    """

    scenarios: list = field(default_factory=list)
    metadata: list = field(default_factory=list)
    keep_histories: list = field(default_factory=list)
    input_files: list = field(default_factory=list)

    def to_json(self) -> dict:
        """The JSON mapping of ``design.json`` (paths as they are in the record)."""
        return {
            "scenarios": self.scenarios,
            "metadata": self.metadata,
            "keep_histories": self.keep_histories,
            "input_files": self.input_files,
        }

    def relative_to(self, folder) -> Design:
        """The design with its absolute paths made relative to ``folder``."""
        base = Path(folder).resolve()
        return self._map(lambda p: _relative(p, base))

    def resolved(self, folder) -> Design:
        """The design with its relative paths made absolute against ``folder``."""
        base = Path(folder).resolve()
        return self._map(lambda p: _absolute(p, base))

    def write(self, path) -> Path:
        """Write ``design.json`` at ``path`` (atomically) with paths relative to its folder,
        on one line: the C encoder of :mod:`json` takes no indent, and the indented file
        of the default study's 879 samples took 0.75 s of its design stage's 3 s."""
        path = Path(path)
        return write_json_atomic(path, self.relative_to(path.parent).to_json(), indent=None)

    @classmethod
    def read(cls, path) -> Design:
        """A ``design.json`` as stored (paths relative to its folder; see :meth:`resolved`)."""
        with open(path) as fh:
            data = json.load(fh)
        return cls(data["scenarios"], data["metadata"], data["keep_histories"], data["input_files"])

    def _map(self, fn: Callable[[str], str]) -> Design:
        return Design(
            [map_scenario_paths(sc, fn) for sc in self.scenarios],
            self.metadata,
            self.keep_histories,
            sorted(fn(str(p)) for p in self.input_files),
        )


def map_scenario_paths(scenario: dict, fn: Callable[[str], str]) -> dict:
    """A copy of ``scenario`` with ``fn`` applied to its file paths: ``bridge.modal_file``
    (when a path, not a mapping of CSV files) and ``road.roughness.file``."""
    sc = copy.deepcopy(scenario)
    bridge = sc.get("bridge")
    if isinstance(bridge, dict) and isinstance(bridge.get("modal_file"), str):
        bridge["modal_file"] = fn(bridge["modal_file"])
    roughness = (sc.get("road") or {}).get("roughness") if isinstance(sc.get("road"), dict) else None
    if isinstance(roughness, dict) and isinstance(roughness.get("file"), str):
        roughness["file"] = fn(roughness["file"])
    return sc


def _relative(path: str, base: Path) -> str:
    if not os.path.isabs(path):
        return path
    try:
        return Path(os.path.relpath(path, base)).as_posix()
    except ValueError:  # another drive (Windows): no relative path exists
        return path


def _absolute(path: str, base: Path) -> str:
    return path if os.path.isabs(path) else str((base / path).resolve())


def deck_extent(modal_path) -> tuple[float, float]:
    """First and last station [m] of a modal dataset: the ends of the deck."""
    with xr.open_dataset(modal_path) as ds:
        x = ds["x"].values
    return float(x[0]), float(x[-1])


def deck_length(modal_path) -> float:
    """Deck length [m] of a modal dataset (first to last station)."""
    start, end = deck_extent(modal_path)
    return end - start
