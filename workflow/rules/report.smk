rule tables:
    input:
        samples=f"{RESULTS}/samples.nc",
        modal=all_modal(),
    output:
        report(
            expand(f"{RESULTS}/tables/{{name}}.{{ext}}", name=TABLES, ext=("csv", "md")),
            caption="../report/tables.rst",
            category="Tables",
        ),
    params:
        bridges=list(BRIDGES),
        stems={name: f"{RESULTS}/tables/{name}" for name in TABLES},
        heavy_event_quantile=config["heavy_event_quantile"],
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/tables.tsv"
    log:
        f"{RESULTS}/logs/tables.log",
    script:
        "../scripts/tables.py"


# The figures are two jobs that run side by side (with the tables): the statistics of
# samples.nc, and the figures that need the design and the roads (representative time
# histories simulated again, roughness spectra).  Together they were the longest job
# after the solve.
rule figures:
    input:
        samples=f"{RESULTS}/samples.nc",
    output:
        **{name: report(f"{RESULTS}/figures/{name}.png", caption=f"../report/{name}.rst",
                        category="Figures") for name in SAMPLE_FIGURES},
    # the two figure jobs first, the short tables job after the shorter of them
    priority: 1
    params:
        seed=config["seed"],
        bridges=[],
        heavy_event_quantile=config["heavy_event_quantile"],
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/figures.tsv"
    log:
        f"{RESULTS}/logs/figures.log",
    script:
        "../scripts/figures.py"


rule history_figures:
    input:
        samples=f"{RESULTS}/samples.nc",
        # the representative events are simulated again from the design (any sample, not
        # only the stored histories), and checked against samples.nc
        design=f"{RESULTS}/design.json",
        modal=all_modal(),
        roughness=all_roughness(),
    output:
        roughness_psd=report(f"{RESULTS}/figures/roughness_psd.png", caption="../report/roughness_psd.rst",
                             category="Figures"),
        **{f"history_{b}": report(f"{RESULTS}/figures/time_history_{b}.png",
                                  caption="../report/time_history.rst", category="Figures",
                                  subcategory=b) for b in BRIDGES},
    priority: 1
    params:
        seed=config["seed"],
        bridges=list(BRIDGES),
        heavy_event_quantile=config["heavy_event_quantile"],
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/history_figures.tsv"
    log:
        f"{RESULTS}/logs/history_figures.log",
    script:
        "../scripts/figures.py"


rule study_timing:
    # runs last (its inputs are every other stage's outputs) and reads the benchmark file
    # Snakemake writes for each job of the study
    input:
        samples=f"{RESULTS}/samples.nc",
        tables=rules.tables.output,
        figures=rules.figures.output,
        history_figures=rules.history_figures.output,
    output:
        report(
            expand(f"{RESULTS}/tables/study_timing.{{ext}}", ext=("csv", "md")),
            caption="../report/study_timing.rst",
            category="Performance",
        ),
    params:
        benchmarks=all_benchmarks(),
        stem=lambda wc, output: output[0].removesuffix(".csv"),
        cores=workflow.cores,
    conda:
        "../envs/bridgevbi.yaml"
    log:
        f"{RESULTS}/logs/study_timing.log",
    script:
        "../scripts/study_timing.py"
