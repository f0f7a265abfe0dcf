import shlex
from pathlib import Path

ENGINE = config["engine"]

# Files whose change must rerun an engine's piles (code and deck templates).
ENGINE_SOURCES = {
    "ours": sorted(str(p) for p in Path("engine").glob("*.py")),
    "liggghts": ["decks/liggghts/pile.liggghts"] + sorted(str(p) for p in Path("decks/liggghts").glob("*.py")),
    "yade": sorted(str(p) for p in Path("decks/yade").glob("*.py")),
}
SHARED_SOURCES = sorted(str(p) for d in ("scene", "geometry", "rundir") for p in Path(d).glob("*.py"))


def variant(name):
    if name not in config["variants"]:
        raise ValueError(f"config: unknown variant '{name}' (known: {', '.join(config['variants'])})")
    return config["variants"][name]


def scene_overrides(wildcards):
    """--set arguments of a variant, shell-quoted: its own `set`, then the study-wide `set_all`
    (e.g. --config engine=liggghts 'set_all={particles.inertia: sphere}')."""
    sets = {**variant(wildcards.variant)["set"], **config.get("set_all", {})}
    return " ".join(f"--set {shlex.quote(f'{k}={v}')}" for k, v in sets.items())


def run_dir(engine, name, seed):
    return f"runs/{engine}/{name}/seed{seed}"


def seed_runs(engine, name):
    """A variant's runs over its seeds (its own list, else the study's)."""
    return [run_dir(engine, name, s) for s in variant(name).get("seeds", config["seeds"])]


def figure_targets():
    targets = expand("results/figures/{engine}/{fig}.png", engine=ENGINE, fig=list(config["figures"]))
    if "fig8_apex_vs_height" in config["figures"]:
        targets.append(f"results/{ENGINE}/paper_comparison.md")
    if config.get("compare_engines"):
        targets += expand("results/figures/engines/{variant}.png", variant=list(config["variants"]))
    return targets
