title: 'Ours at the key point with sphere inertia: the rain control against the rising funnel, each ensemble
  every seed ours settled (funnel - rain: percentile bootstrap 95 % CI)'
command: ./run snakemake --cores 1 --keep-going --configfile config/dip_key_points.yaml
config: config/dip_key_points.yaml
source: results/ours/dip_conditions/key_sphere.csv
cost: part of the key-point study's 2 h 9 min
measured:
  date: '2026-12-24'
  git_revision: 50a2bba
  machine: 2 vCPUs, AMD EPYC
origin: copied
formats:
  D: '{:+.3f}'
  ci_low: '{:+.3f}'
  ci_high: '{:+.3f}'
  n_seeds: '{:.0f}'
columns:
- kind
- label
- D
- ci_low
- ci_high
- n_seeds
- verdict
- agree
