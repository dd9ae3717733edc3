rule traffic:
    input:
        # a WIM stream's file (relative to the workflow directory): editing it reruns the stream
        wim=lambda wc: [TRAFFIC[wc.traffic]["wim"]] if "wim" in TRAFFIC[wc.traffic] else [],
    output:
        f"{RESULTS}/traffic/{{traffic}}.parquet",
    params:
        sampler=lambda wc: canonical(TRAFFIC[wc.traffic].get("sampler", {})),
        # the WIM keys of the entry, or null for a sampled stream
        wim=lambda wc: canonical(
            {k: v for k, v in TRAFFIC[wc.traffic].items() if k in ("wim", "bad_rows", "speed_unit", "misfit_warning")}
            if "wim" in TRAFFIC[wc.traffic]
            else None
        ),
        seed=config["seed"],
        index=traffic_index,
        n_streams=len(TRAFFIC),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/traffic/{{traffic}}.tsv"
    log:
        f"{RESULTS}/logs/traffic/{{traffic}}.log",
    script:
        "../scripts/traffic.py"
