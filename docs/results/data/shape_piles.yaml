title: 'Angle of repose and the dip index D against grain shape: round grains and rigid clumps (dimers,
  trimers, pentagons), multi-sized, mu_r = 0, our engine at the studies'' setting; each shape''s D against
  the round grains'' of its construction'
command: ./run snakemake --cores 2 --keep-going --configfile config/clump_piles.yaml
config: config/clump_piles.yaml
source: results/ours/shape_study/shapes.csv
cost: '120 piles (one clogged, its record rerun: 48 s more), 7026 s of CPU, 62 min of wall on both cores;
  the tables and figures 93 s'
measured:
  date: '2026-12-24'
  git_revision: 9f9636b
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- construction
- shape
- seeds
- angle of repose [deg]
- angle - round [deg]
- height [mm]
- D [95 % CI]
- verdict
- D - D(round) [95 % CI]
- against round
- single runs with a paper-like dip
- seeds failed of tried
