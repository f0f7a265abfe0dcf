title: 'Stress dip against pile size: the dip index D of the rising-funnel pile and of its rain control
  (Fieller 95 % CI) and funnel minus rain (bootstrap 95 % CI), multi-sized grains, mu_r = 0 and 0.3'
command: the command of data/dip_answer.yaml (its --figure-stem)
config: config/dip_answer.yaml
source: results/ours/dip_answer/d_vs_n.png
measured:
  date: '2026-12-25'
  git_revision: 3d65b60
  machine: 2 vCPUs, AMD EPYC
origin: copied
