rule events:
    input:
        traffic=f"{RESULTS}/traffic/{{traffic}}.parquet",
        modal=f"{RESULTS}/modal/{{bridge}}.nc",
    output:
        events=f"{RESULTS}/events/{{bridge}}/{{traffic}}.parquet",
        summary=f"{RESULTS}/events/{{bridge}}/{{traffic}}_summary.csv",
    params:
        lead_in=config["lead_in_length"],
        events=lambda wc: canonical(TRAFFIC[wc.traffic]["events"]),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/events/{{bridge}}_{{traffic}}.tsv"
    log:
        f"{RESULTS}/logs/events/{{bridge}}_{{traffic}}.log",
    script:
        "../scripts/events.py"
