"""Snakemake script: the lifetime statistics and tables (bridgevbi.study.lifetime.extremes_stage)."""

import json

from bridgevbi.study.lifetime import extremes_stage
from bridgevbi.study.pipeline import stage_log

with stage_log(snakemake.log[0]):
    bridges = snakemake.params.bridges
    extremes_stage(
        json.loads(snakemake.params.config),
        dict(zip(bridges, snakemake.input.static)),
        dict(zip(bridges, snakemake.input.dynamic)),
        dict(zip(bridges, snakemake.output.stats)),
        snakemake.params.stems,
    )
