rule simulate_event:
    input:
        scenario=scenario_file,
    output:
        event=f"{RESULTS_DIR}/events/{{scenario}}.nc",
    conda:
        "../envs/bridgevbi.yaml"
    log:
        f"{RESULTS_DIR}/logs/simulate_event/{{scenario}}.log",
    threads: 1
    script:
        "../scripts/simulate_event.py"
