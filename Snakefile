# stressdip workflow: scene -> engine -> run directory -> postprocess -> figures.
#
#   ./run all                       every figure of config/config.yaml (our engine)
#   ./run smoke                     the LIGGGHTS smoke pile (config/smoke.yaml)
#   ./run report                    results/report.html (snakemake --report): every figure, captioned
#   ./run snakemake --cores 2 --config engine=liggghts 'set_all={particles.inertia: sphere}'
#                                   the same study on LIGGGHTS (sphere inertia only)
#
# Rules live in workflow/rules/ (one file per step); every setting reaches a rule through
# params, so a config change reruns exactly what it affects.
from snakemake.utils import validate, min_version

min_version("8.0")

# the default study unless a --configfile gave one (--config KEY=VALUE alone overrides its keys)
if "variants" not in config:
    configfile: "config/config.yaml"

validate(config, "config/config.schema.yaml")

report: "workflow/report/workflow.rst"

# a path component each: without them a rule's {engine} could swallow "ours/<variant>" and
# Snakemake would try (and report) rules that cannot make the file
wildcard_constraints:
    engine="[^/]+",
    variant="[^/]+",
    seed="[0-9]+",

include: "workflow/rules/common.smk"
include: "workflow/rules/run.smk"
include: "workflow/rules/postprocess.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/dip.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/speed_error.smk"
include: "workflow/rules/rolling.smk"
include: "workflow/rules/stress.smk"


rule all:
    input:
        figure_targets(),
        dip_targets(),
