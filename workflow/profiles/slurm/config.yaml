# Run a study on a SLURM cluster through the maintained executor plugin
# (snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --config engine=liggghts
# LIGGGHTS piles ask for MPI ranks through resources (tasks); our engine is serial.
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
