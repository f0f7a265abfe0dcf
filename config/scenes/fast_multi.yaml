# Fast preset: paper_multi.yaml with the knobs of the speed-against-error
# setting 'implicit_dt0.1' (validation/speed_error/study.yaml):
#   dt_fraction = 0.1, stiffness_scale = 1.0, damping = printed_ratio, dashpot = implicit
# Measured on smoke_mono.yaml (python -m validation.speed_error study --out results/speed_error),
#   20 seeds against a reference of 8 seeds (dt 5.325e-07 s, 15 s per pile on ours):
#   9.87x fewer particle-steps per settled pile (wall time 3.82 s, 3.91x, on a
#   shared machine); deepest overlap 0.023 % of d
#   mean base profile (RMS / peak): error 17 % (noise floor 35 %, below noise)
#   apex force (apex bin): error 66 % (noise floor 87 %, below noise)
#   apex force (5 bins): error 3.8 % (noise floor 19 %, below noise)
#   dip ratio (smoothed): error 6.7 % (noise floor 16 %, below noise)
#   pile height: error 1.6 % (noise floor 6.7 %, below noise)
#   angle of repose: error 1.2 % (noise floor 16 %, below noise)
# Implicit normal dashpot (numerics.dashpot: implicit, engine/README.md): dt = 0.1 of its bound (the
#   pair tangential spring's 2/w), the largest fraction with every smoke-pile error below noise at 20 seeds;
#   from 0.2 on the heap is taller (+8 to +12 %) and steeper (+13 to +34 %), above noise. Real stability
#   limit 0.55 of the bound (validation/hard_cases, implicit_dashpot). Ours only: LIGGGHTS and YADE refuse it.
# Carried over to the paper's pile at the same fraction of its own bound (disc inertia: 5.70e-5 s):
#   NOT compared with an explicit paper-pile ensemble (one seed, seed 2 with sphere inertia, settled at
#   1.91 s with 8 lost in 20.1 s of CPU, README.md).
name: fast_multi
description: paper multi-sized pile, uniform 1.35-1.65 mm, damping as printed, rising funnel -- fast preset
  (implicit_dt0.1)
gravity_m_s2: 9.8
particles:
  count: 1055
  diameter: {distribution: uniform, min_m: 0.00135, max_m: 0.00165}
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
numerics: {dt_s: 5.39942e-06, output_interval_s: 0.02, snapshots: true, dashpot: implicit}
seed: 1
