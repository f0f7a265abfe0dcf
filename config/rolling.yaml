# Rolling resistance (issue 11): angle of repose, height and lost particles of the paper's
# 13 mm mono-sized pile (244 particles, N = 1.45 H^2) against the rolling friction mu_r of
# both contact kinds (LIGGGHTS' epsd2 law, engine.kernels.rolling_epsd2_Nm), 5 seeds each;
# and one mu_r with sphere inertia on ours and on LIGGGHTS (its deck has sphere inertia only).
# Laid over the main study (Snakemake merges config files key by key):
#
#   ./run snakemake --cores 2 --keep-going --configfile config/config.yaml config/rolling.yaml \
#       -- results/figures/ours/rolling_repose.png
#
# The small pile keeps the 30 piles within a shared 2-core machine's afternoon (~20 s of one
# core each on ours alone, ~1.5 min on LIGGGHTS).  Seeds as mono_h13 (its seed 3 clogs).
variants:
  roll_h13_mu0: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6}}
  roll_h13_mu005: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.05, contact.particle_wall.rolling_friction: 0.05}}
  roll_h13_mu01: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
  roll_h13_mu02: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.2, contact.particle_wall.rolling_friction: 0.2}}
  roll_h13_mu03: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  # the engine comparison: sphere inertia (LIGGGHTS' only one), mu_r = 0.1
  roll_h13_mu01_sphere: {scene: config/scenes/paper_mono.yaml, seeds: [1, 2, 4, 5, 6], set: {particles.count: 244, numerics.dt_s: 1.0e-6, particles.inertia: sphere, contact.particle_particle.rolling_friction: 0.1, contact.particle_wall.rolling_friction: 0.1}}
