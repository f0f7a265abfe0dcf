# Where the stress dip comes from: the dip index D (postprocess.dip) with its 95 % CI against
# rolling resistance mu_r, for the two constructions (rising funnel, rain control) and the two
# size distributions (mono 1.4 mm, multi 1.35-1.65 mm), about 1000 particles in each pile.
#
#   ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml
#   (the part that ran: config/dip_map_quick.yaml, laid over this one)
#
# -> results/figures/ours/dip_map.{png,pdf,csv} (D against mu_r), dip_map_verdicts.md (dip /
# no dip / not resolved / not run), dip_extremes.png (mean profiles at the extremes, with bands),
# and per variant results/tables/ours/<variant>/dip.csv (D, CI, single-run fraction) and
# dip_profile.csv (the tidy table: seed, x_over_L, force_N); results/ours/dip_power/ (the
# index's calibration on the mu_r = 0 scatter).
#
# Numerics: our engine at the fast setting (engine_numerics: implicit dashpot, dt 0.1 of each
# variant's own bound, docs/results/speed_error.md); each variant's numerics.dt_s is the explicit
# reference setting (0.69 of the wall-dashpot bound), which LIGGGHTS uses
# (--config engine=liggghts, config/dip_key_points.yaml).
#
# The funnel's outlet is 20 mm at every mu_r (the paper's 10 mm clogs at mu_r = 0.1 (2 of 6
# seeds) and 0.3 (6 of 6) at the explicit setting; config/rolling.yaml's 20 mm does not); the
# paper's 10 mm geometry at mu_r = 0 is config/config.yaml's multi_h29 / mono_h27.
#
# The rain control: a finite base about as wide as the funnel pile's footprint, a rain
# wider than that base (by 34-35 mm), 2200 (multi) / 2100 (mono) released, and whatever rolls off
# the base ends lost.  The footprint narrows as mu_r steepens the pile: the multi funnel pile
# (20 mm outlet, fast setting, seed 1) is 160 / 136 / 114 mm wide at mu_r = 0 / 0.1 / 0.3
# (python -m postprocess.metrics RUN --out T, footprint_width_m), so the multi rain bases are
# 4 mm less: 0.156 / 0.133 / 0.111 m, and 0.145 / 0.121 m at mu_r = 0.05 / 0.2 (interpolated,
# not measured); the mono bases are the multi ones x 0.93 (mono_h27's footprint against
# multi_h29's at mu_r = 0; not measured at mu_r > 0).
engine: ours
# at least 20 seeds per point (the power table of docs/results/stress_dip.md gives the seeds needed)
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
bin_width_m: 5.0e-3
engine_numerics:
  ours: {dashpot: implicit, dt_bound_fraction: 0.1}

# mu_r of each variant; a variant not listed here is mu_r = 0
dip_map:
  mu_r: [0.0, 0.05, 0.1, 0.2, 0.3]
  series:
    "funnel, mono": [map_funnel_mono_mur0, map_funnel_mono_mur0p05, map_funnel_mono_mur0p1, map_funnel_mono_mur0p2, map_funnel_mono_mur0p3]
    "funnel, multi": [map_funnel_multi_mur0, map_funnel_multi_mur0p05, map_funnel_multi_mur0p1, map_funnel_multi_mur0p2, map_funnel_multi_mur0p3]
    "rain, mono": [map_rain_mono_mur0, map_rain_mono_mur0p05, map_rain_mono_mur0p1, map_rain_mono_mur0p2, map_rain_mono_mur0p3]
    "rain, multi": [map_rain_multi_mur0, map_rain_multi_mur0p05, map_rain_multi_mur0p1, map_rain_multi_mur0p2, map_rain_multi_mur0p3]
  # Vanel's test at each mu_r: a dip for the funnel, none for the rain, so D(funnel) - D(rain) > 0
  contrasts:
    "funnel - rain, multi": ["funnel, multi", "rain, multi"]
    "funnel - rain, mono": ["funnel, mono", "rain, mono"]

