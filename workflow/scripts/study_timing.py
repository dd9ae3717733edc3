"""Snakemake script: the study's timing table (bridgevbi.study.pipeline.study_timing_stage)."""

import logging

from bridgevbi.study.pipeline import stage_errors, study_timing_stage

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    study_timing_stage(
        dict(snakemake.params.benchmarks),
        snakemake.input.samples,
        snakemake.params.stem,
        snakemake.params.cores,
    )
logging.info("wrote %s", ", ".join(snakemake.output))
