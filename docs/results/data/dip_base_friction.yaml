title: 'The frictionless base (particle-wall friction 0, the funnel, multi, mu_r = 0.3): the seeds tried,
  how they failed, and what the settled ones kept'
command: ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml
  -- results/tables/ours/cond_funnel_multi_mur0p3_wallmu0/dip.csv
config: config/dip_map.yaml, config/dip_answer.yaml
source: results/tables/ours/cond_funnel_multi_mur0p3_wallmu0/dip.csv
cost: 20 piles, 407 s of CPU, and 12 failure records rerun (11 min of wall on one core)
measured:
  date: '2026-12-25'
  git_revision: cc727db
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- n_seeds_tried
- n_failed
- failed_reasons
- n_seeds
- n_pile_mean
- height_m_mean
- seeds
formats:
  n_pile_mean: '{:.1f}'
  height_m_mean: '{:.4f}'
