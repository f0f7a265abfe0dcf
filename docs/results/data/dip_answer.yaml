title: 'The dip answer at its power: D of the rising-funnel pile and of its rain control with Fieller''s
  95 % CI, funnel minus rain with its bootstrap 95 % CI, the seeds settled of tried and the clog rate
  (exact 95 % CI), multi-sized grains, our engine at the studies'' setting'
command: 'python -m rundir.archive unpack --tree archive; ./run snakemake --cores 2 --keep-going --configfile
  config/dip_map.yaml config/dip_answer.yaml -- results/tables/ours/xl_funnel_multi_mur0p3/dip.csv results/tables/ours/xl_rain_multi_mur0p3/dip.csv;
  then T=results/tables/ours; python -m postprocess.dip_answer --recorded docs/results/data/dip_answer.csv
  --point "10000|0.3|$T/xl_funnel_multi_mur0p3/dip_profile.csv|$T/xl_rain_multi_mur0p3/dip_profile.csv|$T/xl_funnel_multi_mur0p3/dip.csv|$T/xl_rain_multi_mur0p3/dip.csv"
  --out results/ours/dip_answer/verdicts.csv --out-md results/ours/dip_answer/verdicts.md --out-table
  results/ours/dip_answer/verdicts_table.csv --figure-stem results/ours/dip_answer/d_vs_n (the N = 10^4
  row computed from its 24 piles, run at ade07bf and kept in archive/; the rows N = 1000 and 5000 as recorded
  in this table, measured at cd497b1 by: for v in large_funnel_multi_mur0 large_rain_multi_mur0 large_funnel_multi_mur0p3
  large_rain_multi_mur0p3 map_funnel_multi_mur0 map_rain_multi_mur0 map_funnel_multi_mur0p3 map_rain_multi_mur0p3:
  ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml -- results/tables/ours/$v/dip.csv;
  then T=results/tables/ours; python -m postprocess.dip_answer --point "1000|0|$T/map_funnel_multi_mur0/dip_profile.csv|$T/map_rain_multi_mur0/dip_profile.csv|$T/map_funnel_multi_mur0/dip.csv|$T/map_rain_multi_mur0/dip.csv"
  --point "1000|0.3|$T/map_funnel_multi_mur0p3/dip_profile.csv|$T/map_rain_multi_mur0p3/dip_profile.csv|$T/map_funnel_multi_mur0p3/dip.csv|$T/map_rain_multi_mur0p3/dip.csv"
  --point "5000|0|$T/large_funnel_multi_mur0/dip_profile.csv|$T/large_rain_multi_mur0/dip_profile.csv|$T/large_funnel_multi_mur0/dip.csv|$T/large_rain_multi_mur0/dip.csv"
  --point "5000|0.3|$T/large_funnel_multi_mur0p3/dip_profile.csv|$T/large_rain_multi_mur0p3/dip_profile.csv|$T/large_funnel_multi_mur0p3/dip.csv|$T/large_rain_multi_mur0p3/dip.csv"
  --out results/ours/dip_answer/verdicts.csv --out-md results/ours/dip_answer/verdicts.md --out-table
  results/ours/dip_answer/verdicts_table.csv --figure-stem results/ours/dip_answer/d_vs_n; the whole answer
  from nothing is its rule, results/ours/dip_answer/verdicts.csv)'
config: config/dip_answer.yaml
source: results/ours/dip_answer/verdicts_table.csv
cost: 'N = 5000: mu_r = 0.3, 40 piles, 11392 s of CPU (median per pile: funnel 413 s, rain 152 s), 1 h
  47 min of wall on both cores; mu_r = 0, 40 piles, 11284 s of CPU (median per pile: funnel 263 s, rain
  304 s), about 2 h of wall; N = 10^4 at mu_r = 0.3, 24 piles without snapshots, 25235 s of CPU (median
  per pile: funnel 1625 s, rain 458 s), about 4 h of wall on both cores (the last 10 piles, 4 funnel and
  6 rain, 9184 s of CPU: 1 h 28 min)'
measured:
  date: '2026-12-25'
  git_revision: 3d65b60
  machine: 2 vCPUs, AMD EPYC
origin: copied
