"""Snakemake script: roughness realizations of one bridge (bridgevbi.study.pipeline.roughness_stage)."""

import json
import logging

from bridgevbi.study.pipeline import roughness_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    roughness_stage(
        json.loads(snakemake.params.config),
        snakemake.wildcards.bridge,
        snakemake.input.modal,
        snakemake.output[0],
        summaries=list(snakemake.input.summaries),
    )
logging.info("wrote %s", snakemake.output[0])
