"""Snakemake script: the per-sample coupled solves (bridgevbi.study.pipeline.solve_stage).

Guarded by __main__ because dask's worker processes re-import the main module.
"""

import json

from bridgevbi.study.pipeline import solve_stage, stage_errors

if __name__ == "__main__":
    with stage_errors(snakemake.log[0]):
        solve_stage(
            snakemake.input.design,
            snakemake.output.samples,
            snakemake.output.histories,
            snakemake.params.chunk_dir,
            snakemake.params.seed,
            n_workers=snakemake.threads,
            scheduler_address=snakemake.params.scheduler_address,
            chunk_size=snakemake.params.chunk_size,
            log=snakemake.log[0],
            config=json.loads(snakemake.params.config),
            timing_output=snakemake.output.timing,
        )
