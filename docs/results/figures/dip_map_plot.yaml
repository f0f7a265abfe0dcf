title: 'The dip index D against rolling resistance mu_r: funnel and rain, mono and multi-sized, about
  a thousand grains, 20 seeds per point, 95 % CI'
command: ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml
  -- results/figures/ours/dip_map.png
config: config/dip_map.yaml, config/dip_answer.yaml
source: results/figures/ours/dip_map.png
measured:
  date: '2026-12-25'
  git_revision: cc727db
  machine: 2 vCPUs, AMD EPYC
origin: copied
