rule verification_suite:
    """Every engine against the closed-form contact cases: tables and figure (validation/)."""
    input:
        code=fingerprint("verification", *SHARED_SOURCES,
                         *sorted(str(p) for p in Path("validation").rglob("*.py")),
                         *sorted(str(p) for p in Path("decks").glob("*/verify/*")),
                         *(f for files in ENGINE_SOURCES.values() for f in files),
                         "config/scenes/smoke_mono.yaml", "config/scenes/paper_mono.yaml"),
    output:
        table="results/validation/verification.csv",
        summary="results/validation/summary.csv",
        markdown="results/validation/verification.md",
        png="results/validation/verification.png",
        pdf="results/validation/verification.pdf",
    params:
        out="results/validation",
    log:
        "logs/validation/suite.log",
    benchmark:
        "results/benchmarks/validation/suite.tsv"
    shell:
        "python -m validation.run_suite --out {params.out} > {log} 2>&1"
