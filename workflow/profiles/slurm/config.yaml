# Run a study on a SLURM cluster through the maintained executor plugin
# (snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --config engine=liggghts
#   snakemake --profile workflow/profiles/slurm -n        # dry run: what would be submitted
# LIGGGHTS piles ask for MPI ranks through resources (tasks); our engine is serial.
# Runtimes in minutes, sized from measured runs on a 2-core workstation with headroom:
# a paper pile on ours (~1050 particles) takes minutes, on LIGGGHTS up to about an hour; a
# smoke pile of the speed-error study takes under 1 min on ours, under 5 min on LIGGGHTS.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
default-resources:
  slurm_partition: "compute"
  runtime: 120          # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  run_pile:
    tasks: 1
  speed_error_run:
    runtime: 30
    mem_mb: 1000
  speed_error:
    runtime: 15
  hard_cases:
    runtime: 30
  scale_liggghts:
    # serial and 1-/2-rank MPI runs of up to 1e5 particles, a few hundred steps each
    tasks: 2
    runtime: 20
    mem_mb: 4000
