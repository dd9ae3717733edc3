# The modal model of a bridge and the events of every stream on it are one job per bridge
# (bridgevbi.study.pipeline.bridge_events_stage): each part takes a second or less, and a
# job of its own cost about a second of interpreter start and imports.  Each part keeps
# its own log; a change to the bridge or to one stream's events reruns the bridge's job.
rule bridge_events:
    input:
        traffic=[f"{RESULTS}/traffic/{t}.parquet" for t in TRAFFIC],
    output:
        modal=f"{RESULTS}/modal/{{bridge}}.nc",
        events=[f"{RESULTS}/events/{{bridge}}/{t}.parquet" for t in TRAFFIC],
        summaries=[f"{RESULTS}/events/{{bridge}}/{t}_summary.csv" for t in TRAFFIC],
    params:
        bridge=lambda wc: canonical(BRIDGES[wc.bridge]),
        lead_in=config["lead_in_length"],
        events=canonical({t: TRAFFIC[t]["events"] for t in TRAFFIC}),
        streams=list(TRAFFIC),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/bridge_events/{{bridge}}.tsv"
    log:
        modal=f"{RESULTS}/logs/modal/{{bridge}}.log",
        events=[f"{RESULTS}/logs/events/{{bridge}}_{t}.log" for t in TRAFFIC],
    script:
        "../scripts/bridge_events.py"
