# One setting for the dip piles: the dip map's point map_rain_multi_mur0 (config/dip_map.yaml),
# multi-sized pile (1.35-1.65 mm), rain control (190 mm rain onto a 156 mm base, 2200 released), mu_r = 0, disc inertia as the map.
# Reference: the explicit dashpot at the map's reference dt 0.9e-6 s (0.6952 of the
# wall-dashpot bound 1.2946e-6 s).  Candidates: the onset scheme at 0.4 of its bound with 3
# sweeps (the fast presets' setting) and the plain implicit dashpot at 0.1 (the map's setting).
# Seeds declared before any run: the reference 1-20, each candidate 21-40 (disjoint, so the
# Welch CI of a difference is the noise floor); run in two phases of 10 (--first-seeds 10: seeds
# 1-10 and 21-30; then all 20).  docs/results/speed_error.md, "one setting for the dip piles".
#   .venv/bin/python -m validation.speed_error study --study validation/speed_error/dip/rain_multi_mur0.yaml \
#       --engines ours --runs runs/speed_error_dip/rain_multi_mur0 --out results/speed_error_dip/rain_multi_mur0 [--first-seeds 10]
scene: config/scenes/paper_multi.yaml
set: {construction.method: "rain", geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200}
reference: reference
bin_width_m: 5.0e-3
seeds:
  reference: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
  variant: [21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
  liggghts: []
settings:
  reference: {group: reference, knobs: {dt_fraction: 0.6952}}
  onset_dt0.4_sweeps3: {group: implicit_onset, knobs: {dashpot: implicit_onset, dt_fraction: 0.4, dashpot_sweeps: 3}}
  implicit_dt0.1: {group: implicit, knobs: {dashpot: implicit, dt_fraction: 0.1}}
