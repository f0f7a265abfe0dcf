"""JSON schema of a scene file.

Every physical quantity is SI and its unit is in its name (``_m``, ``_s``, ``_kg_m3``, ``_N_m``
for a spring stiffness in newton per metre, ``_kg_s`` for a dashpot coefficient in N s/m,
``_deg`` for angles).  Coordinates: x along the base, z up, y out of the pile's plane.
"""


class SceneError(ValueError):
    """A scene file that cannot be run; the message names the field."""


POSITIVE = {"type": "number", "exclusiveMinimum": 0}
NONNEGATIVE = {"type": "number", "minimum": 0}

# Units by name suffix (longest suffix first), shown by `python -m scene.load SCENE --explain`.
UNIT_SUFFIXES = (("_kg_m3", "kg/m^3"), ("_m_s2", "m/s^2"), ("_m_s", "m/s"), ("_N_m", "N/m"),
                 ("_kg_s", "N s/m"), ("_kg", "kg"), ("_deg", "degree"), ("_J", "J"), ("_m", "m"), ("_s", "s"))


def described(schema, description, default=None):
    """A field's schema with its meaning (and default, when the field may be left out): the
    one place both are written; scene.schema.setting reads the default."""
    out = dict(schema, description=description)
    if default is not None:
        out["default"] = default
    return out

CONTACT = {
    "type": "object",
    "additionalProperties": False,
    "required": ["kn_N_m", "kt_N_m", "cn_kg_s", "ct_kg_s", "friction"],
    "properties": {
        "kn_N_m": described(POSITIVE, "normal spring stiffness"),
        "kt_N_m": described(NONNEGATIVE, "tangential spring stiffness on the integrated "
                                         "tangential displacement (history)"),
        "cn_kg_s": described(NONNEGATIVE, "normal dashpot: force = cn x normal relative speed"),
        "ct_kg_s": described(NONNEGATIVE, "tangential dashpot, while the contact sticks"),
        "friction": described(NONNEGATIVE, "Coulomb friction coefficient mu (dimensionless)"),
        "rolling_friction": described(
            NONNEGATIVE, "rolling friction mu_r (dimensionless; engine.kernels.rolling_epsd2_Nm, "
            "LIGGGHTS rolling_friction epsd2): an elastic-plastic rolling spring of stiffness "
            "kt r_eff^2 whose torque is capped at mu_r r_eff |Fn|; 0 = no rolling resistance "
            "(the paper's law)", default=0.0),
    },
}

DIAMETER = {
    "oneOf": [
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["distribution", "value_m"],
            "properties": {"distribution": {"const": "mono"}, "value_m": POSITIVE},
        },
        {
            "type": "object",
            "additionalProperties": False,
            "required": ["distribution", "min_m", "max_m"],
            "properties": {
                "distribution": {"const": "uniform"},
                "min_m": POSITIVE,
                "max_m": POSITIVE,
            },
        },
    ]
}

SHAPE = {
    "type": "object",
    "additionalProperties": False,
    "required": ["kind"],
    "properties": {
        "kind": {"enum": ["disc", "clump"]},
        "members": {"type": "array",
                    "items": {"type": "array", "items": {"type": "number"}}},
        "preset": {"type": "string"},
    },
}

