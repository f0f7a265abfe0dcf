# The dip index (postprocess.dip) per variant, the dip map against rolling resistance, the mean
# profiles at its extremes and the calibration of the index on the measured scatter
# (config/dip_map.yaml).
import functools
import shlex

from scene.load import SceneError, load_scene


@functools.lru_cache(maxsize=None)
def scene_refusal(name):
    """Why a variant's scene cannot be run (the scene loader's message), or None.  A map point
    whose scene field does not exist yet (rolling resistance before branch rolling) is left
    out of the map, named in its verdict table, instead of failing the whole map."""
    v = variant(name)
    try:
        load_scene(v["scene"], pile_settings(name, ENGINE))
    except SceneError as exc:
        return str(exc)
    return None


def dip_map_points():
    """([(series, mu_r, variant)] that can run, [(series, mu_r, reason)] left out).  An overlay
    config may restrict what runs with dip_map.run_only {series: [...], mu_r: [...]} (a part
    of the map, config/dip_map_quick.yaml); the other points are named in
    the verdict table as not run."""
    spec = config["dip_map"]
    only = spec.get("run_only", {})
    # run_only.points: [[series, mu_r], ...] explicitly, else the product of series x mu_r
    listed = {(lab, float(mu)) for lab, mu in only.get("points", [])}
    run, left = [], []
    for label, names in spec["series"].items():
        if len(names) != len(spec["mu_r"]):
            raise ValueError(f"config dip_map.series '{label}': {len(names)} variants for "
                             f"{len(spec['mu_r'])} mu_r values")
        for mu, name in zip(spec["mu_r"], names):
            if (label, float(mu)) not in listed if listed else \
                    label not in only.get("series", [label]) or mu not in only.get("mu_r", [mu]):
                left.append((label, mu, "not run in this configuration (dip_map.run_only)"))
                continue
            reason = scene_refusal(name)
            (left if reason else run).append((label, mu, reason if reason else name))
    return run, left


def map_contrasts():
    """[(contrast label, mu_r, variant A, variant B)] of dip_map.contrasts at every mu_r where
    both series ran."""
    run, _ = dip_map_points()
    at = {(lab, mu): v for lab, mu, v in run}
    out = []
    for label, (a, b) in config["dip_map"].get("contrasts", {}).items():
        for lab in (a, b):
            if lab not in config["dip_map"]["series"]:
                raise ValueError(f"config dip_map.contrasts '{label}': no series '{lab}'")
        out += [(label, mu, at[(a, mu)], at[(b, mu)]) for mu in config["dip_map"]["mu_r"]
                if (a, mu) in at and (b, mu) in at]
    return out


def series_extremes(label):
    """[(mu_r, variant)] of one map series at its smallest and largest mu_r that can run."""
    run, _ = dip_map_points()
    pts = sorted((mu, v) for lab, mu, v in run if lab == label)
    if not pts:
        raise ValueError(f"config dip_map: series '{label}' has no point that runs "
                         f"(series: {', '.join(config['dip_map']['series'])})")
    return list(dict.fromkeys([pts[0], pts[-1]]))


def dip_extremes():
    """Per series, the variants at its smallest and largest mu_r that can run."""
    run, _ = dip_map_points()
    return [(f"{label}, mu_r = {mu:g}", v) for label in dict.fromkeys(p[0] for p in run)
            for mu, v in series_extremes(label)]


def chain_points(w):
    """The dip_chains figure's piles: its map series' two extremes (label, variant)."""
    label = fig(w)["map_series"]
    return [(f"{label}, mu_r = {mu:g}", v) for mu, v in series_extremes(label)]


def dip_targets():
    targets = []
    if "dip_map" in config:
        targets.append(f"results/{ENGINE}/dip_power/power.csv")
        if config["dip_map"].get("contrasts") and map_contrasts():
            targets.append(f"results/{ENGINE}/dip_map_contrasts.csv")
    # the map's point against itself with one condition changed (dip_conditions)
    targets += [f"results/{ENGINE}/dip_conditions/{name}.csv" for name in config.get("dip_conditions", {})]
    if config.get("dip_conditions"):
        targets.append(f"results/{ENGINE}/dip_conditions.csv")
    if "dip_answer" in config:
        targets.append(f"results/{ENGINE}/dip_answer/verdicts.csv")
    if "shape_study" in config:
        targets.append(f"results/{ENGINE}/shape_study/shapes.csv")
    # a study on several engines (compare_engines): each variant's D on each, and the difference
    if config.get("compare_engines"):
        targets += [f"results/engines/{v}/dip_engines.csv" for v in config["variants"]]
    return targets


