"""Snakemake script: one scenario YAML -> one event NetCDF (bridgevbi.simulate)."""

import logging

from bridgevbi.io import summary_lines, write_netcdf_atomic
from bridgevbi.simulation import simulate
from bridgevbi.study.pipeline import stage_errors

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, format="%(asctime)s %(message)s")
with stage_errors(snakemake.log[0]):
    ds = simulate(snakemake.input.scenario)
    write_netcdf_atomic(ds, snakemake.output.event)
for line in summary_lines(ds):
    logging.info(line)
