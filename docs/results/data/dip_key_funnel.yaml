title: 'Ours against LIGGGHTS on the map''s mu_r = 0.3 multi-sized pile, rising funnel (20 mm outlet),
  sphere inertia, the seeds settled on both engines: ensemble means and 95 % CI half widths, SI units'
command: ./run snakemake --cores 1 --keep-going --configfile config/dip_key_points.yaml
config: config/dip_key_points.yaml
source: results/figures/engines/key_funnel_multi_mur0p3.csv
cost: 42 piles and 2 failure records (ours and LIGGGHTS), 2 h 9 min wall at one pile at a time beside
  other jobs, 5704 s user + 58 s sys
measured:
  date: '2026-12-24'
  git_revision: 50a2bba
  machine: 2 vCPUs, AMD EPYC
origin: copied
columns:
- label
- n_runs
- height_m_mean
- height_m_ci95
- angle_of_repose_deg_mean
- angle_of_repose_deg_ci95
- apex_force_smoothed_N_mean
- apex_force_smoothed_N_ci95
- footprint_width_m_mean
- footprint_width_m_ci95
- weight_balance_mean
- weight_balance_ci95
- n_pile_mean
- n_pile_ci95
- n_lost_mean
- n_lost_ci95
formats:
  n_runs: '{:.4g}'
  height_m_mean: '{:.4g}'
  height_m_ci95: '{:.4g}'
  angle_of_repose_deg_mean: '{:.4g}'
  angle_of_repose_deg_ci95: '{:.4g}'
  apex_force_smoothed_N_mean: '{:.4g}'
  apex_force_smoothed_N_ci95: '{:.4g}'
  footprint_width_m_mean: '{:.4g}'
  footprint_width_m_ci95: '{:.4g}'
  weight_balance_mean: '{:.4g}'
  weight_balance_ci95: '{:.4g}'
  n_pile_mean: '{:.4g}'
  n_pile_ci95: '{:.4g}'
  n_lost_mean: '{:.4g}'
  n_lost_ci95: '{:.4g}'
transpose: label
