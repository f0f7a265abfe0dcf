"""The resolved scene: a scene validated once, every schema default filled in and its derived
numbers computed once, handed to the engines and postprocessing as one immutable object.

    rs = resolve(scene_dict)          # scene.load.load_resolved(path, ...) reads a file into one
    rs["numerics"]["dt_s"]            # a field, defaults filled in (rs.full)
    rs.diameter_max_m, rs.schedule    # derived numbers: read them, never re-derive them
    rs.plain()                        # the scene as written: what a run directory stores

Consumers (engine.adapter, decks.liggghts, decks.yade, geometry.pile, rundir.launch,
rundir.preflight, postprocess) take a ResolvedScene or a scene dict; a dict is resolved once
(resolve) at the door.  The formulas stay in scene.derived and scene.protocol; this module
is the one place that applies them to a scene.

Geometry (wall segments, the funnel's lattice and capacity, the initial particles) is not in
here: geometry/ sits above scene/ (it imports scene, not the other way), and the particles need
the seed and a lattice walk that can take a minute for a huge funnel; geometry.pile computes
them from the resolved scene.

A scene read back from a run directory (postprocess) is resolved with resolve_unchecked: the
same derivation without the refusals, since it was validated when the run started and a later,
stricter rule must not make old runs unreadable.  The hard cases (validation/hard_cases) use it
too, to run a refused scene (dt above the bound) on purpose.
"""
import copy
from collections.abc import Mapping
from dataclasses import dataclass

from scene.derived import (IMPLICIT_DASHPOTS, INERTIA_FACTOR, contact_time_s, damping_ratio,
                           diameter_range_m, lightest_particle_bounds_s, neighbor_skin_of,
                           restitution_coefficient, sphere_mass_kg)
from scene.protocol import StepSchedule, gate_open_time_s, step_schedule
from scene import schema_check
from scene.schema import SCENE_SCHEMA, SceneError
from scene.shapes import ClumpShape, members_of

# A hexagonal packing on the base has a stiffest collective dashpot mode whose leapfrog bound is
# 0.70 of the per-contact bound (0.6994 for blocks of 72 to 400 particles of the paper's law,
# validation/hard_cases, tests/test_hard_cases.py); both engines rattle silently above it and
# the speed-error study's dt 0.9 destroyed its piles without a message, so a scene is refused.
DENSE_PACKING_DT_FRACTION = 0.70
# The same with the implicit normal dashpot (numerics.dashpot: implicit), of its own bound: a
# dense block, a 3000-particle heap and the smoke and paper funnels full of particles ran at
# 0.55 and blew up at 0.65 (validation/hard_cases, case implicit_dashpot).
IMPLICIT_DENSE_PACKING_DT_FRACTION = 0.55
# dt is printed with 6 significant digits (validation/speed_error): a dt at the limit may exceed
# it by that rounding
DT_ROUNDING = 1e-6


class FrozenDict(Mapping):
    """A read-only mapping (a scene section inside a ResolvedScene)."""

    def __init__(self, items):
        self._items = dict(items)

    def __getitem__(self, key):
        return self._items[key]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __repr__(self):
        return f"FrozenDict({self._items!r})"


