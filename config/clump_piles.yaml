# Grain shape without rolling resistance: the multi-sized piles (1.35-1.65 mm) of round grains
# and of rigid clumps (scene particles.shape presets dimer, trimer, pentagon; docs/clumps.md),
# mu_r = 0: the rising funnel (20 mm outlet) of every shape and the rain control of round grains
# and of pentagons (the most angular shape), about a thousand grains: the angle of repose and the
# dip index against shape, to set beside the rolling-resistance points of config/dip_map.yaml
# and the experiments (round grains: no dip; angular grains: a dip).  docs/results/shape.md.
#
#   ./run snakemake --cores 2 --keep-going --configfile config/clump_piles.yaml
# -> results/ours/shape_study/shapes.{csv,md,png,pdf} (angle and D per shape, each shape against
# the round grains), contrasts.csv (funnel minus rain per shape), and the profile panels
# results/figures/ours/shape_{funnel,rain}_profiles.png.
#
# Seeds, fixed before any pile ran and run in that order: 1-20 for every variant (the dimers'
# and trimers' 11-20 last).  One pile failed: trimer seed 13 clogged (failed_seeds below).
#
# Five thousand pentagons (not here): the variant
#   {scene: config/scenes/paper_multi.yaml, set: {geometry.funnel_height_m: 0.2,
#    particles.count: 5000, geometry.base_length_m: 0.6, particles.shape: {kind: clump, preset: pentagon}}}
# builds (the 0.2 m plates hold the 5000), but once its pile stands under the outlet (the funnel
# rises at 10 mm/s) grains leave at about 220 per second: seeds 1 and 2 had let out about 800
# after 1.1 s of simulated time and 6 min of CPU each, so a pile needs about 20 s of simulated
# time, about two hours of CPU.  Stopped there, not run.
#
# Numerics: the studies' fast setting (config/dip_map.yaml's): the implicit dashpot, dt 0.1 of
# each variant's own stability bound (scene.derived: a clump's bound uses its contact masses, the
# pentagon's is the smallest); sphere inertia for every shape (a clump's inertia is its union's;
# round grains alike).
# The funnel plates are 0.11 m high for every shape (the dimer and trimer lattices, spaced by
# their circumscribed diameters, hold fewer grains than 1055 in the paper's 0.075 m funnel).
# The rain bases are config/dip_map.yaml's multi-sized mu_r = 0 ones (not fitted to each
# shape's footprint: grains rolling off are lost).
# Cost (2 shared vCPUs, CPU seconds per pile, median): round grains 14 (rain 19), dimers 49,
# trimers 62, pentagons 107 (rain 73); config/README.md has the whole study's.
engine: ours
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
bin_width_m: 5.0e-3
engine_numerics:
  ours: {dashpot: implicit, dt_bound_fraction: 0.1}
set_all: {particles.inertia: sphere, geometry.funnel_outlet_width_m: 0.020}

variants:
  shape_funnel_disc: {scene: config/scenes/paper_multi.yaml, set: {geometry.funnel_height_m: 0.11}}
  shape_funnel_dimer: {scene: config/scenes/paper_multi.yaml, set: {geometry.funnel_height_m: 0.11, particles.shape: {kind: clump, preset: dimer}}}
  # seed 13 clogged (536 trimers arched in the funnel): recorded, counted in the clog rate, not replaced
  shape_funnel_trimer: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 14, 15, 16, 17, 18, 19, 20], failed_seeds: [13], scene: config/scenes/paper_multi.yaml, set: {geometry.funnel_height_m: 0.11, particles.shape: {kind: clump, preset: trimer}}}
  shape_funnel_pentagon: {scene: config/scenes/paper_multi.yaml, set: {geometry.funnel_height_m: 0.11, particles.shape: {kind: clump, preset: pentagon}}}
  shape_rain_disc: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200}}
  shape_rain_pentagon: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, geometry.base_length_m: 0.156, construction.rain_width_m: 0.19, particles.count: 2200, particles.shape: {kind: clump, preset: pentagon}}}

figures:
  shape_funnel_profiles: {kind: profile_panels, groups: [shape_funnel_disc, shape_funnel_dimer, shape_funnel_trimer, shape_funnel_pentagon],
    labels: ["round grains", "dimers", "trimers", "pentagons"],
    caption: "Base normal-force profiles of rising-funnel piles of round grains and of rigid clumps (dimer, trimer, pentagon), multi-sized, no rolling resistance, mean over seeds; our engine, implicit dashpot."}
  shape_rain_profiles: {kind: profile_panels, groups: [shape_rain_disc, shape_rain_pentagon],
    labels: ["round grains", "pentagons"],
    caption: "Base normal-force profiles of rain-control piles of round grains and of pentagon-like rigid clumps, multi-sized, no rolling resistance, mean over seeds; our engine, implicit dashpot."}

# the angle of repose and D against shape (postprocess.shape_study): a construction's first
# shape is its reference (round grains); each other shape's D is set against it
shape_study:
  ensembles:
    - [rising funnel, round grains, shape_funnel_disc]
    - [rising funnel, dimers, shape_funnel_dimer]
    - [rising funnel, trimers, shape_funnel_trimer]
    - [rising funnel, pentagons, shape_funnel_pentagon]
    - [rain control, round grains, shape_rain_disc]
    - [rain control, pentagons, shape_rain_pentagon]
