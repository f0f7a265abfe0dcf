# The dip answer at the one setting, laid over config/dip_map.yaml: the map (20 points x 20
# seeds) with its conditions, the four N = 5000 points (funnel and rain, mu_r = 0 and 0.3) at 20
# seeds each, and N = 10^4 at mu_r = 0.3 (funnel and rain) at 12 seeds each.
#
#   ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_answer.yaml -- \
#       results/ours/dip_answer/verdicts.csv results/figures/ours/dip_map.png \
#       results/ours/dip_map_contrasts.csv results/ours/dip_conditions.csv \
#       results/tables/ours/cond_funnel_multi_mur0p3_wallmu0/dip.csv
#   python workflow/scripts/results_pages.py refresh --config config/dip_answer.yaml && ./run docs
# On a fresh clone, first `python -m rundir.archive unpack --tree archive`: the 24 N = 10^4
# piles (archive/ours/xl_*, archive/README.md) go back into runs/, and the command runs only the
# piles not kept (the N = 10^4 dip tables then take seconds).
# -> results/ours/dip_answer/verdicts.{csv,md} (D of funnel and rain, funnel - rain, at each N
# and mu_r) and d_vs_n.{png,pdf} (D against N), beside the map's own figure, contrasts and
# conditions and the frictionless base's record; the refresh copies every docs table and figure
# whose record names this config from those results.
#
# Cost on 2 vCPUs (both cores, CPU seconds from each pile log's "[worker] the pile's process"):
# N = 5000 at mu_r = 0.3, 40 piles: 11392 s of CPU (median per pile: funnel 413 s, rain 152 s),
# 1 h 47 min of wall.  N = 5000 at mu_r = 0, 40 piles: 11284 s of CPU (median per pile: funnel
# 263 s, rain 304 s), about 2 h of wall.  The map: 400 piles, 7282 s of CPU
# (docs/results/data/dip_map.yaml), its conditions 1278 s and the frictionless base 407 s.
# N = 10^4 at mu_r = 0.3 without snapshots (two piles side by side), seeds 1-12 of each:
# funnel 1535-1711 s of CPU per pile (median 1625 s; 9.8-10.6 s simulated, 26-35 min of wall
# each), rain 402-542 s (median 458 s), 25235 s for the 24; 3.6 MB of run directory and 1.4 MB
# of archive each.  In all 56878 s, about 16 h of CPU (each part measured; never run in one go):
# about 9 h of wall on these two cores (two piles side by side go about 1.7x one).  On a SLURM
# cluster (workflow/profiles/slurm, one core a pile, 100 jobs at once) the piles spread over
# 100 cores: about 100 s of CPU a pile on average (581 piles with the map's conditions), so
# the wall is set by the longest piles (an N = 10^4 funnel pile, about half an hour) and the
# queue, about an hour.
#
# Numerics: the plain implicit dashpot at 0.1 of each variant's own bound (the map's setting).
# On the map's four multi-sized points at about a thousand grains, 20 seeds per setting
# (validation/speed_error/dip/, docs/results/speed_error.md, "One setting for the dip piles"),
# neither it nor the presets' onset scheme at 0.4 with 3 sweeps is rejected family-wise (Holm
# p 0.244 and 0.065), but the onset scheme has 6 of 36 quantities above their floors (more than
# chance: permutation p 0.010, the implicit setting's 3 p 0.234; docs/results/speed_error.md): the mu_r = 0.3 funnel pile taller (+4.8 % against 2.7 %) and steeper (+7.2 %
# against 5.0 %), the mu_r = 0.3 rain pile's D moved by 0.25 (floor 0.16); this one 3 of 36,
# none a dip index.
#
# Seeds, declared before any pile of this config ran: 1-20 at every map point and N = 5000
# point, 1-12 at N = 10^4.  A seed that clogs is recorded as a failed seed of its variant
# (failed_seeds, docs/seeds.md) and counted in its clog rate; no seed is replaced after its
# point's values are seen.  The map's replaced seeds stay tried: a listed seed that settles
# rejoins its ensemble.
engine_numerics:
  ours: {dashpot: implicit, dt_bound_fraction: 0.1}
variants:
  large_funnel_multi_mur0: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]}
  large_rain_multi_mur0: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]}
  large_funnel_multi_mur0p3: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]}
  large_rain_multi_mur0p3: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]}
  # N = 10^4: the N = 5000 funnel with its height doubled again (0.3 m: the same fill), a 0.8 m
  # base (the footprint grows as sqrt(N): about 395 mm from the 279 mm at 5000), 30 s at most;
  # the rain: 22000 released, its base 4 mm less than that footprint (0.39 m), the rain 34 mm
  # wider than the base, as in the map.  No snapshots (output only: the trajectory reads none of
  # them): 500 of them made each funnel pile's run directory about 1.2 GB
  xl_funnel_multi_mur0p3: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12], scene: config/scenes/paper_multi.yaml, set: {numerics.snapshots: false, numerics.dt_s: 0.9e-6, particles.count: 10000, geometry.funnel_outlet_width_m: 0.030, geometry.funnel_height_m: 0.3, geometry.base_length_m: 0.8, end.max_time_s: 30.0, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
  xl_rain_multi_mur0p3: {seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12], scene: config/scenes/paper_multi.yaml, set: {numerics.snapshots: false, numerics.dt_s: 0.9e-6, construction.method: rain, particles.count: 22000, geometry.base_length_m: 0.39, construction.rain_width_m: 0.424, contact.particle_particle.rolling_friction: 0.3, contact.particle_wall.rolling_friction: 0.3}}
# the verdict table and D against N: [N, mu_r, funnel variant, rain variant]
dip_answer:
  points:
    - [1000, 0.0, map_funnel_multi_mur0, map_rain_multi_mur0]
    - [1000, 0.3, map_funnel_multi_mur0p3, map_rain_multi_mur0p3]
    - [5000, 0.0, large_funnel_multi_mur0, large_rain_multi_mur0]
    - [5000, 0.3, large_funnel_multi_mur0p3, large_rain_multi_mur0p3]
    - [10000, 0.3, xl_funnel_multi_mur0p3, xl_rain_multi_mur0p3]
