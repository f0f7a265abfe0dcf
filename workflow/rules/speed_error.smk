# Speed against error (validation/speed_error), hard cases (validation/hard_cases) and the
# LIGGGHTS scaling bench (bench/scale_liggghts.py).  Targets:
#   speed_error      results/speed_error/{speed_error.csv, speed_error.md, pareto.png, pareto.pdf}
#   hard_cases       results/hard_cases/{hard_cases.csv, hard_cases.md, quiescent_energy.png, ...}
#   scale_liggghts   results/bench/scale_liggghts.csv
# The study (settings, seeds, engines) is validation/speed_error/study.yaml; each pile gets its
# setting's knobs through params, so editing one setting reruns only its piles.  Piles made
# outside Snakemake (python -m validation.speed_error study) can be adopted with
#   snakemake -s ... --touch speed_error_run targets (mtime alone would rerun them all).
import json
import sys

sys.path.insert(0, workflow.basedir)
from validation.speed_error.study import load_study as _se_load, runs_of as _se_runs, \
    knobs_of as _se_knobs

SPEED_ERROR_STUDY = "validation/speed_error/study.yaml"
_SE = _se_load(SPEED_ERROR_STUDY)
SPEED_ERROR_SOURCES = python_files("validation/speed_error")
HARD_CASE_SOURCES = python_files("validation/hard_cases")
SPEED_ERROR_RUNS = [f"runs/speed_error/{name}/{engine}/seed{seed}"
                    for name in _SE["settings"] for engine, seed in _se_runs(_SE, name)]


rule speed_error_run:
    """One pile of the speed-against-error study (a failed pile is a result: exit 0, run.json
    says why)."""
    input:
        scene=ancient(_SE["scene"]),
        code=lambda w: fingerprint(f"speed-error-run-{w.engine}", *ENGINE_SOURCES[w.engine],
                                   *SHARED_SOURCES, *SPEED_ERROR_SOURCES, _SE["scene"]),
    output:
        directory("runs/speed_error/{setting}/{engine}/seed{seed}"),
    params:
        knobs=lambda w: json.dumps(_se_knobs(_SE, w.setting), sort_keys=True),
        study=SPEED_ERROR_STUDY,
    resources:
        tasks=1,
    log:
        "logs/speed_error/{setting}/{engine}/seed{seed}.log",
    benchmark:
        "results/benchmarks/speed_error/{setting}/{engine}/seed{seed}.tsv"
    wildcard_constraints:
        setting=r"[^/]+",
        engine="ours|liggghts",
        seed=r"\d+",
    shell:
        "python -m validation.speed_error run --study {params.study} --setting {wildcards.setting} "
        "--engine {wildcards.engine} --seed {wildcards.seed} --out {output} > {log} 2>&1"


rule speed_error:
    """Cost and error of every setting against the reference: table and Pareto figure."""
    input:
        runs=SPEED_ERROR_RUNS,
        study=ancient(SPEED_ERROR_STUDY),
        code=fingerprint("speed-error-analysis", *SPEED_ERROR_SOURCES, *POSTPROCESS_SOURCES,
                         SPEED_ERROR_STUDY),
    output:
        table="results/speed_error/speed_error.csv",
        markdown="results/speed_error/speed_error.md",
        runs="results/speed_error/runs.csv",
        png="results/speed_error/pareto.png",
        pdf="results/speed_error/pareto.pdf",
    params:
        out="results/speed_error",
        runs="runs/speed_error",
    log:
        "logs/speed_error/analyse.log",
    benchmark:
        "results/benchmarks/speed_error/analyse.tsv"
    shell:
        "python -m validation.speed_error analyse --study {input.study} --runs {params.runs} "
        "--out {params.out} > {log} 2>&1"


rule hard_cases:
    """Numerical stability on hard cases: table (CSV, markdown) and figures."""
    input:
        code=fingerprint("hard-cases", *HARD_CASE_SOURCES, *SPEED_ERROR_SOURCES, *SHARED_SOURCES,
                         *ENGINE_SOURCES["ours"], *ENGINE_SOURCES["liggghts"],
                         "config/scenes/smoke_mono.yaml", "config/scenes/paper_mono.yaml"),
    output:
        table="results/hard_cases/hard_cases.csv",
        markdown="results/hard_cases/hard_cases.md",
        quiescent="results/hard_cases/quiescent_energy.png",
        overdamped="results/hard_cases/overdamped_wall.png",
    params:
        out="results/hard_cases",
    log:
        "logs/hard_cases/hard_cases.log",
    benchmark:
        "results/benchmarks/hard_cases/hard_cases.tsv"
    shell:
        "python -m validation.hard_cases --out {params.out} > {log} 2>&1"


rule scale_liggghts:
    """LIGGGHTS ns per particle-step against N, serial and MPI 1 and 2 ranks."""
    input:
        script="bench/scale_liggghts.py",
        deck="bench/scale_box.liggghts",
    output:
        "results/bench/scale_liggghts.csv",
    params:
        sizes="1000 10000 100000",
        steps=300,
    resources:
        tasks=2,
    log:
        "logs/bench/scale_liggghts.log",
    benchmark:
        "results/benchmarks/bench/scale_liggghts.tsv"
    shell:
        "python -m bench.scale_liggghts --sizes {params.sizes} --steps {params.steps} "
        "--out {output} > {log} 2>&1"
