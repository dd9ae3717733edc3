"""Peak memory of the solve stage's dask workers on the TVDUM-size study (issue 14).

Run:  python benchmarks/bench_worker_memory.py [--study tvdum|default] [--workers 2]
      (TVDUM: about 1.5 min for the design and 1-2 min for the solve on 2 cores)

Builds the study's design with ``snakemake ... design`` into a temporary ``results_dir``,
starts the study's own LocalCluster (:func:`bridgevbi.study.cluster.connect`: one-thread
workers from a forkserver, as the solve stage starts them), and solves every sample
through :func:`bridgevbi.study.pipeline.solve_stage` on it.  Prints, per worker, the
resident memory before the first sample and the peak over the solve (``VmHWM`` of
``/proc/<pid>/status``: the kernel's high-water mark of the process, every page it held at
once), with the chunk size of the study (20 samples of about 100 vehicles for TVDUM).

Prints measured figures only; the target (≤ 400 MB) is in the README of this folder.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STUDIES = {"default": None, "tvdum": ROOT / "config" / "studies" / "tvdum_three_span.yaml"}


def _status_mb(field: str) -> float:
    """A memory field of this process's ``/proc/self/status`` [MB]."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024
    raise RuntimeError(f"{field} not in /proc/self/status")


def worker_memory() -> tuple[float, float]:
    """(VmRSS, VmHWM) of the calling worker [MB]."""
    return _status_mb("VmRSS"), _status_mb("VmHWM")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", choices=sorted(STUDIES), default="tvdum")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()

    import json

    import yaml

    from bridgevbi.study import cluster
    from bridgevbi.study.pipeline import solve_stage

    config_file = STUDIES[args.study]
    with tempfile.TemporaryDirectory(prefix="bench_worker_memory_") as tmp:
        cmd = [sys.executable, "-m", "snakemake", "--cores", str(args.workers), "--quiet", "all"]
        if config_file is not None:
            cmd += ["--configfile", str(config_file)]
        cmd += ["--config", f"results_dir={tmp}", "--", "design"]
        subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        study = yaml.safe_load(config_file.read_text())["study"] if config_file else "default"
        chunk_size = (yaml.safe_load(config_file.read_text()) if config_file else {}).get("chunk_size", 50)
        folder = Path(tmp) / study
        design = folder / "design.json"
        n = len(json.loads(design.read_text())["scenarios"])

        client, local = cluster.connect(None, args.workers)
        try:
            before = client.run(worker_memory)
            t0 = time.perf_counter()
            solve_stage(
                design,
                folder / "samples.nc",
                folder / "histories.nc",
                folder / "chunks",
                yaml.safe_load((config_file or ROOT / "config" / "config.yaml").read_text())["seed"],
                scheduler_address=client.scheduler.address,
                chunk_size=chunk_size,
                log=lambda line: None,
            )
            wall = time.perf_counter() - t0
            after = client.run(worker_memory)
        finally:
            cluster.close(client, local)

    print(
        f"study {args.study}: {n} samples in chunks of {chunk_size}, {args.workers} workers,"
        f" solve {wall:.1f} s"
    )
    print(f"{'worker':<28} {'RSS before [MB]':>16} {'RSS after [MB]':>15} {'peak VmHWM [MB]':>16}")
    for address in sorted(after):
        print(
            f"{address:<28} {before[address][0]:>16.0f} {after[address][0]:>15.0f} {after[address][1]:>16.0f}"
        )
    print(
        f"largest worker peak: {max(v[1] for v in after.values()):.0f} MB (pid of this script {os.getpid()})"
    )


if __name__ == "__main__":
    main()