variants:
  map_funnel_mono_mur0: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, geometry.funnel_outlet_width_m: 0.020}}
  map_funnel_mono_mur0p05: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  map_funnel_mono_mur0p1: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  map_funnel_mono_mur0p2: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  # seed 16 clogged (1.2 s, 964 grains held in the funnel, 2026-12-20): seed 21 replaces it
  map_funnel_mono_mur0p3: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 17, 18, 19, 20, 21], failed_seeds: [16], scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  map_funnel_multi_mur0: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020}}
  # seed 12 clogged (1.42 s, 4 grains held in the funnel, 2026-12-20): seed 21 replaces it
  map_funnel_multi_mur0p05: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13, 14, 15, 16, 17, 18, 19, 20, 21], failed_seeds: [12], scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  map_funnel_multi_mur0p1: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  map_funnel_multi_mur0p2: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  map_funnel_multi_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  map_rain_mono_mur0: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.179, particles.count: 2100}}
  map_rain_mono_mur0p05: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, construction.method: rain, geometry.base_length_m: 0.135, construction.rain_width_m: 0.169, particles.count: 2100, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  map_rain_mono_mur0p1: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, construction.method: rain, geometry.base_length_m: 0.124, construction.rain_width_m: 0.158, particles.count: 2100, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  map_rain_mono_mur0p2: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, construction.method: rain, geometry.base_length_m: 0.113, construction.rain_width_m: 0.147, particles.count: 2100, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  map_rain_mono_mur0p3: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, construction.method: rain, geometry.base_length_m: 0.103, construction.rain_width_m: 0.137, particles.count: 2100, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  map_rain_multi_mur0: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200}}
  map_rain_multi_mur0p05: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.179, particles.count: 2200, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  map_rain_multi_mur0p1: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.133, construction.rain_width_m: 0.167, particles.count: 2200, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  map_rain_multi_mur0p2: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.121, construction.rain_width_m: 0.155, particles.count: 2200, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  map_rain_multi_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.111, construction.rain_width_m: 0.145, particles.count: 2200, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}

  # beside the map (dip_conditions): the funnel point with the largest D, with one condition
  # changed.  Base friction (no condition: it holds no pile, below): the scene has one wall law,
  # so particle_wall.friction 0 makes the base and the funnel's walls frictionless.
  # grain friction 0.5: seeds 6 and 14 clogged; 17 settled seeds ran (3 short of the map's 20)
  cond_funnel_multi_mur0p3_mu0p5: {seeds: [1, 2, 3, 4, 5, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 18, 19], failed_seeds: [6, 14], scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3, contact.particle_particle.friction: 0.5}}
  # sphere inertia (the key points' LIGGGHTS-compatible grains, config/dip_key_points.yaml): 20
  # seeds (13-32) that no earlier run has used, chosen after ours' seeds 1-12 at sphere inertia
  # had given the funnel a dip and the rain none, to test that on piles not yet looked at.  Funnel
  # seeds 26 and 31 clogged (1.45 s, 539 grains held; 2.27 s, 7 held): 33 and 34 replace them
  cond_funnel_multi_mur0p3_sphere: {seeds: [13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 27, 28, 29, 30, 32, 33, 34], failed_seeds: [26, 31], scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3, particles.inertia: sphere}}
  cond_rain_multi_mur0p3_sphere: {seeds: [13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32], scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, geometry.base_length_m: 0.111, construction.rain_width_m: 0.145, particles.count: 2200, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3, particles.inertia: sphere}}
  # wall friction 0: at the default 8 s, 13 of 17 seeds tried "did not settle" (2026-12-20: on a
  # frictionless base the pile keeps spreading; only seeds 4, 11, 17, 18 came to rest), so this
  # point has end.max_time_s 30 s.  At 30 s, of seeds 1-20 (2026-12-24) 8 lost every grain off
  # the base's ends (1, 5, 8, 9, 10, 14, 19, 20) and 4 did not settle (3, 6, 7, 15): those 12 are
  # failed_seeds, recorded and counted, not replaced.  The 8 that settled kept a few grains each
  # (results/tables/ours/cond_funnel_multi_mur0p3_wallmu0/dip.csv): a frictionless base holds no
  # pile, so this point is no condition of the map (no D to compare), only its record
  cond_funnel_multi_mur0p3_wallmu0: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20], failed_seeds: [1, 3, 5, 6, 7, 8, 9, 10, 14, 15, 19, 20], scene: config/scenes/paper_multi.yaml, set: {end.max_time_s: 30.0, numerics.dt_s: 0.9e-6, geometry.funnel_outlet_width_m: 0.020, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3, contact.particle_wall.friction: 0.0}}
  # larger piles: N = 5000, the map's multi grains at mu_r = 0 and 0.3.  The
  # funnel: its height doubled to 0.15 m (0.075 m holds at most 1715 of these grains:
  # scene.load), the base 0.6 m (the footprint grows as sqrt(N): ~360 mm at mu_r 0), the outlet
  # 30 mm (with the map's 20 mm, seed 1 at mu_r 0.3 clogged at 4.8 s with 2708 grains in the
  # funnel, 2026-12-20), end.max_time_s 16 s (20 mm passed ~570 grains/s: 5000 need ~9 s).
  # The rain: 11000 released (the map's 2200 x 5), 34 mm wider than its base; the base 4 mm less
  # than the funnel pile's footprint as in the map: 0.275 m at mu_r 0.3 (measured: the 30 mm
  # funnel pile of seed 1 is 279 mm wide, 78.3 mm high, 28.2 deg, 6.68 s to rest, 413 s of CPU),
  # 0.35 m at mu_r 0 (the map's 156 mm scaled by sqrt(5); not measured).
  large_funnel_multi_mur0: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, particles.count: 5000, geometry.funnel_outlet_width_m: 0.030, geometry.funnel_height_m: 0.15, geometry.base_length_m: 0.6, end.max_time_s: 16.0}}
  large_funnel_multi_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, particles.count: 5000, geometry.funnel_outlet_width_m: 0.030, geometry.funnel_height_m: 0.15, geometry.base_length_m: 0.6, end.max_time_s: 16.0, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  large_rain_multi_mur0: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, particles.count: 11000, geometry.base_length_m: 0.35, construction.rain_width_m: 0.384}}
  large_rain_multi_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, construction.method: rain, particles.count: 11000, geometry.base_length_m: 0.275, construction.rain_width_m: 0.309, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}

