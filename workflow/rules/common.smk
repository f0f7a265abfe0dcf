import functools
import re
import shlex
import sys
from pathlib import Path

sys.path.insert(0, workflow.basedir)
from rundir.engines import ENGINES
from rundir.fingerprint import content_fingerprint

ENGINE = config["engine"]
for _name in [ENGINE, *config.get("compare_engines", [])]:
    if _name not in ENGINES:
        raise ValueError(f"config: unknown engine '{_name}' (known: {', '.join(ENGINES)})")


# workflow plumbing that changes how a pile is started, never what it computes: editing these
# reruns nothing (the fingerprints, and the pile worker with its client: a pile through the
# worker writes the bytes it writes as its own process, tests/test_worker.py), and the archive
# of finished runs (it packs and unpacks them, byte for byte: tests/test_archive.py)
NOT_PILE_CODE = {"rundir/fingerprint.py", "rundir/worker.py", "rundir/submit.py",
                 "rundir/archive.py"}


def python_files(*folders):
    """The .py files of these folders, sorted, without NOT_PILE_CODE."""
    return sorted(str(p) for d in folders for p in Path(d).glob("*.py")
                  if str(p) not in NOT_PILE_CODE)


# Files whose change must rerun an engine's piles (code and deck templates).
ENGINE_SOURCES = {name: [*e.code_files, *python_files(*e.code_folders)]
                  for name, e in ENGINES.items()}
SHARED_SOURCES = python_files("scene", "geometry", "rundir")
# Code of the tables and figures made from run directories.
POSTPROCESS_SOURCES = python_files("postprocess", "rundir", "workflow/scripts")


@functools.lru_cache(maxsize=None)
def fingerprint(name, *paths):
    """runs/.fingerprints/<name>.sha256, the content hash of these files (rundir/fingerprint.py):
    rules take it as input instead of the files, so they rerun when the files' contents
    change, not when a clone or a checkout gives them a new time."""
    return content_fingerprint(f"runs/.fingerprints/{name}.sha256", paths)


def pile_code(engine, scene, deck=None):
    """Fingerprint of what a pile of this engine and scene file runs: the engine's code, the
    shared modules, the scene file and a variant's own deck (pile_deck)."""
    tag = re.sub(r"[^\w.-]", "_", scene if deck is None else f"{scene}-{deck}")
    return fingerprint(f"pile-{engine}-{tag}", *ENGINE_SOURCES[engine], *SHARED_SOURCES, scene,
                       *([deck] if deck else []))


# the variant key naming an engine's own deck file (config.schema.yaml)
DECK_KEYS = {"liggghts": "deck", "yade": "script"}


def pile_deck(name, engine):
    """The deck file a variant's piles on an engine run (`deck:` for LIGGGHTS, `script:` for
    YADE), None for the stock one; ValueError for a variant whose deck is another engine's."""
    v = variant(name)
    for eng, key in DECK_KEYS.items():
        if key in v and eng != engine:
            raise ValueError(f"config: variant '{name}' names a {eng} {key} ({v[key]}), but its "
                             f"piles run on {engine}")
    key = DECK_KEYS.get(engine)
    if key and key in v and not Path(v[key]).is_file():
        raise ValueError(f"config: variant '{name}': {key} {v[key]} is not a file")
    return v.get(key) if key else None


def variant_pile_code(w):
    """pile_code of a job's variant and engine (its deck included)."""
    v = variant(w.variant)
    return pile_code(w.engine, v["scene"], pile_deck(w.variant, w.engine))


def deck_input(w):
    """A variant's own deck as a pile's input (content in the fingerprint), [] without one."""
    deck = pile_deck(w.variant, w.engine)
    return [ancient(deck)] if deck else []


POSTPROCESS_CODE = fingerprint("postprocess", *POSTPROCESS_SOURCES)


def variant(name):
    """A variant's settings; one with `runs_as: OTHER` (e.g. a 20-seed ensemble laid over the
    main study) takes OTHER's scene and set and shares its run directories, with its own seeds,
    failed seeds and tables (results/tables/<engine>/<name>/), which the main study never
    rewrites."""
    if name not in config["variants"]:
        raise ValueError(f"config: unknown variant '{name}' (known: {', '.join(config['variants'])})")
    v = config["variants"][name]
    if "runs_as" in v:
        base = variant(v["runs_as"])
        return {"scene": base["scene"], "set": base["set"], "runs_as": base.get("runs_as", v["runs_as"]),
                **{k: base[k] for k in DECK_KEYS.values() if k in base},
                **{k: x for k, x in v.items() if k != "runs_as"}}
    return v


def runs_name(name):
    """The variant whose run directories a variant uses (itself unless runs_as)."""
    return variant(name).get("runs_as", name)


