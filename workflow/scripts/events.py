"""Snakemake script: events of one stream on one bridge (bridgevbi.study.pipeline.events_stage)."""

import json
import logging

from bridgevbi.study.pipeline import events_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    events_stage(
        snakemake.input.traffic,
        snakemake.input.modal,
        snakemake.output.events,
        snakemake.output.summary,
        lead_in_length=snakemake.params.lead_in,
        events=json.loads(snakemake.params.events),
        stream=snakemake.wildcards.traffic,
    )
logging.info("wrote %s", snakemake.output.events)
