title: 'One setting for the dip piles: each candidate against the explicit reference (dt 0.9e-6 s) on
  the dip map''s points, 10 seeds per setting (the first phase), the particle-steps it saves, the quantities
  above their noise floors (error % (noise %)), and the family-wise verdict (Holm over every quantity
  of every pile)'
command: python -m validation.speed_error study --study validation/speed_error/dip/funnel_multi_mur0p3.yaml
  --engines ours --runs runs/speed_error_dip/funnel_multi_mur0p3 --out results/speed_error_dip/funnel_multi_mur0p3_first10
  --first-seeds 10; python -m validation.speed_error.verdict --table "funnel, multi, mu_r 0.3=results/speed_error_dip/funnel_multi_mur0p3_first10/speed_error.csv"
  --out results/speed_error_dip/verdict.csv
source: results/speed_error_dip/verdict.csv
cost: 'funnel point: 30 piles, the reference 73-106 s of CPU each, the onset scheme 7-13 s, the implicit
  0.1 setting 17-22 s'
measured:
  date: '2026-12-24'
  git_revision: db098e0
  machine: 2 vCPUs, AMD EPYC
origin: copied
formats:
  fewer_particle_steps: '{:.1f}x'
  holm_p_min: '{:.3f}'
