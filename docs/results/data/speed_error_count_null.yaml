title: 'The count of quantities above their noise floors against its permutation null: for each candidate
  setting, per pile and over every pile, the count, the mean and 95th percentile of the count when the
  runs tried of the reference and the setting are dealt out again at the same sizes (400 draws), and the
  permutation p'
command: python -m validation.speed_error.count_null --settings implicit_dt0.1,onset_dt0.4_sweeps3 --pile
  "funnel, multi, mu_r 0=validation/speed_error/dip/funnel_multi_mur0.yaml=runs/speed_error_dip/funnel_multi_mur0"
  --pile "rain, multi, mu_r 0=validation/speed_error/dip/rain_multi_mur0.yaml=runs/speed_error_dip/rain_multi_mur0"
  --pile "funnel, multi, mu_r 0.3=validation/speed_error/dip/funnel_multi_mur0p3.yaml=runs/speed_error_dip/funnel_multi_mur0p3"
  --pile "rain, multi, mu_r 0.3=validation/speed_error/dip/rain_multi_mur0p3.yaml=runs/speed_error_dip/rain_multi_mur0p3"
  --draws 400 --out results/speed_error_dip/count_null.csv (the run directories of the four speed-error
  studies in validation/speed_error/dip/; their command is the speed_error_dip record's)
source: results/speed_error_dip/count_null.csv
cost: 7 min of wall for the two settings (400 draws over the four piles each), one core beside two piles
measured:
  date: '2026-12-24'
  git_revision: 33bd893
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- pile
- setting
- above_noise
- null_mean
- null_95th
- p_value
- verdict
formats:
  null_mean: '{:.2f}'
  null_95th: '{:.0f}'
  p_value: '{:.3f}'
