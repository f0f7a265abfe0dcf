title: 'The dip answer at its power: D of the rising-funnel pile and of its rain control with Fieller''s
  95 % CI, funnel minus rain with its bootstrap 95 % CI, the seeds settled of tried and the clog rate
  (exact 95 % CI), multi-sized grains, our engine at the studies'' setting'
command: 'for v in large_funnel_multi_mur0 large_rain_multi_mur0 large_funnel_multi_mur0p3 large_rain_multi_mur0p3
  map_funnel_multi_mur0 map_rain_multi_mur0 map_funnel_multi_mur0p3 map_rain_multi_mur0p3: ./run snakemake
  --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml -- results/tables/ours/$v/dip.csv;
  then T=results/tables/ours; python -m postprocess.dip_answer --point "1000|0|$T/map_funnel_multi_mur0/dip_profile.csv|$T/map_rain_multi_mur0/dip_profile.csv|$T/map_funnel_multi_mur0/dip.csv|$T/map_rain_multi_mur0/dip.csv"
  --point "1000|0.3|$T/map_funnel_multi_mur0p3/dip_profile.csv|$T/map_rain_multi_mur0p3/dip_profile.csv|$T/map_funnel_multi_mur0p3/dip.csv|$T/map_rain_multi_mur0p3/dip.csv"
  --point "5000|0|$T/large_funnel_multi_mur0/dip_profile.csv|$T/large_rain_multi_mur0/dip_profile.csv|$T/large_funnel_multi_mur0/dip.csv|$T/large_rain_multi_mur0/dip.csv"
  --point "5000|0.3|$T/large_funnel_multi_mur0p3/dip_profile.csv|$T/large_rain_multi_mur0p3/dip_profile.csv|$T/large_funnel_multi_mur0p3/dip.csv|$T/large_rain_multi_mur0p3/dip.csv"
  --out results/ours/dip_answer/verdicts.csv --out-md results/ours/dip_answer/verdicts.md --out-table
  results/ours/dip_answer/verdicts_table.csv --figure-stem results/ours/dip_answer/d_vs_n (the points
  of config/dip_answer.yaml rerun so far; the whole answer is its rule, results/ours/dip_answer/verdicts.csv)'
config: config/dip_answer.yaml
source: results/ours/dip_answer/verdicts_table.csv
cost: 'N = 5000: mu_r = 0.3, 40 piles, 11392 s of CPU (median per pile: funnel 413 s, rain 152 s), 1 h
  47 min of wall on both cores; mu_r = 0, 40 piles, 11284 s of CPU (median per pile: funnel 263 s, rain
  304 s), about 2 h of wall'
measured:
  date: '2026-12-24'
  git_revision: cd497b1
  machine: 2 vCPUs, AMD EPYC
origin: copied
