title: Largest error of each engine against the closed form (or a scipy ODE), per case, variant, time
  step and reading
command: ./run snakemake --cores 2 results/validation/verification.md  (python -m validation.run_suite
  --out results/validation)
source: results/validation/summary.csv
cost: 125 s wall on 2 shared cores
measured:
  date: '2026-12-24'
  git_revision: f33317e
  machine: 2 vCPUs, AMD EPYC
origin: copied
pivot:
  index:
  - case
  - case_title
  - variant
  - dt_label
  - quantity
  - error_kind
  columns: engine
  values: max_error
formats:
  ours: '{:.1e}'
  liggghts: '{:.1e}'
  yade: '{:.1e}'
