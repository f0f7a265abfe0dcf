# Where the stress dip comes from: the dip index D (postprocess.dip) with its 95 % CI against
# rolling resistance mu_r, for the two constructions (rising funnel, rain control) and the two
# size distributions (mono 1.4 mm, multi 1.35-1.65 mm), about 1000 particles in each pile.
#
#   ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml
#
# -> results/figures/ours/dip_map.{png,pdf,csv} (D against mu_r), dip_map_verdicts.md (dip /
# no dip / not resolved), dip_extremes.png (mean profiles at the extremes, with bands), and per
# variant results/tables/ours/<variant>/dip.csv (D, CI, single-run fraction) and
# dip_profile.csv (the tidy table: seed, x_over_L, force_N).
#
# mu_r > 0 uses the rolling-resistance fields contact.particle_particle.rolling_friction and
# contact.particle_wall.rolling_friction (branch rolling).  Where the scene schema lacks them, the
# workflow leaves those variants out of the map (workflow/rules/dip.smk: the verdict table names
# every point left out and why) and builds the rest.
# Measured (README): the funnel's 10 mm outlet clogs at mu_r = 0.1 (seeds 2 and 5 of 1-6) and
# 0.3 (6 of 6, 676-1010 grains left in the funnel); the rain piles at mu_r = 0.3 keep ~1440 grains and are
# flat-topped (2200 released do not fill the base up to their steeper angle).
#
# The mu_r = 0 variants share their names and settings with config/config.yaml (mono_h27,
# multi_h29, multi_h29_rain), so the run directories are the same piles.
#
# The rain control (issue 16): a finite base about as wide as the funnel pile's footprint, a
# rain wider than that base, and whatever rolls off the base ends lost.  Measured (multi, seed 1,
# base 0.18 m, rain 0.21 m, 2600 released): 1341 particles stay, height 28.6 mm, flanks
# 18.8 / 18.5 deg, i.e. the pile fills its base up to the angle of repose (a triangle of base
# 180 mm at 18.6 deg is 30.3 mm high).  Scaled to the funnel pile (multi_h29: ~1020 in the pile,
# footprint ~160 mm): base 0.156 m, rain 0.19 m (17 mm beyond each base end), 2200 released.
# Mono: base 0.145 m (mono_h27's footprint at 20 deg), rain 0.18 m, 2100 released.
engine: ours
# at least 20 seeds per point (issue 12; the power table of README gives the seeds needed)
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
bin_width_m: 5.0e-3

# mu_r of each variant; a variant not listed here is mu_r = 0
dip_map:
  mu_r: [0.0, 0.05, 0.1, 0.2, 0.3]
  series:
    "funnel, mono": [mono_h27, mono_h27_mur0p05, mono_h27_mur0p1, mono_h27_mur0p2, mono_h27_mur0p3]
    "funnel, multi": [multi_h29, multi_h29_mur0p05, multi_h29_mur0p1, multi_h29_mur0p2, multi_h29_mur0p3]
    "rain, mono": [mono_h27_rain, mono_h27_rain_mur0p05, mono_h27_rain_mur0p1, mono_h27_rain_mur0p2, mono_h27_rain_mur0p3]
    "rain, multi": [multi_h29_rain, multi_h29_rain_mur0p05, multi_h29_rain_mur0p1, multi_h29_rain_mur0p2, multi_h29_rain_mur0p3]

variants:
  mono_h27: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6}}
  mono_h27_mur0p05: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  mono_h27_mur0p1: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  mono_h27_mur0p2: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  mono_h27_mur0p3: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  multi_h29: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6}}
  multi_h29_mur0p05: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  multi_h29_mur0p1: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  multi_h29_mur0p2: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  multi_h29_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  mono_h27_rain: {scene: config/scenes/paper_mono.yaml, set: {construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.18, particles.count: 2100, numerics.dt_s: 1.0e-6}}
  mono_h27_rain_mur0p05: {scene: config/scenes/paper_mono.yaml, set: {construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.18, particles.count: 2100, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  mono_h27_rain_mur0p1: {scene: config/scenes/paper_mono.yaml, set: {construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.18, particles.count: 2100, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  mono_h27_rain_mur0p2: {scene: config/scenes/paper_mono.yaml, set: {construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.18, particles.count: 2100, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  mono_h27_rain_mur0p3: {scene: config/scenes/paper_mono.yaml, set: {construction.method: rain, geometry.base_length_m: 0.145, construction.rain_width_m: 0.18, particles.count: 2100, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  multi_h29_rain: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, numerics.dt_s: 0.9e-6}}
  multi_h29_rain_mur0p05: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  multi_h29_rain_mur0p1: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  multi_h29_rain_mur0p2: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  multi_h29_rain_mur0p3: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, numerics.dt_s: 0.9e-6, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}

figures:
  dip_map: {kind: dip_map,
    caption: "Where the stress dip comes from: the dip index D = 1 - (mean base force within 0.1 L of the apex) / (mean within 0.2-0.4 L), L the pile's half base width, over the seeds of each point with its 95 % confidence interval (Fieller), against the rolling-resistance coefficient mu_r, for the rising funnel and the rain control, mono- and multi-sized. D > 0 is a dip; the rain control has none by construction (Vanel et al. 1999)."}
  dip_extremes: {kind: dip_profiles,
    caption: "Mean base normal-force profiles (force per 0.05 L bin against x / L, apex-aligned, both flanks) at the extremes of the dip map: the funnel and rain piles at the smallest and largest mu_r that ran, with 95 % confidence bands of the mean over seeds; the shaded windows are those of the dip index."}