@functools.lru_cache(maxsize=None)
def pile_settings(name, engine):
    """The dotted scene overrides of a variant's piles on an engine, in order: the variant's own
    `set`, the study-wide `set_all` (e.g. --config engine=liggghts 'set_all={particles.inertia:
    sphere}'), `engine_set`'s entry for the engine, then `engine_numerics`'s (dashpot, its sweeps, and dt as
    a fraction of the variant's own stability bound: scene.derived.dt_at_bound_fraction_s), so
    each engine runs at its own setting of equal error (config/config.yaml)."""
    from scene.derived import dt_at_bound_fraction_s
    from scene.load import load_scene
    v = variant(name)
    sets = {**v["set"], **config.get("set_all", {}), **config.get("engine_set", {}).get(engine, {})}
    numerics = config.get("engine_numerics", {}).get(engine, {})
    if numerics.get("dashpot") is not None:
        sets["numerics.dashpot"] = numerics["dashpot"]
    if numerics.get("dashpot_sweeps") is not None:
        sets["numerics.dashpot_sweeps"] = numerics["dashpot_sweeps"]
    if numerics.get("dt_bound_fraction") is not None:
        # the bound under the final dashpot scheme; the variant's own dt is replaced
        scene = load_scene(v["scene"], {**sets, "numerics.dt_s": 1e-9})
        sets["numerics.dt_s"] = dt_at_bound_fraction_s(scene, numerics["dt_bound_fraction"])
    return sets


def variant_title(name):
    """A figure title in physical words: the variant's own `title`, else the scene file's
    description, then the variant's and
    the study's physical overrides (not the variant's internal name; numerics.* left out: each
    engine may run its own, `engine_numerics`)."""
    import yaml
    v = variant(name)
    if v.get("title"):
        return v["title"]
    deck = v.get("deck") or v.get("script")
    title = yaml.safe_load(Path(v["scene"]).read_text()).get("description") or name
    sets = {**v.get("set", {}), **config.get("set_all", {})}
    return title + "".join(f"; {k} = {val}" for k, val in sets.items()
                           if not k.startswith("numerics.")) + (f"; deck {deck}" if deck else "")


def scene_overrides(wildcards):
    """--set arguments of a variant's pile on its engine (pile_settings), shell-quoted."""
    sets = pile_settings(wildcards.variant, wildcards.engine)
    return " ".join(f"--set {shlex.quote(f'{k}={v}')}" for k, v in sets.items())


def pile_overrides(wildcards, threads):
    """scene_overrides, plus --set numerics.threads=<the rule's threads> for our engine when
    they differ from the scene default (1, serial: then the command stays as before, and so do
    the piles' bits), plus --deck for a variant's own deck.  Other engines ignore
    numerics.threads (LIGGGHTS: resources.tasks)."""
    sets = scene_overrides(wildcards)
    deck = pile_deck(wildcards.variant, wildcards.engine)
    if deck:
        sets += f" --deck {shlex.quote(deck)}"
    if wildcards.engine == "ours" and threads != 1:
        sets += f" --set numerics.threads={threads}"
    return sets


def run_dir(engine, name, seed):
    return f"runs/{engine}/{runs_name(name)}/seed{seed}"


def failed_seeds(name, engine):
    """The seeds a variant lists as failed on an engine: `failed_seeds` is a list (every engine)
    or {engine: [seeds]} (one engine's failures never drop a seed of another)."""
    listed = variant(name).get("failed_seeds", [])
    if isinstance(listed, dict):
        unknown = sorted(set(listed) - set(ENGINES))
        if unknown:
            raise ValueError(f"config variant '{name}': failed_seeds names unknown engine "
                             f"'{unknown[0]}' (known: {', '.join(ENGINES)})")
        listed = listed.get(engine, [])
    return list(listed)


def tried_seeds(name, engine):
    """Every seed a variant tries on an engine: its seeds (its own list, else the study's) and
    its failed seeds there (docs/seeds.md)."""
    return list(dict.fromkeys([*variant(name).get("seeds", config["seeds"]),
                               *failed_seeds(name, engine)]))


def seed_runs(engine, name):
    """A variant's runs that must settle: every seed tried but those listed as failed."""
    failed = set(failed_seeds(name, engine))
    return [run_dir(engine, name, s) for s in tried_seeds(name, engine) if s not in failed]


def failed_seed_runs(engine, name):
    """Records of the seeds a variant lists as failed on an engine: each rerun into
    runs/failed/<engine>/<variant>/seed<N>, where its run.json says how it failed (or that it
    settled: then it rejoins the ensemble)."""
    return [f"runs/failed/{engine}/{runs_name(name)}/seed{s}"
            for s in failed_seeds(name, engine)]


def seed_tables(name):
    """The seed tables of a variant on every engine of compare_engines."""
    return [f"results/tables/{e}/{name}/seeds.csv" for e in config["compare_engines"]]


def figure_targets():
    targets = expand("results/figures/{engine}/{fig}.png", engine=ENGINE, fig=list(config["figures"]))
    # every variant with replaced seeds: the table of its seeds (seed, status, reason)
    targets += [f"results/tables/{ENGINE}/{v}/seeds.csv" for v, spec in config["variants"].items()
                if spec.get("failed_seeds")]
    if "fig8_apex_vs_height" in config["figures"]:
        targets.append(f"results/{ENGINE}/paper_comparison.md")
    if config.get("compare_engines"):
        targets += expand("results/figures/engines/{variant}.png", variant=list(config["variants"]))
        targets += [t for v in config["variants"] for t in seed_tables(v)]
    return targets
