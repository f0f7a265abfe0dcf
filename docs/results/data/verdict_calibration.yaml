title: 'The family-wise verdict calibrated on a null: synthetic ensembles of 10 against 10 values from
  one normal distribution (and shifted by one and two standard deviations), the rule''s rate of "above
  noise" per test, of at least one of 36 tests, of a rejection by Holm''s step-down over 36, and its power
  per test'
command: python -m validation.speed_error.verdict --calibrate --out results/speed_error_dip/calibration.csv
source: results/speed_error_dip/calibration.csv
cost: about 10 s of CPU
measured:
  date: '2026-12-24'
  git_revision: db098e0
  machine: 2 vCPUs, AMD EPYC
origin: copied
formats:
  rate: '{:.3f}'
  expected: '{:.3f}'
