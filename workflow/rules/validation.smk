rule verification_suite:
    """Every engine against the closed-form contact cases: table and figure."""
    input:
        sources=SHARED_SOURCES + sorted(str(p) for p in Path("validation").glob("*.py")),
    output:
        table="results/validation/verification.csv",
        png="results/validation/verification.png",
    log:
        "logs/validation/suite.log",
    benchmark:
        "results/benchmarks/validation/suite.tsv"
    shell:
        "python -m validation.run_suite --out results/validation > {log} 2>&1"
