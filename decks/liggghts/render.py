"""Render a scene into a LIGGGHTS work directory for decks/liggghts/pile.liggghts.

    python -m decks.liggghts.render config/scenes/smoke_mono.yaml --seed 1 --out RUNWORK \
        [--deck decks/liggghts/my_pile.liggghts]
    cd RUNWORK && liggghts -in pile.liggghts -var vars vars.liggghts [-var NAME VALUE ...]
    python -m decks.liggghts.collect RUNWORK --out RUN      # -> a run directory

writes
    pile.liggghts    the deck (decks/liggghts/pile.liggghts, or --deck: a copy edited by hand)
    vars.liggghts    every number the deck uses, as index-style variables (so -var NAME VALUE on
                     the command line wins over the file)
    contact_law.liggghts  the decks' shared contact law (decks/liggghts/contact.py)
    particles.data   the initial particles of geometry.pile.initial_particles(scene, seed),
                     for read_data (atom style granular: id type diameter density x y z)
    meshes/*.stl     the walls (geometry.stl.write_stl_meshes), extruded over y
    post/            empty; the deck writes its output here
    scene.yaml, render.json   the scene and the sha256 of every file above (rundir/workdir.py):
                     what decks/liggghts/collect.py compares the work directory against

The scene is the single source of the numbers: this module only translates names and units
(all SI, as in the scene), reading the derived ones (diameters, skin, step schedule) off the
resolved scene (scene.resolved).  Nothing here is physics of its own except the translation
table.
"""
import argparse
import hashlib
import re
import shutil
import sys
from pathlib import Path

from decks.liggghts.contact import CONTACT_LAW_DECK, contact_variables, copy_contact_law
from geometry.pile import check_fits, initial_particles
from geometry.stl import write_stl_meshes, STL_DEPTH_MARGIN
from rundir.workdir import write_manifest
from scene.load import load_resolved, scene_hash
from scene.protocol import LOST_BELOW_Z_M, step_count
from scene.resolved import resolve
from scene.schema import SceneError

DECK_PATH = Path(__file__).resolve().parent / "pile.liggghts"
# the deck's name in a work directory, where it is run and edited
WORK_DECK = "pile.liggghts"

# LIGGGHTS atom types: particles are material 1, every wall is material 2, so that the
# property/global peratomtypepair matrices carry the particle-particle (1-1) and the
# particle-wall (1-2) coefficients separately.
PARTICLE_TYPE = 1
WALL_TYPE = 2

# Verlet skin when the scene does not set numerics.neighbor_skin_m: a quarter of the largest
# diameter keeps neighbour rebuilds rare at pouring speeds without fattening the lists.

# Order of the funnel meshes in the deck's single mesh wall (LIGGGHTS allows one mesh wall fix);
# index 0, the base, is how the deck and the adapter tell base contacts apart.
MESH_ORDER = ("base", "funnel_left", "funnel_right")


# LIGGGHTS-PUBLIC 3.8 has fix multisphere (particletemplate/multisphere takes a template's mass
# and inertia_tensor, and fflag/tflag could hold the bodies in the x-z plane), but its bodies
# enter a run only through the insertion fixes (insert/pack, insert/stream, insert/rate/region),
# which place and turn them themselves: the scene's seeded sites and orientations are not
# rendered into such a deck here
CLUMP_REASON = ("clump grains (particles.shape kind clump) are not rendered for LIGGGHTS: its "
                "fix multisphere bodies enter only through insertion fixes that place and turn "
                "them themselves, not at the scene's seeded sites and orientations")


def check(scene):
    """Raise SceneError for what pile.liggghts cannot run, before any work; returns the
    resolved scene."""
    # the scene's own checks first (dt against the stability bound above all): LIGGGHTS runs a
    # dt above it to the end without a word (validation/hard_cases, "dt at the bound")
    scene = resolve(scene)
    if scene.clump is not None:
        raise SceneError(f"scene field particles.shape: {CLUMP_REASON}")
    if scene.dashpot != "explicit":
        raise SceneError("scene field numerics.dashpot: LIGGGHTS integrates the dashpot "
                         f"explicitly only; '{scene.dashpot}' is our engine's (engine/README.md)")
    if scene["particles"]["inertia"] != "sphere":
        raise SceneError(
            "scene field particles.inertia: LIGGGHTS can only give sphere inertia here "
            "(fix nve/sphere uses I = 2/5 m r^2 in 3D; its disc inertia needs dimension 2, which "
            "fails with mesh walls in LIGGGHTS 3.8, see decks/liggghts/README.md); got "
            f"'{scene['particles']['inertia']}'")
    # the deck advances in chunks of round(check_interval_s / dt_s) steps (the schedule's
    # check_every_steps is at least 1, so the unclipped count decides)
    if step_count(scene["end"]["check_interval_s"], scene["numerics"]["dt_s"]) < 1:
        raise SceneError("scene field end.check_interval_s is shorter than numerics.dt_s; the "
                         "LIGGGHTS deck checks the end criterion every whole number of steps")
    return scene


