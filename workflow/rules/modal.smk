rule modal:
    output:
        f"{RESULTS}/modal/{{bridge}}.nc",
    params:
        bridge=lambda wc: canonical(BRIDGES[wc.bridge]),
    conda:
        "../envs/bridgevbi.yaml"
    benchmark:
        f"{RESULTS}/benchmarks/modal/{{bridge}}.tsv"
    log:
        f"{RESULTS}/logs/modal/{{bridge}}.log",
    script:
        "../scripts/modal.py"
