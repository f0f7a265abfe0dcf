title: Mean base normal-force profiles of rising-funnel piles by grain shape, multi-sized, mu_r = 0
command: ./run snakemake --cores 2 --keep-going --configfile config/clump_piles.yaml
config: config/clump_piles.yaml
source: results/figures/ours/shape_funnel_profiles.png
measured:
  date: '2026-12-24'
  git_revision: 9f9636b
  machine: 2 vCPUs, AMD EPYC
origin: copied
