rule design:
    input:
        events=all_events(),
        summaries=all_summaries(),
        modal=all_modal(),
        roughness=all_roughness(),
    output:
        f"{RESULTS}/design.json",
    params:
        config=canonical({k: config[k] for k in ("seed", "bridges", "traffic", "road_classes",
                                                 "events_per_bridge", "lead_in_length",
                                                 "keep_histories", "solver")}),
        bridges=list(BRIDGES),
        traffic=list(TRAFFIC),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/design.tsv"
    log:
        f"{RESULTS}/logs/design.log",
    script:
        "../scripts/design.py"
