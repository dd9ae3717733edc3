"""Snakemake script: study figures (bridgevbi.study.pipeline.figures_stage), for the rules
figures (from samples.nc) and history_figures (time histories and roughness spectra)."""

import logging

from bridgevbi.study.pipeline import FIGURES, figures_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    out = snakemake.output
    names = out.keys()
    figures_stage(
        snakemake.input.samples,
        snakemake.input.get("design"),
        {name: out[name] for name in FIGURES if name in names},
        {b: out[f"history_{b}"] for b in snakemake.params.bridges},
        seed=snakemake.params.seed,
        roughness=dict(zip(snakemake.params.bridges, snakemake.input.get("roughness", []))),
        heavy_event_quantile=snakemake.params.heavy_event_quantile,
    )
logging.info("wrote %s", ", ".join(out))
