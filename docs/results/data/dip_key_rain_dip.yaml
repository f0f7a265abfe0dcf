title: The dip index D of each engine's paired piles (rain control (145 mm rain onto a 111 mm base), mu_r
  = 0.3), their difference, and each engine's clog rate over every seed it tried (exact 95 % interval)
command: ./run snakemake --cores 1 --keep-going --configfile config/dip_key_points.yaml
config: config/dip_key_points.yaml
source: results/engines/key_rain_multi_mur0p3/dip_engines.csv
cost: 42 piles and 2 failure records (ours and LIGGGHTS), 2 h 9 min wall at one pile at a time beside
  other jobs, 5704 s user + 58 s sys
measured:
  date: '2026-12-24'
  git_revision: 50a2bba
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- kind
- label
- D
- ci_low
- ci_high
- n_seeds
- verdict
- n_seeds_tried
- n_failed
- clog_rate
- clog_rate_ci_low
- clog_rate_ci_high
- agree
formats:
  D: '{:+.3f}'
  ci_low: '{:+.3f}'
  ci_high: '{:+.3f}'
  clog_rate: '{:.2f}'
  clog_rate_ci_low: '{:.2f}'
  clog_rate_ci_high: '{:.2f}'
  n_seeds: '{:.0f}'
  n_seeds_tried: '{:.0f}'
  n_failed: '{:.0f}'
