"""Snakemake script: a bridge's modal dataset (bridgevbi.study.pipeline.modal_stage)."""

import json
import logging

from bridgevbi.study.pipeline import modal_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    path = modal_stage(json.loads(snakemake.params.bridge), snakemake.output[0])
logging.info("wrote %s", path)
