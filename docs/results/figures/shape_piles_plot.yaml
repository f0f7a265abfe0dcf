title: Angle of repose and the dip index D against grain shape, rising funnel and rain control, mean over
  seeds with 95 % intervals
command: ./run snakemake --cores 2 --keep-going --configfile config/clump_piles.yaml
config: config/clump_piles.yaml
source: results/ours/shape_study/shapes.png
measured:
  date: '2026-12-24'
  git_revision: 9f9636b
  machine: 2 vCPUs, AMD EPYC
origin: copied
