rule ensemble:
    """A variant's seeds on one engine -> apex-aligned mean profile, metric summary, per-run table."""
    input:
        runs=lambda w: seed_runs(w.engine, w.variant),
        code=POSTPROCESS_CODE,
    output:
        profile="results/tables/{engine}/{variant}/profile.csv",
        summary="results/tables/{engine}/{variant}/summary.csv",
        runs="results/tables/{engine}/{variant}/runs.csv",
    params:
        bin_width_m=config["bin_width_m"],
    log:
        "logs/ensemble/{engine}/{variant}.log",
    benchmark:
        "results/benchmarks/ensemble/{engine}/{variant}.tsv"
    shell:
        "python -m postprocess.ensemble {input.runs} --label {wildcards.variant} "
        "--bin-width-m {params.bin_width_m} --profile-out {output.profile} "
        "--summary-out {output.summary} --runs-out {output.runs} > {log} 2>&1"


rule seed_table:
    """A variant's seeds, used and replaced -> seed, status, reason (from each run.json)."""
    input:
        runs=lambda w: seed_runs(w.engine, w.variant),
        failed=lambda w: failed_seed_runs(w.engine, w.variant),
        code=POSTPROCESS_CODE,
    output:
        "results/tables/{engine}/{variant}/seeds.csv",
    log:
        "logs/seeds/{engine}/{variant}.log",
    shell:
        "python workflow/scripts/seed_table.py --out {output} --used {input.runs} "
        "--replaced {input.failed} > {log} 2>&1"
