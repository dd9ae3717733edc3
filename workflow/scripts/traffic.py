"""Snakemake script: one traffic stream, sampled or read from a WIM file
(bridgevbi.study.pipeline.traffic_stage)."""

import json
import logging

from bridgevbi.study.pipeline import stage_errors, traffic_stage

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    path = traffic_stage(
        json.loads(snakemake.params.sampler),
        snakemake.params.seed,
        snakemake.params.index,
        snakemake.params.n_streams,
        snakemake.output[0],
        wim=json.loads(snakemake.params.wim),
        stream=snakemake.wildcards.traffic,
    )
logging.info("wrote %s", path)
