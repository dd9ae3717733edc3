"""Snakemake script: the lifetime record's static pass on one bridge
(bridgevbi.study.lifetime.lifetime_static_stage).

Guarded by __main__ because the worker processes re-import the main module.
"""

import json

from bridgevbi.study.lifetime import lifetime_static_stage
from bridgevbi.study.pipeline import stage_log

if __name__ == "__main__":
    with stage_log(snakemake.log[0]):
        lifetime_static_stage(
            json.loads(snakemake.params.config),
            snakemake.wildcards.bridge,
            snakemake.input.modal,
            snakemake.output.static,
            snakemake.output.events,
            snakemake.output.summary,
            n_workers=snakemake.threads,
            traffic_path=snakemake.input.traffic[0] if snakemake.input.traffic else None,
        )
