title: Median relative difference between two engines' readings, per case
command: ./run snakemake --cores 2 results/validation/verification.md  (python -m validation.run_suite
  --out results/validation)
source: results/validation/agreement.csv
cost: 125 s wall on 2 shared cores
measured:
  date: '2026-12-24'
  git_revision: f33317e
  machine: 2 vCPUs, AMD EPYC
origin: copied
pivot:
  index:
  - case
  columns: engines
  values: median_rel_difference
formats:
  ours - liggghts: '{:.1e}'
  ours - yade: '{:.1e}'
  liggghts - yade: '{:.1e}'