rule dip_table:
    """A variant's seeds -> the dip index (D, 95 % CI, single-run fraction, heights, angles) and
    the tidy table behind it (seed, x_over_L, force_N)."""
    input:
        runs=lambda w: seed_runs(w.engine, w.variant),
        # the seeds tried and replaced (failed_seeds): their records give the clog rate
        failed=lambda w: failed_seed_runs(w.engine, w.variant),
        code=POSTPROCESS_CODE,
    output:
        dip="results/tables/{engine}/{variant}/dip.csv",
        profile="results/tables/{engine}/{variant}/dip_profile.csv",
    log:
        "logs/dip/{engine}/{variant}.log",
    benchmark:
        "results/benchmarks/dip/{engine}/{variant}.tsv"
    shell:
        "python -m postprocess.dip {input.runs} --failed {input.failed} --label {wildcards.variant} "
        "--profile-out {output.profile} --out {output.dip} > {log} 2>&1"


rule figure_dip_map:
    """D with its CI against mu_r, one line per construction x sizes, and the verdict table."""
    input:
        dips=lambda w: [f"results/tables/{w.engine}/{v}/dip.csv" for _, _, v in dip_map_points()[0]],
        code=POSTPROCESS_CODE,
    output:
        png=report_png("results/figures/{engine}/{fig}.png"),
        pdf="results/figures/{engine}/{fig}.pdf",
        table="results/figures/{engine}/{fig}.csv",
        verdicts="results/figures/{engine}/{fig}_verdicts.md",
        verdicts_table="results/figures/{engine}/{fig}_verdicts.csv",
    params:
        points=lambda w: " ".join(
            "--point " + shlex.quote(f"{lab}|{mu}|results/tables/{w.engine}/{v}/dip.csv")
            for lab, mu, v in dip_map_points()[0]),
        left=lambda w: " ".join("--left-out " + shlex.quote(f"{lab}|{mu}|" + why.replace("'", ""))
                                for lab, mu, why in dip_map_points()[1]),
        stem=lambda w: f"results/figures/{w.engine}/{w.fig}",
    wildcard_constraints:
        fig=figures_of_kind("dip_map"),
    log:
        "logs/figures/{engine}/{fig}.log",
    shell:
        "python -m postprocess.dip_figures map {params.points} {params.left} "
        "--out-stem {params.stem} --verdicts-out {output.verdicts} "
        "--verdicts-table {output.verdicts_table} > {log} 2>&1"


rule figure_dip_profiles:
    """Mean scaled profiles with bands at the map's extremes (smallest and largest mu_r)."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv" for _, v in dip_extremes()],
        code=POSTPROCESS_CODE,
    output:
        png=report_png("results/figures/{engine}/{fig}.png"),
        pdf="results/figures/{engine}/{fig}.pdf",
    params:
        profiles=lambda w: " ".join(
            "--profile " + shlex.quote(f"{lab}=results/tables/{w.engine}/{v}/dip_profile.csv")
            for lab, v in dip_extremes()),
        stem=lambda w: f"results/figures/{w.engine}/{w.fig}",
    wildcard_constraints:
        fig=figures_of_kind("dip_profiles"),
    log:
        "logs/figures/{engine}/{fig}.log",
    shell:
        "python -m postprocess.dip_figures profiles {params.profiles} --out-stem {params.stem} "
        "> {log} 2>&1"


rule figure_dip_chains:
    """Force chains of one representative pile (its own D closest to the ensemble's) at each
    extreme of a map series, on one force and length scale."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv" for _, v in chain_points(w)],
        runs=lambda w: [r for _, v in chain_points(w) for r in seed_runs(w.engine, v)],
        code=POSTPROCESS_CODE,
    output:
        png=report_png("results/figures/{engine}/{fig}.png"),
        pdf="results/figures/{engine}/{fig}.pdf",
    params:
        points=lambda w: " ".join(
            "--point " + shlex.quote(f"{lab}|results/tables/{w.engine}/{v}/dip_profile.csv|"
                                     f"runs/{w.engine}/{runs_name(v)}")
            for lab, v in chain_points(w)),
        stem=lambda w: f"results/figures/{w.engine}/{w.fig}",
    wildcard_constraints:
        fig=figures_of_kind("dip_chains"),
    log:
        "logs/figures/{engine}/{fig}.log",
    shell:
        "python -m postprocess.dip_figures chains {params.points} --out-stem {params.stem} "
        "> {log} 2>&1"


