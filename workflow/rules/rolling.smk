rule rolling_study:
    """Angle of repose, height and lost particles against rolling friction (config
    rolling_study, laid over the main study by config/rolling.yaml): one table and figure from
    the run directories of its groups (each a variant on an engine, over the variant's seeds)."""
    input:
        runs=lambda w: [d for g in config["rolling_study"]["groups"]
                        for d in seed_runs(g["engine"], g["variant"])],
        code=POSTPROCESS_CODE,
    output:
        png=report_png("results/rolling/repose.png"),
        pdf="results/rolling/repose.pdf",
        table="results/rolling/repose.csv",
        runs="results/rolling/repose_runs.csv",
        md="results/rolling/repose.md",
    log:
        "logs/rolling/repose.log",
    benchmark:
        "results/benchmarks/rolling/repose.tsv"
    shell:
        "python -m postprocess.rolling_study {input.runs} --out-stem results/rolling/repose "
        "> {log} 2>&1"
