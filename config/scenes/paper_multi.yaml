# The paper's multi-sized pile (Alshanti et al. 2012, Section 3.1), Table 1 read in SI.
# Units chosen for Table 1's non-dimensional values: d0 = 1 mm, g = 9.8 m/s^2,
# rho0 = 2500 kg/m^3 (the paper's rho0 is garbled; every result scales with rho0, so it only
# sets units).  Hence  k = value * rho0 g d0^2 (= 0.0245 N/m),  c = value * rho0 g^0.5 d0^2.5
# (= 2.47487e-4 kg/s),  dt = value * sqrt(d0/g) (= 1.01015e-2 s).
#   Kn,pp = Kn,pw = 6.006e4 -> 1471.47 N/m;  Ks = 3.006e4 -> 736.47 N/m
#   Cn,pp = 4.024e3 -> 0.995889 kg/s;  Cn,pw = 2.01e4 -> 4.97450 kg/s  (damping as printed:
#   zeta ~ 9.7 pp and ~ 34 pw, strongly overdamped; see docs/paper.md)
#   dt = 5.2711e-5 -> 5.32462e-7 s
# Normal force not clipped: the paper's eq. (4) shows no clamp and the Cundall-Strack law (and
# LIGGGHTS' default) has none; the clipped law is a sensitivity variant (docs/paper.md).
# Sizes: Section 3's uniform 1.35-1.65 mm (Table 1's 0.71-0.79 read as radii: 1.42-1.58 mm).
# N = 1055 targets the paper's 29 mm height (N = 1.26 H^2, H in mm, docs/paper.md).
name: paper_multi
description: paper multi-sized pile, uniform 1.35-1.65 mm, damping as printed, rising funnel
gravity_m_s2: 9.8
particles:
  count: 1055
  diameter: {distribution: uniform, min_m: 1.35e-3, max_m: 1.65e-3}
  density_kg_m3: 2500.0
  inertia: disc
contact:
  particle_particle: {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 0.995889, ct_kg_s: 0.0, friction: 1.0}
  particle_wall:     {kn_N_m: 1471.47, kt_N_m: 736.47, cn_kg_s: 4.97450, ct_kg_s: 0.0, friction: 1.0}
  clip_attractive_normal: false
geometry:
  funnel_outlet_width_m: 0.010
  funnel_wall_angle_deg: 30.0
  funnel_height_m: 0.075
  outlet_gap_m: 0.020
  base_length_m: 0.300
  slab_thickness_m: 1.65e-3
construction:
  method: funnel
  settle_time_s: 0.05
  funnel_rise_speed_m_s: 0.01
  rain_width_m: 0.12
  rain_height_m: 0.04
  rain_spacing_diameters: 1.5
end:
  # spheres rolling on the flat base hold ~2.7e-12 J per particle for seconds (our engine,
  # paper_mono seed 1: plateau from 2.4 s to 7.2 s), so the heap is at rest well before 1e-12
  kinetic_energy_per_particle_J: 1.0e-11
  min_time_s: 0.5
  max_time_s: 8.0
  check_interval_s: 0.01
  # at rest at 3 checks in a row: a heap shedding an avalanche passes through moments of low energy
  rest_checks: 3
numerics:
  dt_s: 5.32462e-7
  output_interval_s: 0.02
  snapshots: true
seed: 1
