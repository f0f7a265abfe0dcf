# A small mono-sized funnel pile with a contact law all three engines can run: YADE always clips
# the normal force and needs the wall dashpot within 2x the pair dashpot, so the paper's law
# (smoke_mono.yaml) is out of its reach.  Used by the engine tests and the three-engine checks.
# The paper's springs (Kn = 1471.47 N/m, Ks = 736.47 N/m, see paper_mono.yaml), but the dashpots
# are calibrated to a restitution of 0.5 for a 1.4 mm particle (pp: m_eff = m/2, pw: m_eff = m;
# scene.derived.damping_for_restitution_kg_s) instead of the printed overdamped values, which lets
# dt be t_c/50 instead of t_c/206.
name: crosscheck_mono
description: small mono-sized funnel pile that all three engines can run (150 particles, clipped, restitution 0.5)
gravity_m_s2: 9.8
particles:
  count: 150
  diameter: {distribution: mono, value_m: 1.4e-3}
  density_kg_m3: 2500.0
  inertia: sphere
contact:
  particle_particle: {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 0.0221517, ct_kg_s: 0.0, friction: 1.0}
  particle_wall:     {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 0.0313272, ct_kg_s: 0.0, friction: 1.0}
  clip_attractive_normal: true
geometry:
  funnel_outlet_width_m: 0.010
  funnel_wall_angle_deg: 30.0
  funnel_height_m: 0.025
  outlet_gap_m: 0.020
  base_length_m: 0.300
  slab_thickness_m: 1.4e-3
construction:
  method: funnel
  settle_time_s: 0.05
  funnel_rise_speed_m_s: 0.01
  rain_width_m: 0.05
  rain_height_m: 0.03
  rain_spacing_diameters: 1.5
# End: 1e-10 J, not 1e-12.  Spheres that leave the heap roll on the flat frictional base at constant
# speed (no rolling resistance in this contact law) until they fall off a base end; they hold the
# mean KE at ~1e-10..1e-8 J per particle for many seconds, so 1e-12 J is not reached in minutes
# (LIGGGHTS, seed 1: 1.07e-10 J at 3.8 s, the heap itself at 1.3e-12), hence also max_time_s 8 s.
# See decks/liggghts/README.md.
end:
  kinetic_energy_per_particle_J: 1.0e-10
  min_time_s: 0.3
  max_time_s: 8.0
  check_interval_s: 0.01
  # at rest at 3 checks in a row: a heap shedding an avalanche passes through moments of low energy
  rest_checks: 3
numerics:
  dt_s: 2.2e-6
  output_interval_s: 0.02
  snapshots: true
seed: 1
