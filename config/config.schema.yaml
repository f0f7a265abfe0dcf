$schema: "https://json-schema.org/draft/2020-12/schema"
title: stressdip workflow config
type: object
additionalProperties: false
required: [engine, seeds, bin_width_m, variants, figures]
properties:
  # engine names: rundir/engines.py (checked in workflow/rules/common.smk)
  engine: {type: string, description: "the engine every pile of the study runs on (rundir/engines.py)"}
  seeds:
    description: "seeds of every variant that has no seeds of its own"
    type: array
    minItems: 1
    items: {type: integer, minimum: 0}
  bin_width_m: {type: number, exclusiveMinimum: 0, description: "width of the base-profile bins [m]"}
  variants:
    description: "named piles: a scene file with dotted overrides (set), optional own seeds"
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      # either a scene and its overrides, or runs_as: another variant whose scene, set and run
      # directories it shares (its own seeds and tables)
      anyOf: [{required: [scene, set]}, {required: [runs_as]}]
      properties:
        scene: {type: string, description: "scene file (config/scenes/*.yaml)"}
        set: {type: object, description: "dotted scene overrides, e.g. particles.count: 244"}
        runs_as: {type: string, description: "the variant whose scene, set and runs it shares"}
        # an edited deck: its runs carry the deck's sha256, rerun when it changes, and every
        # table and figure of them says the deck differs from the scene's law (docs/edited_decks.md)
        deck: {type: string, description: "LIGGGHTS piles of this variant run this deck (a copy of decks/liggghts/pile.liggghts edited by hand) with the variant's scene and seeds"}
        script: {type: string, description: "YADE piles of this variant run this script (a copy of decks/yade/pile.py edited by hand) with the variant's scene and seeds"}
        title: {type: string, description: "the figure title in physical words (default: the scene's description and the overrides)"}
        seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0},
                description: "this variant's seeds (default: the study's)"}
        # seeds that failed (on every engine: a list; on one: {engine: [seeds]}): rerun into
        # runs/failed/ and listed in seeds.csv with why; one that settles rejoins the ensemble
        failed_seeds:
          oneOf:
            - {type: array, items: {type: integer, minimum: 0}}
            - {type: object, additionalProperties: {type: array, items: {type: integer, minimum: 0}}}
  figures:
    description: "figures to build, each of a kind (served by workflow/rules/figures.smk), with its caption in the report"
    type: object
    additionalProperties:
      type: object
      required: [kind]
      properties:
        kind: {enum: [profiles, profile_panels, apex_vs_height, snapshots, regions, velocity, force_chains, dip_map, dip_profiles, dip_chains]}
        groups: {type: array, items: {type: string}}
        labels: {type: array, items: {type: string}}
        series: {type: object}
        # dip_chains: the dip map's series whose two extremes (smallest and largest mu_r) are drawn
        map_series: {type: string}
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
      contrasts:
        type: object
        description: "label -> [series A, series B]: D(A) - D(B) at every mu_r where both ran (e.g. funnel - rain)"
        additionalProperties: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
      run_only:
        type: object
        additionalProperties: false
        description: "the points that run (an overlay's part of the map); the others are listed as not run"
        properties:
          series: {type: array, items: {type: string}}
          mu_r: {type: array, items: {type: number, minimum: 0}}
          # explicit [series, mu_r] points instead of the product of series and mu_r
          points: {type: array, items: {type: array, minItems: 2, maxItems: 2}}
  # the answer's verdict table and D against N (workflow/rules/dip.smk, rule dip_answer)
  dip_answer:
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points:
        type: array
        minItems: 1
        description: "[N, mu_r, funnel variant, rain variant]: one row of the verdict table, one point of D against N"
        items: {type: array, minItems: 4, maxItems: 4}
  # the angle of repose and D against grain shape (workflow/rules/dip.smk, rule shape_study)
  shape_study:
    type: object
    additionalProperties: false
    required: [ensembles]
    properties:
      ensembles:
        type: array
        minItems: 2
        description: "[construction, shape, variant]: a construction's first shape is its reference"
        items: {type: array, minItems: 3, maxItems: 3, items: {type: string}}
  # coarse-grained stress fields of groups of variants (workflow/rules/stress.smk)
  stress_fields:
    type: object
    additionalProperties: false
    required: [groups]
    properties:
      groups: {type: object, minProperties: 1, additionalProperties: {type: string},
               description: "label -> variant: each group's ensemble stress field"}
      seeds: {type: array, minItems: 2, items: {type: integer, minimum: 0},
              description: "the seeds of every group (default: each variant's)"}
      width_d: {type: number, exclusiveMinimum: 0, description: "Lucy kernel width in mean particle diameters"}
      step_L: {type: number, exclusiveMinimum: 0, description: "grid step in units of the half base width L"}
      axes_per_row: {type: integer, minimum: 1, description: "groups per row of the major-axis angle figure"}
      contrasts: {type: array, items: {type: array, minItems: 2, maxItems: 2, items: {type: string}},
                  description: "[group A, group B]: A - B of each per-seed number with its Welch CI"}
  # beside the map: D of a map point against the same point with one condition changed
  dip_conditions:
    type: object
    description: "named comparisons of the dip index: the first variant is the reference, each other one's D difference from it with its CI (postprocess.dip_compare)"
    additionalProperties:
      type: object
      additionalProperties: false
      required: [title, variants, labels]
      properties:
        title: {type: string}
        variants: {type: array, minItems: 2, items: {type: string}}
        labels: {type: array, minItems: 2, items: {type: string}}
  liggghts_mpi_ranks: {type: integer, minimum: 1, default: 1,
                       description: "MPI ranks of each LIGGGHTS pile"}
  pile_worker: {type: boolean, default: true,
                description: "run the piles through one rundir.worker process started for this snakemake run (local runs; it saves each pile's ~1.6 s of start-up): workflow/rules/run.smk"}
  # dotted scene overrides applied to every variant, after its own set
  set_all: {type: object, description: "dotted scene overrides of every variant, after its own set"}
  engine_set: {type: object, additionalProperties: {type: object},
               description: "per engine, dotted scene overrides after set_all (an engine's own dt and dashpot)"}
  engine_numerics:
    type: object
    description: "per engine, the numerics of its piles: dashpot scheme and dt as a fraction of each variant's own stability bound (replaces the variant's dt)"
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        dashpot: {enum: [explicit, implicit, implicit_onset, null]}
        dashpot_sweeps: {type: [integer, "null"], minimum: 1,
                         description: "symmetric sweeps of an implicit dashpot per step (null: the scene's)"}
        dt_bound_fraction: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1,
                            description: "null: the variant's own numerics.dt_s"}
  compare_engines: {type: array, items: {type: string},
                    description: "engines whose piles of every variant are drawn side by side"}
  # config/rolling.yaml: the groups (variant on an engine) of the rolling-friction study
  rolling_study:
    type: object
    description: "groups (a variant on an engine) of the rolling-friction study, postprocess.rolling_study"
    required: [groups]
    properties:
      groups:
        type: array
        items:
          type: object
          required: [variant, engine]
          properties:
            variant: {type: string}
            engine: {enum: [ours, liggghts, yade]}
