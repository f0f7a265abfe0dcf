title: 'The dip index D at every point of the map: about 1000 grains, 20 seeds per point, our engine at
  the studies'' setting'
command: ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml
  -- results/figures/ours/dip_map.png
config: config/dip_map.yaml, config/dip_answer.yaml
source: results/figures/ours/dip_map_verdicts.csv
cost: 400 piles, 7282 s of CPU (median 18.1 s per pile), two piles side by side beside other work
measured:
  date: '2026-12-25'
  git_revision: cc727db
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- series
- mu_r
- seeds
- D [95 % CI]
- verdict
- single runs with a paper-like dip
- height [mm]
- angle [deg]
- in pile
- seeds failed of tried