rule dip_map_contrasts:
    """D(A) - D(B) of the map's contrasts (dip_map.contrasts, e.g. funnel - rain) at every mu_r
    where both ran, with bootstrap CIs (postprocess.dip_compare --pair)."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv"
                            for _, _, a, b in map_contrasts() for v in (a, b)],
        code=POSTPROCESS_CODE,
    output:
        csv="results/{engine}/dip_map_contrasts.csv",
        md="results/{engine}/dip_map_contrasts.md",
        table="results/{engine}/dip_map_contrasts_table.csv",
    params:
        pairs=lambda w: " ".join(
            "--pair " + shlex.quote(f"{lab}|{mu}|results/tables/{w.engine}/{a}/dip_profile.csv|"
                                    f"results/tables/{w.engine}/{b}/dip_profile.csv")
            for lab, mu, a, b in map_contrasts()),
    log:
        "logs/dip/contrasts/{engine}.log",
    shell:
        "python -m postprocess.dip_compare {params.pairs} --title 'D(a) - D(b) at each mu_r' "
        "--out {output.csv} --out-md {output.md} --out-table {output.table} > {log} 2>&1"


def answer_points():
    """[(N, mu_r, funnel variant, rain variant)] of dip_answer, each variant checked."""
    points = []
    for n, mu, funnel, rain in config["dip_answer"]["points"]:
        for v in (funnel, rain):
            variant(v)                               # a one-line error for an unknown one
        points.append((int(n), float(mu), funnel, rain))
    return points


rule dip_answer:
    """The answer in one table and one figure: D of funnel and rain at each N and mu_r, funnel
    - rain, and D against N (postprocess.dip_answer)."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv"
                            for _, _, a, b in answer_points() for v in (a, b)],
        # the dip tables beside them: their seed records (seeds tried, failed, clog rate)
        dips=lambda w: [f"results/tables/{w.engine}/{v}/dip.csv"
                        for _, _, a, b in answer_points() for v in (a, b)],
        code=POSTPROCESS_CODE,
    output:
        csv="results/{engine}/dip_answer/verdicts.csv",
        md="results/{engine}/dip_answer/verdicts.md",
        table="results/{engine}/dip_answer/verdicts_table.csv",
        png=report("results/{engine}/dip_answer/d_vs_n.png", category="Stress dip",
                   caption="../report/dip_answer.rst"),
        pdf="results/{engine}/dip_answer/d_vs_n.pdf",
    params:
        points=lambda w: " ".join(
            "--point " + shlex.quote(f"{n}|{mu}|results/tables/{w.engine}/{a}/dip_profile.csv|"
                                     f"results/tables/{w.engine}/{b}/dip_profile.csv|"
                                     f"results/tables/{w.engine}/{a}/dip.csv|"
                                     f"results/tables/{w.engine}/{b}/dip.csv")
            for n, mu, a, b in answer_points()),
        stem=lambda w, output: output.png[:-len(".png")],
    log:
        "logs/dip/answer/{engine}.log",
    shell:
        "python -m postprocess.dip_answer {params.points} --out {output.csv} --out-md {output.md} "
        "--out-table {output.table} --figure-stem {params.stem} > {log} 2>&1"


def shape_ensembles():
    """[(construction, shape, variant)] of shape_study, each variant checked; a construction's
    first shape is its reference (the round grains)."""
    out = []
    for construction, shape, name in config["shape_study"]["ensembles"]:
        variant(name)                                # a one-line error for an unknown one
        out.append((construction, shape, name))
    return out


rule shape_study:
    """Grain shape against the pile: angle of repose and D per shape and construction, each
    shape's D against the round grains' (postprocess.shape_study)."""
    input:
        tables=lambda w: [f"results/tables/{w.engine}/{v}/{t}"
                          for _, _, v in shape_ensembles() for t in ("dip.csv", "dip_profile.csv")],
        code=POSTPROCESS_CODE,
    output:
        csv="results/{engine}/shape_study/shapes.csv",
        md="results/{engine}/shape_study/shapes.md",
        contrasts="results/{engine}/shape_study/contrasts.csv",
        png=report("results/{engine}/shape_study/shapes.png", category="Stress dip",
                   caption="../report/shape_study.rst"),
        pdf="results/{engine}/shape_study/shapes.pdf",
    params:
        ensembles=lambda w: " ".join(
            "--ensemble " + shlex.quote(f"{c}|{s}|results/tables/{w.engine}/{v}/dip.csv|"
                                        f"results/tables/{w.engine}/{v}/dip_profile.csv")
            for c, s, v in shape_ensembles()),
        stem=lambda w, output: output.png[:-len(".png")],
    log:
        "logs/shape_study/{engine}.log",
    shell:
        "python -m postprocess.shape_study {params.ensembles} --out {output.csv} --out-md {output.md} "
        "--contrasts-out {output.contrasts} --figure-stem {params.stem} > {log} 2>&1"


