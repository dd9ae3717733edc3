"""Snakemake script: the lifetime figures (bridgevbi.study.lifetime.extremes_figures_stage)."""

import json

from bridgevbi.study.lifetime import extremes_figures_stage
from bridgevbi.study.pipeline import stage_log

with stage_log(snakemake.log[0]):
    bridges = snakemake.params.bridges
    extremes_figures_stage(
        json.loads(snakemake.params.config),
        dict(zip(bridges, snakemake.input.stats)),
        dict(zip(bridges, snakemake.input.static)),
        {b: {n: snakemake.output[f"{n}_{b}"] for n in snakemake.params.names} for b in bridges},
    )
