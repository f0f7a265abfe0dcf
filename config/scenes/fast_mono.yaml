# Fast preset: paper_mono.yaml with the knobs of the speed-against-error
# setting 'onset_dt0.4_sweeps3' (validation/speed_error/study.yaml):
#   dt_fraction = 0.4, stiffness_scale = 1.0, damping = printed_ratio, dashpot = implicit_onset, dashpot_sweeps = 3
# Measured on smoke_mono.yaml (python -m validation.speed_error study --out results/speed_error),
#   20 seeds against a reference of 19 seeds (dt 5.325e-07 s, 4.66 s per pile on ours):
#   45.7x fewer particle-steps per settled pile (wall time 0.355 s, 13.1x, on a
#   shared machine); deepest overlap 0.024 % of d
#   mean base profile (RMS / peak): error 13 % (noise floor 30 %, below noise)
#   dip index D (absolute): error 1.4 % (noise floor 15 %, below noise)
#   apex force (apex bin): error 9.2 % (noise floor 55 %, below noise)
#   apex force (5 bins): error 7.7 % (noise floor 12 %, below noise)
#   dip ratio (smoothed): error 9.1 % (noise floor 12 %, below noise)
#   pile height: error 1.9 % (noise floor 5.6 %, below noise)
#   angle of repose: error 1.1 % (noise floor 12 %, below noise)
#   weight balance: error 0.061 % (noise floor 0.35 %, below noise)
#   lost particles (fraction, absolute): error 0.32 % (noise floor 0.35 %, below noise)
#   clog rate (fraction of runs, absolute): error 5 % (noise floor 9.6 %, below noise)
# The paper pile (validation/speed_error/paper_mono.yaml, results/speed_error_paper; 20 seeds each) at this setting: every error below noise, the clog rate too (6 of 20 clogged, the reference 5 of 20); the cheapest setting that is on both piles (README, The onset scheme).
# The studies do not run it: on the dip piles (multi-sized, rolling resistance mu_r = 0.3, docs/results/speed_error.md "One setting for the dip piles") it builds the funnel pile taller and steeper and moves the rain pile's dip index beyond their noise floors; every study runs the plain implicit dashpot at 0.1 of its bound.
name: fast_mono
description: paper mono-sized pile, 1.4 mm, damping as printed, rising funnel -- fast preset (onset_dt0.4_sweeps3)
gravity_m_s2: 9.8
particles:
  count: 1054
  diameter: {distribution: mono, value_m: 0.0014}
  density_kg_m3: 2500.0
  inertia: disc
contact:
  particle_particle: {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 0.995889, ct_kg_s: 0.0, friction: 1.0}
  particle_wall: {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 4.9745, ct_kg_s: 0.0, friction: 1.0}
  clip_attractive_normal: false
geometry: {funnel_outlet_width_m: 0.01, funnel_wall_angle_deg: 30.0, funnel_height_m: 0.075, outlet_gap_m: 0.02,
  base_length_m: 0.3, slab_thickness_m: 0.00165}
construction: {method: funnel, settle_time_s: 0.05, funnel_rise_speed_m_s: 0.01, rain_width_m: 0.12, rain_height_m: 0.04,
  rain_spacing_diameters: 1.5}
end: {kinetic_energy_per_particle_J: 1.0e-11, min_time_s: 0.5, max_time_s: 8.0, check_interval_s: 0.01,
  rest_checks: 3}
numerics: {dt_s: 2.28086e-05, output_interval_s: 0.02, snapshots: true, dashpot: implicit_onset, dashpot_sweeps: 3}
seed: 1
