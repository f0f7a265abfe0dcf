$schema: "https://json-schema.org/draft/2020-12/schema"
title: stressdip workflow config
type: object
additionalProperties: false
required: [engine, seeds, bin_width_m, variants, figures]
properties:
  engine: {enum: [ours, liggghts, yade]}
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
        kind: {enum: [profiles, profile_panels, apex_vs_height, snapshots, regions, velocity, force_chains, engines, dip_map, dip_profiles]}
        groups: {type: array, items: {type: string}}
        labels: {type: array, items: {type: string}}
        series: {type: object}
        run: {type: array}
        engines: {type: array, items: {type: string}}
        caption: {type: string}
  # the dip map (config/dip_map.yaml): mu_r values and, per series label, one variant per mu_r
  dip_map:
    type: object
    additionalProperties: false
    required: [mu_r, series]
    properties:
      mu_r: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      series: {type: object, additionalProperties: {type: array, items: {type: string}}}
  liggghts_mpi_ranks: {type: integer, minimum: 1}
  # dotted scene overrides applied to every variant, after its own set
  set_all: {type: object}
  compare_engines: {type: array, items: {enum: [ours, liggghts, yade]}}
