"""Snakemake script: the sample design (bridgevbi.study.pipeline.design_stage)."""

import json
import logging

from bridgevbi.study.pipeline import design_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    pairs = [(b, t) for b in snakemake.params.bridges for t in snakemake.params.traffic]
    design_stage(
        json.loads(snakemake.params.config),
        dict(zip(pairs, snakemake.input.events)),
        dict(zip(pairs, snakemake.input.summaries)),
        dict(zip(snakemake.params.bridges, snakemake.input.modal)),
        snakemake.output[0],
        roughness=dict(zip(snakemake.params.bridges, snakemake.input.roughness)),
    )
logging.info("wrote %s", snakemake.output[0])