SCENE_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "stressdip scene",
    "type": "object",
    "additionalProperties": False,
    "required": ["name", "gravity_m_s2", "particles", "contact", "geometry", "construction",
                 "end", "numerics", "seed"],
    "properties": {
        "name": described({"type": "string", "pattern": "^[A-Za-z0-9_.-]+$"}, "scene name"),
        "description": described({"type": "string"}, "what the scene is"),
        "gravity_m_s2": described(POSITIVE, "gravitational acceleration, along -z"),
        "particles": {
            "type": "object",
            "additionalProperties": False,
            "required": ["count", "diameter", "density_kg_m3", "inertia"],
            "properties": {
                "count": described({"type": "integer", "minimum": 1}, "number of particles"),
                "diameter": described(DIAMETER, "particle diameters: mono value_m, or uniform "
                                                "between min_m and max_m"),
                "density_kg_m3": described(POSITIVE, "particle density (mass = sphere mass)"),
                # Mass is always that of a sphere of the given diameter; ``inertia`` picks the
                # moment of inertia: sphere I = 2/5 m r^2 (what LIGGGHTS/YADE give), disc 1/2 m r^2.
                "inertia": described({"enum": ["sphere", "disc"]},
                                     "moment of inertia: sphere 2/5 m r^2 or disc 1/2 m r^2"),
                "shape": described(
                    SHAPE, "grain shape (scene.shapes): {kind: disc} a round grain; {kind: "
                           "clump, members: [[x_over_d, z_over_d, diameter_over_d], ...]} or "
                           "{kind: clump, preset: dimer | trimer | pentagon} a rigid body of "
                           "overlapping discs in units of the grain's size d, turned at random; "
                           "mass and inertia those of the union of the members' spheres",
                    default={"kind": "disc"}),
            },
        },
        "contact": {
            "type": "object",
            "additionalProperties": False,
            "required": ["particle_particle", "particle_wall", "clip_attractive_normal"],
            "properties": {
                "particle_particle": CONTACT,
                "particle_wall": CONTACT,
                # True: the normal force is max(0, spring + dashpot), no pull while separating.
                "clip_attractive_normal": described(
                    {"type": "boolean"}, "true: normal force max(0, spring + dashpot), no pull "
                                         "while a contact separates"),
            },
        },
        "geometry": {
            "type": "object",
            "additionalProperties": False,
            "required": ["funnel_outlet_width_m", "funnel_wall_angle_deg", "funnel_height_m",
                         "outlet_gap_m", "base_length_m", "slab_thickness_m"],
            "properties": {
                "funnel_outlet_width_m": described(POSITIVE, "width of the funnel's outlet"),
                "funnel_wall_angle_deg": described(
                    {"type": "number", "minimum": 0, "exclusiveMaximum": 80},
                    "angle of each funnel plate from the vertical"),
                "funnel_height_m": described(POSITIVE, "height of the funnel plates"),
                "outlet_gap_m": described(POSITIVE, "outlet (and gate) height above the base "
                                                    "at the start"),
                "base_length_m": described(POSITIVE, "length of the flat base; particles that "
                                                     "fall off its ends are lost"),
                "slab_thickness_m": described(POSITIVE, "depth of the quasi-2D slab for 3D "
                                                        "engines (centres stay at y = 0)"),
            },
        },
        "construction": {
            "type": "object",
            "additionalProperties": False,
            "required": ["method", "settle_time_s"],
            "properties": {
                # funnel: fill the funnel behind the gate, remove the gate, raise the funnel.
                # rain: a wide homogeneous rain of particles released from rest (no funnel).
                "method": described({"enum": ["funnel", "rain"]},
                                    "funnel: a rising localized source; rain: a homogeneous "
                                    "rain released from rest"),
                "settle_time_s": described(NONNEGATIVE, "funnel: settling behind the closed "
                                                        "gate before it is removed"),
                "funnel_rise_speed_m_s": described(NONNEGATIVE, "funnel: rising speed of the "
                                                                "plates after the gate opens"),
                "rain_width_m": described(POSITIVE, "rain: width of the band of release sites"),
                "rain_height_m": described(POSITIVE, "rain: lowest release height above the "
                                                     "base"),
                "rain_spacing_diameters": described(
                    {"type": "number", "minimum": 1.05},
                    "rain: spacing of the release lattice, in largest diameters", default=3.0),
            },
        },
        "end": {
            "type": "object",
            "additionalProperties": False,
            "required": ["kinetic_energy_per_particle_J", "min_time_s", "max_time_s",
                         "check_interval_s"],
            "properties": {
                "kinetic_energy_per_particle_J": described(
                    POSITIVE, "the heap is at rest when its kinetic energy per heap particle "
                              "(scene.protocol.heap_at_rest) is below this"),
                "min_time_s": described(NONNEGATIVE, "first end check"),
                "max_time_s": described(POSITIVE, "last end check: a run not at rest by then "
                                                  "failed, 'did not settle'"),
                "check_interval_s": described(POSITIVE, "time between end checks"),
                # one check can catch a heap that rocks through a moment of low kinetic energy
                "rest_checks": described({"type": "integer", "minimum": 1},
                                         "consecutive checks that must find the heap at rest",
                                         default=1),
            },
        },
        "numerics": {
            "type": "object",
            "additionalProperties": False,
            "required": ["dt_s", "output_interval_s"],
            "properties": {
                "dt_s": described(POSITIVE, "timestep (refused above the stability bounds "
                                            "of scene.derived)"),
                "output_interval_s": described(POSITIVE, "time series and snapshot cadence"),
                "snapshots": described({"type": "boolean"}, "write particle snapshots every "
                                                            "output interval", default=False),
                "neighbor_skin_m": described(
                    POSITIVE, "Verlet skin of the neighbour list; left out: "
                              "scene.derived.DEFAULT_SKIN_DIAMETERS (0.2) largest diameters, in "
                              "every engine but YADE (its own verletDist)"),
                "max_overlap_fraction": described(
                    {"type": "number", "exclusiveMinimum": 0, "maximum": 1},
                    "a contact deeper than this fraction of the smaller radius is a blow-up "
                    "(ours stops the run)", default=0.3),
                "dashpot": described(
                    {"enum": ["explicit", "implicit", "implicit_onset"]},
                    "normal dashpot scheme: explicit (the force with the half-step velocity, "
                    "LIGGGHTS' and YADE's; bound ~2 m_eff / cn for strong dashpots), implicit "
                    "(our engine only: backward-Euler damping impulses over the step, "
                    "engine/README.md; bound set by the springs) or implicit_onset (ours only: "
                    "the same over the part of the step in which the surfaces overlap, contacts "
                    "about to touch included: no impact sinks dt v into its partner; the same "
                    "bound)", default="explicit"),
                "dashpot_sweeps": described(
                    {"type": "integer", "minimum": 1},
                    "symmetric Gauss-Seidel sweeps of the implicit dashpot per step", default=1),
                "threads": described(
                    {"type": "integer", "minimum": 0},
                    "threads of our engine's step (a count; engine/README.md, Threads): 1 "
                    "(default) the serial kernels; K > 1 a team of K threads on static "
                    "particle slabs, bit-identical from rerun to rerun at a fixed K, within "
                    "round-off of 1 with the explicit dashpot (the implicit one's sweep visits "
                    "the contacts in another order: another trajectory); 0 the cores the "
                    "process may use (its CPU affinity: the results then depend on the "
                    "machine). Needs idle cores. Other engines ignore it (LIGGGHTS: MPI ranks)",
                    default=1),
            },
        },
        "seed": described({"type": "integer", "minimum": 0},
                          "seed of the initial particles (positions, diameters)"),
    },
}


def field_schema(dotted):
    """The schema of a dotted scene field, e.g. 'end.rest_checks'; KeyError if unknown."""
    node = SCENE_SCHEMA
    for part in dotted.split("."):
        props = node.get("properties")
        if props is None and "oneOf" in node:      # contact sections and diameters
            props = {k: v for alt in node["oneOf"] for k, v in alt.get("properties", {}).items()}
        if props is None or part not in props:
            raise KeyError(f"no scene field {dotted}")
        node = props[part]
    return node


def setting(scene, dotted):
    """A scene field's value, or its schema default when the scene leaves it out: consumers read
    optional fields through this, so a default is written once, in the schema."""
    node = scene
    parts = dotted.split(".")
    for part in parts[:-1]:
        node = node[part]
    if parts[-1] in node:
        return node[parts[-1]]
    default = field_schema(dotted).get("default")
    if default is None:
        raise KeyError(f"scene field {dotted} is not set and has no default")
    return default


def unit_of(name):
    """The SI unit of a field, read off its name's suffix ('' when dimensionless)."""
    for suffix, unit in UNIT_SUFFIXES:
        if name.endswith(suffix):
            return unit
    return ""
