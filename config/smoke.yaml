# Smoke workflow: one small mono-sized pile on LIGGGHTS and its base normal-force profile.
#   ./run smoke     (snakemake --cores 2 --configfile config/smoke.yaml)
engine: liggghts
seeds: [1]
bin_width_m: 5.0e-3
variants:
  smoke: {scene: config/scenes/smoke_mono.yaml, set: {}}
figures:
  smoke_profile: {kind: profiles, groups: [smoke], labels: ["smoke pile, 150 x 1.4 mm"]}
