# A tiny end-to-end study for the test suite (tests/test_workflow.py): two pile sizes x two seeds
# of the smoke scene on our engine, through every step: runs, ensembles, profile and
# apex-vs-height figures.
#   ./run snakemake --cores 2 --configfile config/tiny_study.yaml
engine: ours
seeds: [1, 2]
bin_width_m: 5.0e-3
variants:
  tiny_n40: {scene: config/scenes/smoke_mono.yaml, set: {particles.count: 40}}
  tiny_n80: {scene: config/scenes/smoke_mono.yaml, set: {particles.count: 80}}
figures:
  tiny_profiles: {kind: profile_panels, groups: [tiny_n40, tiny_n80],
                  labels: ["mono 1.4 mm, 40 particles", "mono 1.4 mm, 80 particles"],
                  caption: "Tiny study: base normal-force profiles of 40 and 80 particle piles, mean of 2 seeds."}
  tiny_apex_vs_height: {kind: apex_vs_height, series: {"mono 1.4 mm, 40 and 80 particles": [tiny_n40, tiny_n80]},
                        caption: "Tiny study: force under the apex against pile height, with fits."}
