"""Snakemake script: events of one stream on one bridge (bridgevbi.study.pipeline.events_stage)."""

import json
import logging

from bridgevbi.study.pipeline import events_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")  # noqa: F821
with stage_errors(snakemake.log[0]):  # noqa: F821
    events_stage(snakemake.input.traffic, snakemake.input.modal, snakemake.output.events,  # noqa: F821
                 snakemake.output.summary, lead_in_length=snakemake.params.lead_in,  # noqa: F821
                 events=json.loads(snakemake.params.events), stream=snakemake.wildcards.traffic)  # noqa: F821
logging.info("wrote %s", snakemake.output.events)  # noqa: F821
