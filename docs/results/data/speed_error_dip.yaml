title: 'One setting for the dip piles: each candidate against the explicit reference (dt 0.9e-6 s) on
  the dip map''s four multi-sized points at about a thousand grains (20 seeds per setting each), the particle-steps
  it saves, the quantities above their noise floors (error % (noise %)), and the family-wise verdict (Holm
  over every quantity of every pile)'
command: 'for P in funnel_multi_mur0 rain_multi_mur0 funnel_multi_mur0p3 rain_multi_mur0p3: python -m
  validation.speed_error study --study validation/speed_error/dip/$P.yaml --engines ours --runs runs/speed_error_dip/$P
  --out results/speed_error_dip/$P --jobs 2; then python -m validation.speed_error.verdict --table "funnel,
  multi, mu_r 0=results/speed_error_dip/funnel_multi_mur0/speed_error.csv" --table "rain, multi, mu_r
  0=results/speed_error_dip/rain_multi_mur0/speed_error.csv" --table "funnel, multi, mu_r 0.3=results/speed_error_dip/funnel_multi_mur0p3/speed_error.csv"
  --table "rain, multi, mu_r 0.3=results/speed_error_dip/rain_multi_mur0p3/speed_error.csv" --out results/speed_error_dip/verdict.csv'
source: results/speed_error_dip/verdict.csv
cost: '240 piles. mu_r = 0: the reference 40 s (funnel) and 56 s (rain) of wall each on average, the onset
  scheme 10-11 s, the implicit 0.1 setting 18-20 s; mu_r = 0.3 (CPU per pile, median): the funnel reference
  89 s, the rain reference 41 s, the onset scheme 12 s and 5 s, the implicit 0.1 setting 23 s and 10 s;
  1.0 h of CPU for the mu_r = 0.3 points'' 120 piles'
measured:
  date: '2026-12-24'
  git_revision: 3351d60
  machine: 2 vCPUs, AMD EPYC
origin: copied
formats:
  fewer_particle_steps: '{:.1f}x'
  holm_p_min: '{:.3f}'
