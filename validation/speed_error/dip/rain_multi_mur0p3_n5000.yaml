# One setting for the dip piles at five thousand grains: the dip answer's point large_rain_multi_mur0p3
# (config/dip_map.yaml), multi-sized pile (1.35-1.65 mm), rain control (309 mm rain onto a 275 mm base, 11000 released), rolling resistance mu_r = 0.3, disc inertia as the map.
# Reference: the explicit dashpot at the map's reference dt 0.9e-6 s (0.6952 of the
# wall-dashpot bound 1.2946e-6 s).  Candidate: the plain implicit dashpot at 0.1 (every study's
# setting; the onset scheme is out on the thousand-grain piles, docs/results/speed_error.md).
# Seeds declared before any run: the reference 1-10, the candidate 21-30 (disjoint, so the Welch
# CI of a difference is the noise floor).  Cost, estimated from the answer's piles at the
# candidate setting and the reference's six times as many particle-steps: a funnel reference
# pile about 40 min of CPU, a rain reference pile about 15-30 min.
#   .venv/bin/python -m validation.speed_error study --study validation/speed_error/dip/rain_multi_mur0p3_n5000.yaml \
#       --engines ours --runs runs/speed_error_dip/rain_multi_mur0p3_n5000 --out results/speed_error_dip/rain_multi_mur0p3_n5000
scene: config/scenes/paper_multi.yaml
set: {construction.method: rain, particles.count: 11000, geometry.base_length_m: 0.275, construction.rain_width_m: 0.309, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}
reference: reference
bin_width_m: 5.0e-3
seeds:
  reference: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  variant: [21, 22, 23, 24, 25, 26, 27, 28, 29, 30]
  liggghts: []
settings:
  reference: {group: reference, knobs: {dt_fraction: 0.6952}}
  implicit_dt0.1: {group: implicit, knobs: {dashpot: implicit, dt_fraction: 0.1}}
