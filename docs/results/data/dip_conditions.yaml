title: A map point against the same point with one condition changed (mu_r = 0.3, multi-sized)
command: ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml
  -- results/ours/dip_conditions.csv
config: config/dip_map.yaml, config/dip_answer.yaml
source: results/ours/dip_conditions.csv
cost: 57 settled piles, 1278 s of CPU, beside the map
measured:
  date: '2026-12-25'
  git_revision: cc727db
  machine: 2 vCPUs, AMD EPYC
origin: copied
