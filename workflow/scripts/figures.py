"""Snakemake script: the study figures (bridgevbi.study.pipeline.figures_stage)."""

import logging

from bridgevbi.study.pipeline import FIGURES, figures_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    out = snakemake.output
    figures_stage(
        snakemake.input.samples,
        snakemake.input.design,
        {name: out[name] for name in FIGURES},
        {b: out[f"history_{b}"] for b in snakemake.params.bridges},
        seed=snakemake.params.seed,
        roughness=dict(zip(snakemake.params.bridges, snakemake.input.roughness)),
        heavy_event_quantile=snakemake.params.heavy_event_quantile,
    )
logging.info("wrote %s", ", ".join(out))
