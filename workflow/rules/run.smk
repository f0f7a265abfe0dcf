rule run_pile:
    """One pile: a variant's scene on one engine with one seed -> a run directory.
    A failed run exits non-zero (Snakemake discards the output); its reason is in the log."""
    input:
        # the scene's contents are in the fingerprint; its file time alone reruns nothing
        scene=lambda w: ancient(variant(w.variant)["scene"]),
        code=lambda w: pile_code(w.engine, variant(w.variant)["scene"]),
    output:
        directory("runs/{engine}/{variant}/seed{seed}"),
    params:
        overrides=scene_overrides,
    resources:
        # an MPI engine (rundir/engines.py: LIGGGHTS) runs on config liggghts_mpi_ranks ranks
        tasks=lambda w: config.get("liggghts_mpi_ranks", 1) if ENGINES[w.engine].mpi else 1,
    log:
        "logs/run/{engine}/{variant}/seed{seed}.log",
    benchmark:
        "results/benchmarks/run/{engine}/{variant}/seed{seed}.tsv"
    wildcard_constraints:
        engine="|".join(ENGINES),
        seed=r"\d+",
    shell:
        "STRESSDIP_MPI_RANKS={resources.tasks} python -m rundir.launch --engine {wildcards.engine} --scene {input.scene} "
        "--seed {wildcards.seed} --out {output} --quiet {params.overrides} > {log} 2>&1"


rule record_failed_seed:
    """A seed a variant tried and replaced (`failed_seeds`), rerun to record why: the run
    directory holds the failed run.json, and this job succeeds when one was written."""
    input:
        scene=lambda w: ancient(variant(w.variant)["scene"]),
        code=lambda w: pile_code(w.engine, variant(w.variant)["scene"]),
    output:
        directory("runs/failed/{engine}/{variant}/seed{seed}"),
    params:
        overrides=scene_overrides,
    log:
        "logs/run/failed/{engine}/{variant}/seed{seed}.log",
    wildcard_constraints:
        engine="|".join(ENGINES),
        variant=r"[^/]+",
        seed=r"\d+",
    shell:
        "(STRESSDIP_MPI_RANKS=1 python -m rundir.launch --engine {wildcards.engine} --scene {input.scene} "
        "--seed {wildcards.seed} --out {output} --quiet {params.overrides} || test -f {output}/run.json) "
        "> {log} 2>&1"
