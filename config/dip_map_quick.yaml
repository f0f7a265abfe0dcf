# The part of the dip map that ran on the 2 cores (README, "The stress dip"): seeds 1-20 of the
# mu_r = 0 points, seeds 1-6 of the mu_r = 0.1 and 0.3 multi points, laid over the map's config
# (Snakemake merges config files key by key):
#
#   ./run snakemake --cores 2 --keep-going --configfile config/dip_map.yaml config/dip_map_quick.yaml \
#       -- results/tables/ours/multi_h29/dip.csv results/tables/ours/multi_h29_rain/dip.csv \
#          results/tables/ours/multi_h29_mur0p3/dip.csv results/tables/ours/multi_h29_rain_mur0p3/dip.csv
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
variants:
  multi_h29_mur0p3: {seeds: [1, 2, 3, 4, 5, 6]}
  multi_h29_rain_mur0p3: {seeds: [1, 2, 3, 4, 5, 6]}
  multi_h29_mur0p1: {seeds: [1, 2, 3, 4, 5, 6]}
  multi_h29_rain_mur0p1: {seeds: [1, 2, 3, 4, 5, 6]}
