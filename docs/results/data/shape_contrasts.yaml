title: 'Funnel minus rain per grain shape: D(rising funnel) - D(rain control) with its bootstrap 95 %
  CI, multi-sized, mu_r = 0, about a thousand grains'
command: ./run snakemake --cores 2 --keep-going --configfile config/clump_piles.yaml
config: config/clump_piles.yaml
source: results/ours/shape_study/contrasts.csv
measured:
  date: '2026-12-24'
  git_revision: 9f9636b
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- contrast
- shape
- D(a) - D(b) [95 % CI]
- verdict