def freeze(value):
    """Nested dicts and lists as FrozenDicts and tuples."""
    if isinstance(value, Mapping):
        return FrozenDict((k, freeze(v)) for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    return value


def thaw(value):
    """The plain dicts and lists of a frozen value (a fresh copy)."""
    if isinstance(value, Mapping):
        return {k: thaw(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [thaw(v) for v in value]
    return copy.deepcopy(value)


@dataclass(frozen=True, eq=False)
class ResolvedScene:
    """A validated scene, its defaults and its derived numbers (module docstring).  Indexing
    (rs["numerics"]) reads full, the scene with every schema default filled in."""
    scene: Mapping              # the scene as written (run directories store it; scene_hash)
    full: Mapping               # the same with every schema default filled in
    # particles
    diameter_min_m: float
    diameter_max_m: float
    mean_diameter_m: float      # (min + max) / 2
    mass_min_kg: float          # sphere mass of the smallest diameter (the stability bounds')
    mean_mass_kg: float         # sphere mass of the mean diameter (contact times, damping)
    inertia_factor: float       # I = inertia_factor m r^2 (scene.derived.INERTIA_FACTOR)
    # grain shape: None for round grains, else the clump's geometry (scene.shapes.ClumpShape:
    # members re-centred, the union's volume and inertia in units of d); masses above are
    # then the union's
    clump: object
    grain_extent_max_m: float   # the largest grain's circumscribed diameter (the lattices')
    # contact and numerics
    dashpot: str                # numerics.dashpot: explicit or implicit
    contact_time_pp_s: float    # undamped pi sqrt(m_eff / kn), mean particles, m_eff = m/2
    contact_time_pw_s: float    # the same on a wall, m_eff = m
    damping_ratio_pp: float
    damping_ratio_pw: float
    restitution_pp: float       # of the unclipped linear spring-dashpot
    restitution_pw: float
    weight_overlap_fraction: float   # a mean particle's weight on the base spring, of d
    stability_bounds_s: Mapping      # {contact mode: dt bound} of the lightest particle
    dt_bound_s: float
    dt_bound_mode: str
    neighbor_skin_m: float      # numerics.neighbor_skin_m, else DEFAULT_SKIN_DIAMETERS d_max
    # geometry (numbers of the scene's fields only; walls and lattices are geometry.pile's)
    half_base_length_m: float   # the base spans |x| <= base_length_m / 2
    # protocol
    funnel: bool                # construction.method == funnel
    gate_open_time_s: float     # construction.settle_time_s for a funnel, 0 for rain
    schedule: StepSchedule      # every step number (scene.protocol.step_schedule)

    def __getitem__(self, key):
        return self.full[key]

    def __contains__(self, key):
        return key in self.full

    def get(self, key, default=None):
        return self.full.get(key, default)

    def plain(self):
        """The scene as written, as plain dicts (a fresh copy): for run directories, hashes."""
        return thaw(self.scene)

    def summary(self):
        """The derived numbers worth printing next to a run."""
        return {name: getattr(self, name) for name in (
            "mean_diameter_m", "mean_mass_kg", "contact_time_pp_s", "contact_time_pw_s",
            "damping_ratio_pp", "damping_ratio_pw", "restitution_pp", "restitution_pw",
            "weight_overlap_fraction", "dt_bound_s", "dt_bound_mode")}


# -- defaults ------------------------------------------------------------------------------------

def with_defaults(value, schema):
    """A deep copy of value with every field its schema gives a default filled in (sections
    recursively; a oneOf picks nothing, as no default lives under one)."""
    if not isinstance(value, Mapping):
        return copy.deepcopy(value)
    props = schema.get("properties", {})
    out = {k: with_defaults(v, props.get(k, {})) for k, v in value.items()}
    for name, sub in props.items():
        if name not in out and "default" in sub:
            out[name] = copy.deepcopy(sub["default"])
    return out


# -- checks --------------------------------------------------------------------------------------

def _field(path):
    return ".".join(str(p) for p in path) or "<scene>"


def check_schema(scene):
    """SceneError naming the first bad field (jsonschema's errors, sorted by path).  A valid
    scene is told by scene.schema_check, which needs no jsonschema (a fresh pile's start-up)."""
    try:
        if schema_check.is_valid(scene, SCENE_SCHEMA):
            return
    except schema_check.Unsupported:
        pass
    import jsonschema
    validator = jsonschema.Draft202012Validator(SCENE_SCHEMA)
    errors = sorted(validator.iter_errors(scene), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        field = _field(e.absolute_path)
        if e.validator == "required":
            missing = [r for r in e.validator_value if r not in e.instance]
            field = _field(list(e.absolute_path) + missing[:1])
            raise SceneError(f"scene field {field} is missing")
        if e.validator == "oneOf" and isinstance(e.instance, dict):
            raise SceneError(f"scene field {field} must be {{distribution: mono, value_m}} or "
                             f"{{distribution: uniform, min_m, max_m}}, got {e.instance}")
        raise SceneError(f"scene field {field}: {e.message}")


def check_fields(scene):
    """The physics checks that need no derived number (diameters, method fields, times)."""
    lo, hi = diameter_range_m(scene)
    if lo > hi:
        raise SceneError(f"scene field particles.diameter: min_m {lo} exceeds max_m {hi}")
    c = scene["construction"]
    if c["method"] == "funnel":
        if "funnel_rise_speed_m_s" not in c:
            raise SceneError("scene field construction.funnel_rise_speed_m_s is missing "
                             "(needed by method funnel)")
    else:
        for k in ("rain_width_m", "rain_height_m"):
            if k not in c:
                raise SceneError(f"scene field construction.{k} is missing (needed by method rain)")
    check_shape(scene)
    if scene["geometry"]["slab_thickness_m"] < hi:
        raise SceneError(f"scene field geometry.slab_thickness_m ({scene['geometry']['slab_thickness_m']}"
                         f" m) is thinner than the largest particle ({hi} m)")
    e = scene["end"]
    if c["method"] == "funnel" and e["min_time_s"] <= c["settle_time_s"]:
        raise SceneError(f"scene field end.min_time_s ({e['min_time_s']} s) must be after the gate "
                         f"opens (construction.settle_time_s = {c['settle_time_s']} s)")
    if e["min_time_s"] >= e["max_time_s"]:
        raise SceneError(f"scene field end.min_time_s ({e['min_time_s']} s) must be below "
                         f"end.max_time_s ({e['max_time_s']} s)")


def check_shape(scene):
    """particles.shape: a valid disc or clump (scene.shapes.members_of), and for a clump
    what our engine's rigid bodies support (one thread, the union's inertia)."""
    p = scene["particles"]
    if members_of(p.get("shape", {"kind": "disc"})) is None:
        return
    if p["inertia"] != "sphere":
        raise SceneError("scene field particles.inertia must be sphere for a clump (its "
                         "inertia is the union of its member spheres'; disc is for round "
                         "grains)")
    num = scene["numerics"]
    if num.get("threads", 1) != 1:
        raise SceneError(f"scene field numerics.threads: clumps run on one thread (the rigid "
                         f"bodies' step is serial), got {num['threads']}")


def dense_packing_fraction(dashpot):
    """The dense-packing limit of a dashpot scheme, as a fraction of its per-contact bound."""
    return (IMPLICIT_DENSE_PACKING_DT_FRACTION if dashpot in IMPLICIT_DASHPOTS
            else DENSE_PACKING_DT_FRACTION)


def check_timestep(rs):
    """dt against the stability bound and the dense-packing limit of the resolved scene."""
    dt = rs["numerics"]["dt_s"]
    mode, bound = rs.dt_bound_mode, rs.dt_bound_s
    if dt >= bound:
        raise SceneError(
            f"scene field numerics.dt_s = {dt:.4g} s is above the stability bound "
            f"{bound:.4g} s of the {mode} contact (spring-dashpot, lightest particle); "
            f"use dt below it")
    fraction = dense_packing_fraction(rs.dashpot)
    limit = fraction * bound
    if dt > limit * (1.0 + DT_ROUNDING):
        raise SceneError(
            f"scene field numerics.dt_s = {dt:.4g} s is above the dense-packing limit "
            f"{limit:.4g} s ({fraction} of the per-contact stability bound "
            f"{bound:.4g} s of the {mode} contact, {rs.dashpot} dashpot): a "
            f"packed heap's collective modes rattle or blow up above it (validation/hard_cases);"
            f" use dt below it")
    if rs["numerics"]["output_interval_s"] < dt:
        raise SceneError("scene field numerics.output_interval_s is shorter than numerics.dt_s")


# -- resolving -----------------------------------------------------------------------------------

def derive(scene):
    """The ResolvedScene of a scene, without any check: every derived number, computed once."""
    full = with_defaults(scene, SCENE_SCHEMA)
    p, num = full["particles"], full["numerics"]
    pp, pw = full["contact"]["particle_particle"], full["contact"]["particle_wall"]
    d_min, d_max = diameter_range_m(full)
    d_mean = 0.5 * (d_min + d_max)
    members = members_of(p["shape"])
    clump = None if members is None else ClumpShape(members)
    if clump is None:
        m = sphere_mass_kg(d_mean, p["density_kg_m3"])
        m_min = sphere_mass_kg(d_min, p["density_kg_m3"])
        extent = d_max
    else:
        m = float(clump.mass_kg(d_mean, p["density_kg_m3"]))
        m_min = float(clump.mass_kg(d_min, p["density_kg_m3"]))
        extent = 2.0 * clump.reach_d * d_max
    bounds = lightest_particle_bounds_s(d_min, p["density_kg_m3"], p["inertia"], pp, pw,
                                        num["dashpot"], clump)
    return ResolvedScene(
        scene=freeze(scene), full=freeze(full),
        diameter_min_m=d_min, diameter_max_m=d_max, mean_diameter_m=d_mean,
        mass_min_kg=m_min, mean_mass_kg=m,
        inertia_factor=INERTIA_FACTOR[p["inertia"]],
        clump=clump, grain_extent_max_m=extent,
        dashpot=num["dashpot"],
        contact_time_pp_s=contact_time_s(pp["kn_N_m"], m / 2.0),
        contact_time_pw_s=contact_time_s(pw["kn_N_m"], m),
        damping_ratio_pp=damping_ratio(pp["cn_kg_s"], pp["kn_N_m"], m / 2.0),
        damping_ratio_pw=damping_ratio(pw["cn_kg_s"], pw["kn_N_m"], m),
        restitution_pp=restitution_coefficient(pp["kn_N_m"], pp["cn_kg_s"], m / 2.0),
        restitution_pw=restitution_coefficient(pw["kn_N_m"], pw["cn_kg_s"], m),
        weight_overlap_fraction=m * full["gravity_m_s2"] / (pw["kn_N_m"] * d_mean),
        stability_bounds_s=FrozenDict(bounds),
        dt_bound_s=min(bounds.values()), dt_bound_mode=min(bounds, key=bounds.get),
        neighbor_skin_m=neighbor_skin_of(num.get("neighbor_skin_m"), d_max),
        half_base_length_m=0.5 * full["geometry"]["base_length_m"],
        funnel=full["construction"]["method"] == "funnel",
        gate_open_time_s=gate_open_time_s(full),
        schedule=step_schedule(full))


def resolve(scene):
    """Validate a scene dict (SceneError naming the first bad field) and resolve it; a
    ResolvedScene is returned as it is (every consumer's door: resolve(scene) at the top)."""
    if isinstance(scene, ResolvedScene):
        return scene
    check_schema(scene)
    check_fields(scene)
    rs = derive(scene)
    check_timestep(rs)
    return rs


def resolve_unchecked(scene):
    """A scene resolved without the refusals: one read back from a run directory, or one
    refused on purpose (module docstring).  A ResolvedScene passes through."""
    return scene if isinstance(scene, ResolvedScene) else derive(scene)


def plain(scene):
    """The scene as written, as plain dicts, of a ResolvedScene or a scene dict."""
    return scene.plain() if isinstance(scene, ResolvedScene) else scene
