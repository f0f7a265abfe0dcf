title: Funnel minus rain at every mu_r of the map (Fieller CI of each D, bootstrap CI of the difference)
command: ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml
  -- results/ours/dip_map_contrasts.csv
config: config/dip_map.yaml, config/dip_answer.yaml
source: results/ours/dip_map_contrasts_table.csv
measured:
  date: '2026-12-25'
  git_revision: cc727db
  machine: 2 vCPUs, AMD EPYC
origin: copied
