title: 'The count''s permutation test on synthetic studies of known answer (four piles of nine quantities
  correlated at 0.6, twenty runs per setting, 200 studies per case, 200 draws each): its rejection rate
  at 5 % (false positives where nothing shifts, else power), beside the naive rule of a count above twice
  its chance value'
command: python -m validation.speed_error.count_null --calibrate --out results/speed_error_dip/count_null_calibration.csv
source: results/speed_error_dip/count_null_calibration.csv
cost: 6.8 min of wall (4 cases of 200 studies, 200 draws each), one core beside two piles
measured:
  date: '2026-12-24'
  git_revision: 33bd893
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- case
- rate
- naive_rate
formats:
  rate: '{:.3f}'
  naive_rate: '{:.3f}'
