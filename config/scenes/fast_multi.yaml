# Fast preset: paper_multi.yaml with the knobs of the speed-against-error
# setting 'joint_end1e-8_dt0.6' (validation/speed_error/study.yaml):
#   dt_fraction = 0.6, stiffness_scale = 1.0, damping = printed_ratio, ke_threshold_J = 1e-09
# Re-measured 2026-12-13 under the present end test (the heap = the contact cluster under the
#   outlet; debris rolling on the base no longer holds the reference runs open): the same setting
#   gives 2.62x fewer particle-steps than the reference (7.73 s per pile), every error below
#   noise (results/speed_error/speed_error.md); the numbers below are session 1's, under the
#   former end test.  The threshold here stays at 1e-9 J per heap particle: regenerating the
#   preset would carry the smoke factor (now 1e-8 / 1e-12) over as 1e-7 J, not measured on
#   1050-particle piles.
# Measured on smoke_mono.yaml (python -m validation.speed_error study --out results/speed_error),
#   5 seeds against a reference of 8 seeds (dt 5.325e-07 s, 33.4 s per pile on ours):
#   13.7x fewer particle-steps per settled pile (wall time 4.14 s, 8.06x, on a
#   shared machine); deepest overlap 0.039 % of d
#   mean base profile (RMS / peak): error 32 % (noise floor 70 %, below noise)
#   apex force (apex bin): error 30 % (noise floor 1.5e+02 %, below noise)
#   apex force (5 bins): error 10 % (noise floor 33 %, below noise)
#   dip ratio (smoothed): error 16 % (noise floor 39 %, below noise)
#   pile height: error 9.1 % (noise floor 19 %, below noise)
#   angle of repose: error 11 % (noise floor 29 %, below noise)
# Why these knobs and not softer springs: springs x0.1 / x0.01 (damping ratio kept) change the
#   smoke pile above noise (height +12 % / +30 %, angle +58 % / +53 %), and x0.01 gives overlaps
#   of 2.8 % of d there and 4.8 % of d in a 37 mm heap of 3000 (validation/hard_cases, tall pile);
#   a restitution-0.5 dashpot flattens the pile (angle -74 %).
# dt: 0.6 of the per-contact bound that scene.load checks is 0.86 of the collective bound of a
#   dense packing on the base (0.70 of the per-contact one: validation/hard_cases, dense packing);
#   at 0.9 the pile is destroyed (dip -81 %, height -30 %), with no error from either engine.
# End: 1e-8 J ends the smoke pile at 0.33 s, when it is built; the reference's other 2.5 s only
#   wait for spheres rolling off the 300 mm base.  Carried over as the same factor (x100) on
#   paper_multi's own threshold: NOT measured on 1050-particle piles (minutes each);
#   check a few seeds against paper_multi before relying on it.
name: fast_multi
description: paper multi-sized pile, uniform 1.35-1.65 mm, damping as printed, rising funnel -- fast preset
  (joint_end1e-8_dt0.6)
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
end: {kinetic_energy_per_particle_J: 1.0e-09, min_time_s: 0.5, max_time_s: 8.0, check_interval_s: 0.01, rest_checks: 3}
numerics: {dt_s: 7.76763e-07, output_interval_s: 0.02, snapshots: true}
seed: 1
