rule solve:
    input:
        design=f"{RESULTS}/design.json",
        modal=all_modal(),
    output:
        samples=f"{RESULTS}/samples.nc",
        histories=f"{RESULTS}/histories.nc",
        timing=report(f"{RESULTS}/tables/solve_timing.md", caption="../report/solve_timing.rst",
                      category="Performance"),
    params:
        # not an output: Snakemake would delete it on failure and resume would be lost
        chunk_dir=f"{RESULTS}/chunks",
        seed=config["seed"],
        chunk_size=config["chunk_size"],
        scheduler_address=config["scheduler_address"],
        config=canonical(config),
    threads: workflow.cores
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/solve.tsv"
    log:
        f"{RESULTS}/logs/solve.log",
    script:
        "../scripts/solve.py"
