"""Where a study's samples come from: package version, git state, code digest, and the
fingerprints that decide whether a chunk solved before may be reused.

A chunk's fingerprint (:func:`fingerprint`) hashes its scenarios, metadata and sample
range with what is common to the request (:func:`common_fingerprint`: the chunk layout, the
package version, :func:`code_digest`, the seed, the contents of the declared input files).
Paths enter as the caller wrote them, so a study whose design holds paths relative to its
folder keeps its fingerprints when the folder moves.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
from pathlib import Path

import numpy as np

import bridgevbi
from bridgevbi.vehicles.database import default_database_path


def study_provenance(seed) -> dict:
    """Package version, git commit and study seed, as NetCDF-safe attribute values."""
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    entropy = root.entropy
    commit, dirty = git_state()
    return {
        "bridgevbi_version": bridgevbi.__version__,
        "git_commit": commit,
        "git_dirty": dirty,
        # NetCDF attributes hold at most 64-bit integers; larger entropy is kept as text
        "study_seed": int(entropy) if isinstance(entropy, int) and 0 <= entropy < 2**63 else str(entropy),
        "study_seed_spawn_key": json.dumps(list(root.spawn_key)),
        "seed_rule": "roughness of sample i: numpy.random.default_rng(SeedSequence(study_seed, "
        "spawn_key=study_seed_spawn_key).spawn(n)[i])",
    }


def git_state() -> tuple[str, int]:
    """HEAD of the git work tree holding the package source, and 1 if it has changes;
    ("unknown", -1) for an installed copy or without git."""
    here = Path(__file__).resolve().parent
    try:
        top = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "--show-toplevel"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        # an installed copy inside some repository's folder (a venv in a checkout) is not that
        # repository's source: only a checkout whose src/bridgevbi holds this file counts
        if top.returncode != 0 or Path(top.stdout.strip()).resolve() / "src" / "bridgevbi" != here.parent:
            return "unknown", -1
        head = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10
        )
        if head.returncode != 0:
            return "unknown", -1
        status = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        return head.stdout.strip(), int(bool(status.stdout.strip())) if status.returncode == 0 else -1
    except (OSError, subprocess.SubprocessError):
        return "unknown", -1


def code_digest() -> str:
    """SHA-256 over the package's source and data files (``*.py``, ``*.json``, ``*.yaml``,
    ``*.md`` under ``bridgevbi/``) and the default vehicle database, in path order.

    It stands for "the code that computes a sample" in the chunk fingerprints: a commit
    that changes only the workflow, the tests or the documentation leaves it unchanged, so
    the chunks solved before are reused; any change of the package recomputes them.  Paths
    enter relative to the package, so a moved checkout has the same digest.
    """
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    files = sorted(
        p
        for p in root.rglob("*")
        if p.suffix in (".py", ".json", ".yaml", ".md") and "__pycache__" not in p.parts
    )
    for path in files + [default_database_path()]:
        h.update(str(path.relative_to(root) if root in path.parents else path.name).encode())
        h.update(b"\0")
        if path.is_file():
            h.update(file_digest(path).encode())
    return h.hexdigest()


def common_fingerprint(layout: int, version: str, seeds: list, input_files, base_dir=None) -> dict:
    """What every chunk fingerprint of a request shares.

    Parameters
    ----------
    layout : int
        Version of the chunk file layout.
    version : str
        Package version.
    seeds : list of numpy.random.SeedSequence
        The samples' seeds (:func:`bridgevbi.study.seeds.sample_seeds`).
    input_files : list of path
        Declared input files, keyed by the name given; relative names are read from
        ``base_dir`` (default the current directory).
    """
    n = len(seeds)
    base = Path(base_dir) if base_dir is not None else Path()
    return {
        "layout": layout,
        "version": version,
        "code": code_digest(),
        "entropy": str(seeds[0].entropy) if n else "",
        "root_spawn_key": list(seeds[0].spawn_key[:-1]) if n else [],
        "inputs": {str(f): file_digest(base / f) for f in (input_files or [])},
    }


def fingerprint(common: dict, scenarios, metadata, keep, first: int, stop: int) -> str:
    """SHA-256 of a chunk's request: ``common`` (:func:`common_fingerprint`), its sample
    range ``[first, stop)``, kept histories, scenarios and metadata."""
    payload = {
        "common": common,
        "first": first,
        "stop": stop,
        "keep": keep,
        "scenarios": scenarios,
        "metadata": metadata,
    }
    text = json.dumps(payload, sort_keys=True, default=_json_default, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def file_digest(path) -> str:
    """SHA-256 of a file's bytes (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _json_default(value):
    # full arrays, not their abbreviated repr: two different trajectories must not collide
    if isinstance(value, np.ndarray):
        return {"__ndarray__": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return repr(value)