def number(value):
    """A number as LIGGGHTS reads it back exactly (repr round-trips a Python float)."""
    if isinstance(value, bool):
        raise TypeError("booleans are rendered as on/off or yes/no")
    return repr(float(value)) if isinstance(value, float) else str(value)


def release_extent_m(particles):
    """(half width, top) of the initial particle centres: the box must hold a rain's release
    rows, which are wider than its base (the deck's box_x_m and box_zhi_m, and the data file)."""
    return (float(max(abs(x) for x in particles["x_m"])), float(max(particles["z_m"])))


def scene_variables(scene, seed, particles=None):
    """{name: value string} of every variable the deck reads, translated from the scene
    (particles: its initial_particles for seed, when already drawn)."""
    scene = resolve(scene)
    if particles is None:
        particles = initial_particles(scene, seed)
    release_half_m, release_top_m = release_extent_m(particles)
    c = scene["contact"]
    g, con, end, num = scene["geometry"], scene["construction"], scene["end"], scene["numerics"]
    sched = scene.schedule
    v = {
        # setup
        "dt_s": number(num["dt_s"]),
        "gravity_m_s2": number(scene["gravity_m_s2"]),
        "n_particles": number(scene["particles"]["count"]),
        "d_max_m": number(scene.diameter_max_m),
        # the end test's heap links centres closer than this: the largest drawn diameter
        # (LIGGGHTS' cluster/atom refuses a cutoff above the pair cutoff, 2 x the largest radius
        # present, which a uniform size draw never quite reaches)
        "heap_link_m": number(float(max(particles["diameter_m"]))),
        "neighbor_skin_m": number(scene.neighbor_skin_m),
        # materials (1 = particle, 2 = wall) and the contact law: decks/liggghts/contact.py
        **contact_variables(c, c["clip_attractive_normal"]),
        # walls
        "base_length_m": number(g["base_length_m"]),
        "outlet_gap_m": number(g["outlet_gap_m"]),
        "funnel_height_m": number(g["funnel_height_m"]),
        "funnel_outlet_width_m": number(g["funnel_outlet_width_m"]),
        "funnel_wall_angle_deg": number(g["funnel_wall_angle_deg"]),
        "mesh_half_depth_m": number(STL_DEPTH_MARGIN * g["slab_thickness_m"]),
        # protocol (scene/protocol.py)
        "funnel": "1" if scene.funnel else "0",     # 0: a rain (base only, no gate, no lift)
        "funnel_rise_speed_m_s": number(con["funnel_rise_speed_m_s"]),
        # the highest and the outermost initial centres: the box holds a rain's release rows,
        # which are wider than its base
        "release_top_m": number(release_top_m),
        "release_half_width_m": number(release_half_m),
        "lost_below_z_m": number(LOST_BELOW_Z_M),
        "ke_per_particle_limit_J": number(end["kinetic_energy_per_particle_J"]),
        # every step number from scene.protocol.step_schedule, as in the other engines
        "schedule_dt_s": number(sched.dt_s),      # the deck refuses a dt_s override that differs
        "settle_steps": str(sched.gate_open_step),
        "min_steps": str(sched.first_check_step),
        "check_steps": str(sched.check_every_steps),
        "max_steps": str(sched.max_steps),
        "output_steps": str(sched.output_every_steps),
        "rest_checks": str(sched.rest_checks),
        "clog_window_steps": str(sched.clog_window_steps or 0),     # 0: no clog test
        # output
        "snapshots": "1" if num["snapshots"] else "0",   # 1/0: LIGGGHTS if compares numbers only
        # files
        "data_file": "particles.data",
        "mesh_dir": "meshes",
        "post_dir": "post",
    }
    return v


def vars_text(scene, seed, particles=None):
    lines = [
        "# LIGGGHTS variables for decks/liggghts/pile.liggghts, rendered by decks/liggghts/render.py",
        f"# scene {scene['name']} (sha256 {scene_hash(scene)}), seed {seed}.  SI units.",
        "# index-style: a -var NAME VALUE on the liggghts command line takes precedence.",
    ]
    for name, value in scene_variables(scene, seed, particles).items():
        lines.append(f"variable {name:<24s} index {value}")
    return "\n".join(lines) + "\n"


