title: 'Every engine against the closed forms: restitution, contact time, oblique impacts, spin, sliding
  to rolling, grazing impacts, convergence in dt, wall time'
command: ./run snakemake --cores 2 results/validation/verification.md  (python -m validation.run_suite
  --out results/validation)
source: results/validation/verification.png
cost: 125 s wall on 2 shared cores
measured:
  date: '2026-12-24'
  git_revision: f33317e
  machine: 2 vCPUs, AMD EPYC
origin: copied