rule dip_power:
    """The index calibrated on the scatter of the map's mu_r = 0 piles: false-dip rate, power
    against seeds and pile size, seeds needed (postprocess.dip_power)."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv"
                            for lab, mu, v in dip_map_points()[0] if mu == 0],
        code=POSTPROCESS_CODE,
    output:
        noise="results/{engine}/dip_power/noise.csv",
        calibration="results/{engine}/dip_power/calibration.csv",
        power="results/{engine}/dip_power/power.csv",
    params:
        profiles=lambda w: " ".join(
            shlex.quote(f"{lab}=results/tables/{w.engine}/{v}/dip_profile.csv")
            for lab, mu, v in dip_map_points()[0] if mu == 0),
    log:
        "logs/dip_power/{engine}.log",
    shell:
        "python -m postprocess.dip_power --profiles {params.profiles} "
        "--out-dir results/{wildcards.engine}/dip_power > {log} 2>&1"


rule dip_engines:
    """One variant on the engines of compare_engines: D with its CI on each over the seeds that
    settled on every engine, each engine's difference from the first with its bootstrap CI
    (postprocess.dip_compare --paired), and each engine's clog rate over all its seeds tried."""
    input:
        profiles=lambda w: [f"results/tables/{e}/{w.variant}/dip_profile.csv" for e in config["compare_engines"]],
        seeds=lambda w: seed_tables(w.variant),
        code=POSTPROCESS_CODE,
    output:
        csv="results/engines/{variant}/dip_engines.csv",
        md="results/engines/{variant}/dip_engines.md",
    params:
        profiles=lambda w, input: " ".join(
            "--profile " + shlex.quote(f"{e}={p}") for e, p in zip(config["compare_engines"], input.profiles)),
        seeds=lambda w, input: " ".join(
            "--seeds " + shlex.quote(f"{e}={p}") for e, p in zip(config["compare_engines"], input.seeds)),
    log:
        "logs/dip/engines/{variant}.log",
    shell:
        "python -m postprocess.dip_compare --paired {params.profiles} {params.seeds} "
        "--out {output.csv} --out-md {output.md} > {log} 2>&1"


def condition(name):
    spec = config["dip_conditions"][name]
    if len(spec["labels"]) != len(spec["variants"]):
        raise ValueError(f"config dip_conditions.{name}: {len(spec['labels'])} labels for "
                         f"{len(spec['variants'])} variants")
    return spec


rule dip_condition:
    """One named comparison of dip_conditions: D of each variant on this engine with its CI,
    and each one's difference from the first (postprocess.dip_compare)."""
    input:
        profiles=lambda w: [f"results/tables/{w.engine}/{v}/dip_profile.csv"
                            for v in condition(w.name)["variants"]],
        code=POSTPROCESS_CODE,
    output:
        csv="results/{engine}/dip_conditions/{name}.csv",
        md="results/{engine}/dip_conditions/{name}.md",
        table="results/{engine}/dip_conditions/{name}.table.csv",
    params:
        profiles=lambda w, input: " ".join(
            "--profile " + shlex.quote(f"{lab}={p}")
            for lab, p in zip(condition(w.name)["labels"], input.profiles)),
        title=lambda w: shlex.quote(condition(w.name)["title"]),
    log:
        "logs/dip/conditions/{engine}/{name}.log",
    wildcard_constraints:
        name=r"\w+",                 # not "NAME.table": that is this rule's table of NAME
    shell:
        "python -m postprocess.dip_compare {params.profiles} --title {params.title} "
        "--out {output.csv} --out-md {output.md} --out-table {output.table} > {log} 2>&1"


rule dip_conditions_table:
    """Every condition's comparison in one table, a row per condition (the docs' table)."""
    input:
        tables=lambda w: [f"results/{w.engine}/dip_conditions/{name}.table.csv"
                          for name in config["dip_conditions"]],
        code=POSTPROCESS_CODE,
    output:
        "results/{engine}/dip_conditions.csv",
    params:
        tables=lambda w, input: " ".join(
            "--table " + shlex.quote(f"{name}={t}")
            for name, t in zip(config["dip_conditions"], input.tables)),
    log:
        "logs/dip/conditions/{engine}.log",
    shell:
        "python workflow/scripts/stack_tables.py {params.tables} --column condition "
        "--out {output} > {log} 2>&1"
