# A small mono-sized funnel pile for smoke tests and the LIGGGHTS smoke workflow.
# The paper's contact law exactly (paper_mono.yaml: springs, printed overdamped dashpots, no clip),
# sphere inertia (what LIGGGHTS gives), 150 particles, and dt = 1.0e-6 s: 0.69 of the wall-dashpot
# stability bound (1.44e-6 s) instead of the paper's 0.37, to keep the LIGGGHTS smoke run short.
# Why the printed damping and no clip: with a clipped or a moderate dashpot (restitution 0.1-0.5)
# the spheres, which have no rolling resistance, roll off the heap: 15-40 of 150 were lost and
# the heap stayed below 7 degrees (our engine, seed 1); the unclipped overdamped dashpot holds
# contacts together while they open, which is what lets this law build a heap.
name: smoke_mono
description: small mono-sized funnel pile (150 particles, the paper's contact law)
gravity_m_s2: 9.8
particles:
  count: 150
  diameter: {distribution: mono, value_m: 1.4e-3}
  density_kg_m3: 2500.0
  inertia: sphere
contact:
  particle_particle: {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 0.995889, ct_kg_s: 0.0, friction: 1.0}
  particle_wall:     {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 4.97450, ct_kg_s: 0.0, friction: 1.0}
  clip_attractive_normal: false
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
# End: 1e-12 J per heap particle.  The end test counts the heap only (the contact cluster under
# the outlet): spheres that leave it roll on the flat frictional base at constant speed (no
# rolling resistance in this contact law) and would hold a mean over all particles at
# ~1e-10..1e-8 J for many seconds (decks/liggghts/README.md).  A heap this small creeps: at
# 1e-10 / 1e-11 / 1e-12 J an 80-particle pile (seed 1) ended at 0.39 / 0.42 / 0.52 s with its
# base carrying 1.066 / 0.966 / 0.987 of its weight.
end:
  kinetic_energy_per_particle_J: 1.0e-12
  min_time_s: 0.3
  max_time_s: 8.0
  check_interval_s: 0.01
  # at rest at 3 checks in a row: a heap shedding an avalanche passes through moments of low energy
  rest_checks: 3
numerics:
  dt_s: 1.0e-6
  output_interval_s: 0.02
  snapshots: true
seed: 1
