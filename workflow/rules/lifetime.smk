# The lifetime stages (issue 12; only with the `lifetime` key): a long traffic record through
# each bridge's influence lines block by block, its critical and fatigue events solved with
# the coupled engine (each on a road surface of its own), and the extreme-value and
# fatigue statistics (bridgevbi.study.lifetime).
#
#   lifetime_static (per bridge) -> lifetime_dynamic (per bridge, dask) -> extremes -> extremes_figures
LIFETIME_SETTINGS = lifetime_settings(config) if LIFETIME else {}
LIFETIME_CONFIG = canonical({k: config.get(k) for k in ("seed", "bridges", "traffic", "road_classes",
                                                         "lead_in_length", "lifetime", "fatigue")})


rule lifetime_static:
    input:
        modal=f"{RESULTS}/modal/{{bridge}}.nc",
        # a WIM record is the traffic stage's table; a sampled one is drawn block by block
        traffic=[f"{RESULTS}/traffic/{LIFETIME_SETTINGS['traffic']}.parquet"] if LIFETIME_SETTINGS.get("wim") else [],
    output:
        static=f"{RESULTS}/extremes/{{bridge}}/static.nc",
        events=f"{RESULTS}/extremes/{{bridge}}/events.parquet",
        summary=f"{RESULTS}/extremes/{{bridge}}/events_summary.csv",
    params:
        config=LIFETIME_CONFIG,
    # the blocks are shared among the granted cores (seeded per block: the same result on any)
    threads: workflow.cores
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/lifetime_static/{{bridge}}.tsv"
    log:
        f"{RESULTS}/logs/lifetime_static/{{bridge}}.log",
    script:
        "../scripts/lifetime_static.py"


rule lifetime_dynamic:
    input:
        static=f"{RESULTS}/extremes/{{bridge}}/static.nc",
        events=f"{RESULTS}/extremes/{{bridge}}/events.parquet",
        summary=f"{RESULTS}/extremes/{{bridge}}/events_summary.csv",
        modal=f"{RESULTS}/modal/{{bridge}}.nc",
    output:
        f"{RESULTS}/extremes/{{bridge}}/dynamic.nc",
    params:
        # not an output: Snakemake would delete it on failure and resume would be lost
        chunk_dir=lambda wc: f"{RESULTS}/extremes/{wc.bridge}/chunks",
        config=canonical({k: config.get(k) for k in ("seed", "bridges", "traffic", "road_classes", "lead_in_length",
                                                      "lifetime", "fatigue", "solver", "chunk_size",
                                                      "track_spacing", "coherence")}),
        scheduler_address=config["scheduler_address"],
    threads: workflow.cores
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/lifetime_dynamic/{{bridge}}.tsv"
    log:
        f"{RESULTS}/logs/lifetime_dynamic/{{bridge}}.log",
    script:
        "../scripts/lifetime_dynamic.py"


rule extremes:
    input:
        static=[f"{RESULTS}/extremes/{b}/static.nc" for b in BRIDGES],
        dynamic=[f"{RESULTS}/extremes/{b}/dynamic.nc" for b in BRIDGES],
    output:
        stats=[f"{RESULTS}/extremes/{b}.nc" for b in BRIDGES],
        tables=report(
            expand(f"{RESULTS}/tables/{{name}}.{{ext}}", name=("extremes", "fatigue"), ext=("csv", "md")),
            caption="../report/extremes_tables.rst",
            category="Lifetime",
        ),
    params:
        config=LIFETIME_CONFIG,
        bridges=list(BRIDGES),
        stems={name: f"{RESULTS}/tables/{name}" for name in ("extremes", "fatigue")},
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/extremes.tsv"
    log:
        f"{RESULTS}/logs/extremes.log",
    script:
        "../scripts/extremes.py"


rule extremes_figures:
    input:
        stats=[f"{RESULTS}/extremes/{b}.nc" for b in BRIDGES],
        static=[f"{RESULTS}/extremes/{b}/static.nc" for b in BRIDGES],
    output:
        **{f"{name}_{b}": report(f"{RESULTS}/figures/lifetime/{name}_{b}.png", caption=f"../report/{name}.rst",
                                 category="Lifetime", subcategory=b)
           for name in EXTREME_FIGURES for b in BRIDGES},
    params:
        config=LIFETIME_CONFIG,
        bridges=list(BRIDGES),
        names=list(EXTREME_FIGURES),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/extremes_figures.tsv"
    log:
        f"{RESULTS}/logs/extremes_figures.log",
    script:
        "../scripts/extremes_figures.py"
