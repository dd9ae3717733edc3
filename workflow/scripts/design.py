"""Snakemake script: the sample design (bridgevbi.study.pipeline.design_stage)."""

import json
import logging

from bridgevbi.study.pipeline import design_stage, stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")  # noqa: F821
with stage_errors(snakemake.log[0]):  # noqa: F821
    pairs = [(b, t) for b in snakemake.params.bridges for t in snakemake.params.traffic]  # noqa: F821
    design_stage(json.loads(snakemake.params.config),  # noqa: F821
                 dict(zip(pairs, snakemake.input.events)),  # noqa: F821
                 dict(zip(pairs, snakemake.input.summaries)),  # noqa: F821
                 dict(zip(snakemake.params.bridges, snakemake.input.modal)),  # noqa: F821
                 snakemake.output[0],  # noqa: F821
                 roughness=dict(zip(snakemake.params.bridges, snakemake.input.roughness)))  # noqa: F821
logging.info("wrote %s", snakemake.output[0])  # noqa: F821
