# Overlay: our engine at the explicit reference setting (the normal dashpot integrated
# explicitly, each variant's own numerics.dt_s, 0.69 of the wall-dashpot bound) instead of the
# fast setting of config/config.yaml's engine_numerics:
#   ./run snakemake --cores 2 --configfile config/config.yaml config/reference_numerics.yaml
# The piles' run directories are the same as the fast study's: this reruns them.
engine_numerics:
  ours: {dashpot: explicit, dt_bound_fraction: null}
