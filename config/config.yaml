# The main study: the paper's figures and the beyond-the-paper controls, on one engine.
# `./run all` (snakemake --cores 2) builds every target below.  Change `engine` to liggghts or
# yade to run the same study on another engine (same scenes, same seeds).
engine: ours
seeds: [1, 2, 3, 4, 5]
# profile bins, in metres: 5 mm (3.6 mono diameters); one-diameter bins hold 0 or 1 contact
# each on the flat base and the profile is then mostly lattice noise
bin_width_m: 5.0e-3

# Timestep of the study: 0.69 of the wall-dashpot stability bound (mono 1.0e-6 s of 1.44e-6 s,
# multi 0.9e-6 s of 1.29e-6 s) instead of the paper's 0.37, which halves the cost; the presets keep
# the paper's dt.  What this choice costs in accuracy is measured by the speed_error target.
# Variants: a scene preset plus dotted overrides (see `python -m scene.load --help`).
# Particle counts for the paper's heights from N = 1.45 H^2 (mono) and 1.26 H^2 (multi), H in mm
# (NOTES.md); the measured heights are in results/tables.
variants:
  # the 13 and 20 mm piles end at 1e-9 / 1e-10 J: at the presets' 1e-11 J three of their ten seeds
  # did not settle by 8 s, and one 13 mm seed not even at 1e-10 J (spheres rolling together in
  # pairs on the base count as heap and hold it); speed_error found ends up to 1e-8 J below noise
  # seeds left out, with the reason from logs/run/ours (the end test; see README, weak points):
  # mono_h13 seed 3 ended 'clogged' at 0.5 s (the pile at rest while the funnel still poured),
  # mono_h20 seed 2 and multi_h15 seed 5 'did not settle' by 8 s (rolling pairs held the heap energy)
  mono_h13: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5], set: {particles.count: 244, numerics.dt_s: 1.0e-6,
                                                         end.kinetic_energy_per_particle_J: 1.0e-9}}
  mono_h17: {scene: config/scenes/paper_mono.yaml, set: {particles.count: 418, numerics.dt_s: 1.0e-6}}
  mono_h20: {scene: config/scenes/paper_mono.yaml, seeds: [1, 3, 4, 5], set: {particles.count: 578, numerics.dt_s: 1.0e-6,
                                                         end.kinetic_energy_per_particle_J: 1.0e-10}}
  mono_h27: {scene: config/scenes/paper_mono.yaml, set: {numerics.dt_s: 1.0e-6}}
  multi_h15: {scene: config/scenes/paper_multi.yaml, seeds: [1, 2, 3, 4], set: {particles.count: 282, numerics.dt_s: 0.9e-6}}
  multi_h19: {scene: config/scenes/paper_multi.yaml, set: {particles.count: 453, numerics.dt_s: 0.9e-6}}
  multi_h23: {scene: config/scenes/paper_multi.yaml, set: {particles.count: 664, numerics.dt_s: 0.9e-6}}
  multi_h29: {scene: config/scenes/paper_multi.yaml, set: {numerics.dt_s: 0.9e-6}}
  # Vanel et al. (1999) control: the same pile built by a wide homogeneous rain
  multi_h29_rain: {scene: config/scenes/paper_multi.yaml, set: {construction.method: rain, numerics.dt_s: 0.9e-6}}
  # damping sensitivity (NOTES.md: the printed damping is strongly overdamped)
  # (sensitivity variants: 3 seeds, to keep the default study within the hour)
  multi_h29_e05: {scene: config/scenes/paper_multi.yaml, seeds: [1, 2, 3],
                  set: {contact.particle_particle.cn_kg_s: 0.0221517,
                        contact.particle_wall.cn_kg_s: 0.0313272,
                        numerics.dt_s: 2.2e-6}}
  multi_h29_clip: {scene: config/scenes/paper_multi.yaml, seeds: [1, 2, 3], set: {contact.clip_attractive_normal: true, numerics.dt_s: 0.9e-6}}

# Figures: each names the variants it draws.
figures:
  fig5_size: {kind: profiles, groups: [mono_h27, multi_h29], labels: ["mono 1.4 mm", "multi 1.35-1.65 mm"]}
  fig6_mono_heights: {kind: profile_panels, groups: [mono_h13, mono_h17, mono_h20, mono_h27]}
  fig7_multi_heights: {kind: profile_panels, groups: [multi_h15, multi_h19, multi_h23, multi_h29]}
  fig8_apex_vs_height: {kind: apex_vs_height, series: {mono: [mono_h13, mono_h17, mono_h20, mono_h27],
                                                       multi: [multi_h15, multi_h19, multi_h23, multi_h29]}}
  rain_control: {kind: profiles, groups: [multi_h29, multi_h29_rain], labels: ["rising funnel", "homogeneous rain"]}
  damping_sensitivity: {kind: profiles, groups: [multi_h29, multi_h29_clip, multi_h29_e05],
                        labels: ["printed damping (unclipped)", "printed damping, clipped", "restitution 0.5 (unclipped)"]}
  fig2_formation: {kind: snapshots, run: [mono_h27, 1]}
  fig3_regions: {kind: regions, run: [mono_h27, 1]}
  fig4_velocity: {kind: velocity, run: [mono_h27, 1]}
  force_chains: {kind: force_chains, run: [multi_h29, 1]}
