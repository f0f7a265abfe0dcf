$schema: "https://json-schema.org/draft/2020-12/schema"
title: stressdip workflow config
type: object
additionalProperties: false
required: [engine, seeds, bin_width_m, variants, figures]
properties:
  # engine names: rundir/engines.py (checked in workflow/rules/common.smk)
  engine: {type: string}
  seeds:
    type: array
    minItems: 1
    items: {type: integer, minimum: 0}
  bin_width_m: {type: number, exclusiveMinimum: 0}
  variants:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [scene, set]
      properties:
        scene: {type: string}
        set: {type: object}
        seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
  figures:
    type: object
    additionalProperties:
      type: object
      required: [kind]
      properties:
        kind: {enum: [profiles, profile_panels, apex_vs_height, snapshots, regions, velocity, force_chains]}
        groups: {type: array, items: {type: string}}
        labels: {type: array, items: {type: string}}
        series: {type: object}
        run: {type: array}
        engines: {type: array, items: {type: string}}
        caption: {type: string}
  liggghts_mpi_ranks: {type: integer, minimum: 1}
  # dotted scene overrides applied to every variant, after its own set
  set_all: {type: object}
  compare_engines: {type: array, items: {type: string}}
