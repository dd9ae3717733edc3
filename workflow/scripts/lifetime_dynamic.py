"""Snakemake script: the lifetime record's critical and fatigue events solved with the
coupled engine (bridgevbi.study.lifetime.lifetime_dynamic_stage).

Guarded by __main__ because dask's worker processes re-import the main module.
"""

import json

from bridgevbi.study.lifetime import lifetime_dynamic_stage
from bridgevbi.study.pipeline import stage_errors

if __name__ == "__main__":
    with stage_errors(snakemake.log[0]):
        lifetime_dynamic_stage(
            json.loads(snakemake.params.config),
            snakemake.wildcards.bridge,
            snakemake.input.static,
            snakemake.input.events,
            snakemake.input.summary,
            snakemake.input.modal,
            snakemake.output[0],
            snakemake.params.chunk_dir,
            n_workers=snakemake.threads,
            scheduler_address=snakemake.params.scheduler_address,
            log=snakemake.log[0],
        )
