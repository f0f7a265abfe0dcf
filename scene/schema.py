"""JSON schema of a scene file.

Every physical quantity is SI and its unit is in its name (``_m``, ``_s``, ``_kg_m3``, ``_N_m``
for a spring stiffness in newton per metre, ``_kg_s`` for a dashpot coefficient in N s/m,
``_deg`` for angles).  Coordinates: x along the base, z up, y out of the pile's plane.
"""

POSITIVE = {"type": "number", "exclusiveMinimum": 0}
NONNEGATIVE = {"type": "number", "minimum": 0}

CONTACT = {
    "type": "object",
    "additionalProperties": False,
    "required": ["kn_N_m", "kt_N_m", "cn_kg_s", "ct_kg_s", "friction"],
    "properties": {
        "kn_N_m": POSITIVE,          # normal spring
        "kt_N_m": NONNEGATIVE,       # tangential spring on the integrated tangential displacement
        "cn_kg_s": NONNEGATIVE,      # normal dashpot (force = cn * normal relative speed)
        "ct_kg_s": NONNEGATIVE,      # tangential dashpot (while sticking)
        "friction": NONNEGATIVE,     # Coulomb coefficient mu
        "rolling_friction": {        # optional; engine.kernels.rolling_epsd2_Nm
            "type": "number", "minimum": 0, "default": 0.0,
            "description": "rolling friction mu_r (dimensionless): an elastic-plastic rolling "
                           "spring (LIGGGHTS rolling_friction epsd2) of stiffness kt r_eff^2 "
                           "whose torque is capped at mu_r r_eff |Fn|; 0 = no rolling "
                           "resistance (the paper's law)"},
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

SCENE_SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "stressdip scene",
    "type": "object",
    "additionalProperties": False,
    "required": ["name", "gravity_m_s2", "particles", "contact", "geometry", "construction",
                 "end", "numerics", "seed"],
    "properties": {
        "name": {"type": "string", "pattern": "^[A-Za-z0-9_.-]+$"},
        "description": {"type": "string"},
        "gravity_m_s2": POSITIVE,
        "particles": {
            "type": "object",
            "additionalProperties": False,
            "required": ["count", "diameter", "density_kg_m3", "inertia"],
            "properties": {
                "count": {"type": "integer", "minimum": 1},
                "diameter": DIAMETER,
                "density_kg_m3": POSITIVE,
                # Mass is always that of a sphere of the given diameter; ``inertia`` picks the
                # moment of inertia: sphere I = 2/5 m r^2 (what LIGGGHTS/YADE give), disc 1/2 m r^2.
                "inertia": {"enum": ["sphere", "disc"]},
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
                "clip_attractive_normal": {"type": "boolean"},
            },
        },
        "geometry": {
            "type": "object",
            "additionalProperties": False,
            "required": ["funnel_outlet_width_m", "funnel_wall_angle_deg", "funnel_height_m",
                         "outlet_gap_m", "base_length_m", "slab_thickness_m"],
            "properties": {
                "funnel_outlet_width_m": POSITIVE,
                # angle of each funnel plate from the vertical
                "funnel_wall_angle_deg": {"type": "number", "minimum": 0, "exclusiveMaximum": 80},
                "funnel_height_m": POSITIVE,
                "outlet_gap_m": POSITIVE,        # outlet (and gate) height above the base
                "base_length_m": POSITIVE,
                # depth of the quasi-2D slab for 3D engines (particle centres stay at y = 0)
                "slab_thickness_m": POSITIVE,
            },
        },
        "construction": {
            "type": "object",
            "additionalProperties": False,
            "required": ["method", "settle_time_s"],
            "properties": {
                # funnel: fill the funnel behind the gate, remove the gate, raise the funnel.
                # rain: a wide homogeneous rain of particles released from rest (no funnel).
                "method": {"enum": ["funnel", "rain"]},
                "settle_time_s": NONNEGATIVE,          # funnel: settling behind the closed gate
                "funnel_rise_speed_m_s": NONNEGATIVE,
                "rain_width_m": POSITIVE,
                "rain_height_m": POSITIVE,             # lowest release height above the base
                "rain_spacing_diameters": {"type": "number", "minimum": 1.05},
            },
        },
        "end": {
            "type": "object",
            "additionalProperties": False,
            "required": ["kinetic_energy_per_particle_J", "min_time_s", "max_time_s",
                         "check_interval_s"],
            "properties": {
                # the run ends when mean kinetic energy per particle falls below this, after min_time_s
                "kinetic_energy_per_particle_J": POSITIVE,
                "min_time_s": NONNEGATIVE,
                "max_time_s": POSITIVE,
                "check_interval_s": POSITIVE,
                # the heap must be at rest at this many consecutive checks (default 1): one
                # check can catch a heap that rocks through a moment of low kinetic energy
                "rest_checks": {"type": "integer", "minimum": 1},
            },
        },
        "numerics": {
            "type": "object",
            "additionalProperties": False,
            "required": ["dt_s", "output_interval_s"],
            "properties": {
                "dt_s": POSITIVE,
                "output_interval_s": POSITIVE,   # time series and snapshot cadence
                "snapshots": {"type": "boolean"},
                "neighbor_skin_m": POSITIVE,
                # a contact deeper than this fraction of the smaller radius is a blow-up
                # (engines that check it stop the run; ours defaults to 0.3)
                "max_overlap_fraction": {"type": "number", "exclusiveMinimum": 0,
                                         "maximum": 1},
                # normal dashpot: explicit (the force with the half-step velocity, LIGGGHTS'
                # scheme, bound ~2 m_eff / cn for strong dashpots) or implicit (our engine only:
                # backward-Euler damping impulses, engine.kernels implicit_damping_*; bound set
                # by the springs)
                "dashpot": {"enum": ["explicit", "implicit"]},
                # symmetric Gauss-Seidel sweeps of the implicit dashpot per step (engine
                # default if absent)
                "dashpot_sweeps": {"type": "integer", "minimum": 1},
            },
        },
        "seed": {"type": "integer", "minimum": 0},
    },
}