def particles_data_text(scene, seed, particles=None):
    """read_data file of the initial particles (centres at y = 0, at rest)."""
    scene = resolve(scene)
    p = initial_particles(scene, seed) if particles is None else particles
    rho = scene["particles"]["density_kg_m3"]
    g = scene["geometry"]
    d_max = scene.diameter_max_m
    # a box that holds the particles and the walls at t = 0; the deck resets it with
    # change_box from its variables (so that overriding max_time_s grows it too)
    release_half_m, release_top_m = release_extent_m(p)
    half_x = max(0.5 * g["base_length_m"], release_half_m) + 4 * d_max \
        + (0.0 if scene.funnel else 0.1)
    half_y = STL_DEPTH_MARGIN * g["slab_thickness_m"] + d_max
    z_lo = LOST_BELOW_Z_M - 4 * d_max
    z_hi = max(g["outlet_gap_m"] + g["funnel_height_m"], release_top_m) + 4 * d_max
    lines = [
        f"LIGGGHTS data: scene {scene['name']}, seed {seed}, initial particles of "
        f"geometry.pile.initial_particles",
        "",
        f"{len(p['id'])} atoms",
        "2 atom types",
        "",
        f"{number(-half_x)} {number(half_x)} xlo xhi",
        f"{number(-half_y)} {number(half_y)} ylo yhi",
        f"{number(z_lo)} {number(z_hi)} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    for i, x, z, d in zip(p["id"], p["x_m"], p["z_m"], p["diameter_m"]):
        lines.append(f"{int(i)} {PARTICLE_TYPE} {number(float(d))} {number(float(rho))} "
                     f"{number(float(x))} 0.0 {number(float(z))}")
    return "\n".join(lines) + "\n"


def check_deck(deck):
    """The deck file a work directory gets (default: DECK_PATH); SceneError (one line) when it
    is not a readable LIGGGHTS deck that includes the rendered variables."""
    path = Path(deck) if deck is not None else DECK_PATH
    if not path.is_file():
        raise SceneError(f"deck {path} is not a file")
    if not re.search(r"^\s*include\s+\$\{vars\}", path.read_text(errors="replace"), re.M):
        raise SceneError(f"deck {path} does not 'include ${{vars}}': it would not read the "
                         f"scene's variables (copy decks/liggghts/pile.liggghts and edit it)")
    return path


def render(scene, seed, out_dir, deck=None):
    """Write the deck, vars.liggghts, particles.data, meshes/*.stl, an empty post/, the scene and
    the manifest of all of them (rundir/workdir.py) into out_dir.  deck: the deck file to copy
    in (default DECK_PATH)."""
    scene = resolve(scene)
    deck = check_deck(deck)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    particles = initial_particles(scene, seed)          # drawn once, for both files
    shutil.copyfile(deck, out / WORK_DECK)
    (out / "vars.liggghts").write_text(vars_text(scene, seed, particles))
    copy_contact_law(out)
    (out / "particles.data").write_text(particles_data_text(scene, seed, particles))
    meshes = write_stl_meshes(scene, out / "meshes")
    missing = [m for m in (MESH_ORDER if scene.funnel else MESH_ORDER[:1]) if m not in meshes]
    if missing:
        raise SceneError(f"geometry has no {missing} wall for the LIGGGHTS deck")
    (out / "post").mkdir(exist_ok=True)
    files = [WORK_DECK, "vars.liggghts", CONTACT_LAW_DECK.name, "particles.data",
             *(f"meshes/{Path(p).name}" for p in meshes.values())]
    write_manifest(out, "liggghts", scene, seed, deck, files, deck_sha256(out),
                   scene_deck_sha256=scene_deck_sha256(out),
                   variables=scene_variables(scene, seed, particles))
    return out


def scene_deck_sha256(work_dir):
    """deck_sha256 of the stock deck (DECK_PATH) with the work directory's contact law and
    vars: the hash of the run that the scene alone describes."""
    h = hashlib.sha256()
    h.update(DECK_PATH.read_bytes())
    h.update((Path(work_dir) / CONTACT_LAW_DECK.name).read_bytes())
    h.update((Path(work_dir) / "vars.liggghts").read_bytes())
    return h.hexdigest()


def deck_sha256(work_dir):
    """sha256 of what decides a LIGGGHTS run: the work directory's deck text, the contact law it
    includes, then the vars (for the stock deck, as rendered: the sha256 of DECK_PATH,
    contact_law.liggghts and the rendered vars)."""
    work = Path(work_dir)
    h = hashlib.sha256()
    h.update((work / WORK_DECK).read_bytes())
    h.update((work / CONTACT_LAW_DECK.name).read_bytes())
    h.update((work / "vars.liggghts").read_bytes())
    return h.hexdigest()


def main(argv=None):
    ap = argparse.ArgumentParser(description="Render a scene into a LIGGGHTS work directory.")
    ap.add_argument("scene")
    ap.add_argument("--seed", type=int, help="initial-particle seed (default: the scene's)")
    ap.add_argument("--out", required=True, help="work directory to write")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    ap.add_argument("--deck", default=None,
                    help="the deck to copy in (default decks/liggghts/pile.liggghts)")
    args = ap.parse_args(argv)
    try:
        scene = load_resolved(args.scene, set_args=args.set, seed=args.seed)
        check_fits(scene)
        check(scene)
        check_deck(args.deck)
        render(scene, scene["seed"], args.out, deck=args.deck)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"rendered {args.out}: cd {args.out} && liggghts -in {WORK_DECK} -var vars vars.liggghts"
          f"; then python -m decks.liggghts.collect {args.out} --out RUN")
    return 0


if __name__ == "__main__":
    sys.exit(main())