# D of a map point against the same point with one condition changed
dip_conditions:
  sphere_funnel_rain:
    title: "sphere inertia, multi, mu_r = 0.3, fresh seeds 13-32: rain control against the rising funnel"
    variants: [cond_rain_multi_mur0p3_sphere, cond_funnel_multi_mur0p3_sphere]
    labels: ["rain, sphere inertia", "funnel, sphere inertia"]
  inertia_funnel:
    title: "rotational inertia: funnel, multi, mu_r = 0.3, disc (the map) against sphere"
    variants: [map_funnel_multi_mur0p3, cond_funnel_multi_mur0p3_sphere]
    labels: ["funnel, disc inertia (the map)", "funnel, sphere inertia"]
  inertia_rain:
    title: "rotational inertia: rain, multi, mu_r = 0.3, disc (the map) against sphere"
    variants: [map_rain_multi_mur0p3, cond_rain_multi_mur0p3_sphere]
    labels: ["rain, disc inertia (the map)", "rain, sphere inertia"]
  grain_friction:
    title: "grain friction: funnel, multi, mu_r = 0.3, particle-particle mu 1.0 (the map) against 0.5"
    variants: [map_funnel_multi_mur0p3, cond_funnel_multi_mur0p3_mu0p5]
    labels: ["funnel, grain friction 1.0 (the map)", "funnel, grain friction 0.5"]

figures:
  dip_map: {kind: dip_map,
    caption: "Where the stress dip comes from: the dip index D = 1 - (mean base force within 0.1 L of the apex) / (mean within 0.2-0.4 L), L the pile's half base width, over the seeds of each point with its 95 % confidence interval (Fieller), against the rolling-resistance coefficient mu_r, for the rising funnel (20 mm outlet) and the rain control, mono- and multi-sized; our engine at the fast setting. D > 0 is a dip; the rain control has none by construction (Vanel et al. 1999)."}
  dip_extremes: {kind: dip_profiles,
    caption: "Mean base normal-force profiles (force per 0.05 L bin against x / L, apex-aligned, both flanks) at the extremes of the dip map: the funnel and rain piles at the smallest and largest mu_r that ran, with 95 % confidence bands of the mean over seeds; the shaded windows are those of the dip index."}
  dip_chains: {kind: dip_chains, map_series: "funnel, multi",
    caption: "Force chains of the final piles at the two extremes of the rising-funnel, multi-sized series (smallest and largest mu_r that ran): one pile each, the seed whose own dip index is closest to its point's D (chosen by that rule, not by eye); line width proportional to the contact normal force, one force and length scale."}
