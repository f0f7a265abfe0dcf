# The points of the dip map that ran (2026-12-20, sessions 5 and 6), laid over config/dip_map.yaml;
# the others are listed in the verdict table as not run (README "The stress dip").
#
#   ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_map_ran.yaml -- \
#       results/figures/ours/dip_map.png results/figures/ours/dip_extremes.png \
#       results/figures/ours/dip_chains.png results/ours/dip_map_contrasts.csv \
#       results/ours/dip_conditions/{sphere_funnel_rain,inertia_funnel,inertia_rain,grain_friction}.csv
dip_map:
  run_only:
    points: [["funnel, multi", 0.0], ["rain, multi", 0.0], ["funnel, multi", 0.1], ["rain, multi", 0.1],
             ["funnel, multi", 0.3], ["rain, multi", 0.3], ["funnel, mono", 0.0], ["rain, mono", 0.0],
             ["funnel, mono", 0.3], ["rain, mono", 0.3]]
