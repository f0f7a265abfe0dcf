rule run_pile:
    """One pile: a variant's scene on one engine with one seed -> a run directory.
    Its log gets the engine's progress as it runs (ours every 10 s, LIGGGHTS' thermo lines,
    YADE's checks).  A failed run exits non-zero; its record is runs/.../seed<N>.failed/run.json
    (the log's last line names it)."""
    input:
        # the scene's contents are in the fingerprint; its file time alone reruns nothing
        scene=lambda w: ancient(variant(w.variant)["scene"]),
        code=lambda w: pile_code(w.engine, variant(w.variant)["scene"]),
    output:
        directory("runs/{engine}/{variant}/seed{seed}"),
    # Our engine's threads per pile (numerics.threads, engine/README.md "Threads"): 1.  On
    # these 2 cores a study runs fastest with piles side by side, one thread each (--cores 2:
    # two piles at a time), not one pile at a time on both (bench.cores, README "Both cores").
    threads: 1
    params:
        overrides=pile_overrides,
    resources:
        # an MPI engine (rundir/engines.py: LIGGGHTS) runs on config liggghts_mpi_ranks ranks
        tasks=lambda w: config.get("liggghts_mpi_ranks", 1) if ENGINES[w.engine].mpi else 1,
    message:
        "pile {wildcards.engine} {wildcards.variant} seed {wildcards.seed}: progress in {log}"
    log:
        "logs/run/{engine}/{variant}/seed{seed}.log",
    benchmark:
        "results/benchmarks/run/{engine}/{variant}/seed{seed}.tsv"
    wildcard_constraints:
        engine="|".join(ENGINES),
        seed=r"\d+",
    shell:
        "STRESSDIP_MPI_RANKS={resources.tasks} python -m rundir.launch --engine {wildcards.engine} --scene {input.scene} "
        "--seed {wildcards.seed} --out {output} {params.overrides} > {log} 2>&1"


rule record_failed_seed:
    """A seed a variant tried and replaced (`failed_seeds`), rerun to record why: the run
    directory holds the failed run.json (the launcher records a failure in <out>.failed, moved
    here), and this job succeeds when one was written."""
    input:
        scene=lambda w: ancient(variant(w.variant)["scene"]),
        code=lambda w: pile_code(w.engine, variant(w.variant)["scene"]),
    output:
        directory("runs/failed/{engine}/{variant}/seed{seed}"),
    threads: 1                      # as run_pile
    params:
        overrides=pile_overrides,
    log:
        "logs/run/failed/{engine}/{variant}/seed{seed}.log",
    wildcard_constraints:
        engine="|".join(ENGINES),
        variant=r"[^/]+",
        seed=r"\d+",
    shell:
        "(STRESSDIP_MPI_RANKS=1 python -m rundir.launch --engine {wildcards.engine} --scene {input.scene} "
        "--seed {wildcards.seed} --out {output} --quiet {params.overrides} || "
        "(test -f {output}.failed/run.json && rm -rf {output} && mv {output}.failed {output})) "
        "> {log} 2>&1"
