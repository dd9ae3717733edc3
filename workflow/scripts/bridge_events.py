"""Snakemake script: a bridge's modal dataset and the events of every stream on it
(bridgevbi.study.pipeline.bridge_events_stage)."""

import json

from bridgevbi.study.pipeline import bridge_events_stage

events = json.loads(snakemake.params.events)
bridge_events_stage(
    json.loads(snakemake.params.bridge),
    snakemake.output.modal,
    snakemake.log.modal,
    [
        {
            "name": name,
            "traffic": traffic,
            "events": out,
            "summary": summary,
            "config": events[name],
            "log": log,
        }
        for name, traffic, out, summary, log in zip(
            snakemake.params.streams,
            snakemake.input.traffic,
            snakemake.output.events,
            snakemake.output.summaries,
            snakemake.log.events,
        )
    ],
    lead_in_length=snakemake.params.lead_in,
)
