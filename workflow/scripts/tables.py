"""Snakemake script: the study tables (bridgevbi.study.pipeline.tables_stage)."""

import logging

from bridgevbi.study.pipeline import stage_errors, tables_stage

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    tables_stage(
        snakemake.input.samples,
        dict(zip(snakemake.params.bridges, snakemake.input.modal)),
        snakemake.params.stems,
        heavy_event_quantile=snakemake.params.heavy_event_quantile,
    )
logging.info("wrote %s", ", ".join(snakemake.output))
