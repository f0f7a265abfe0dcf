"""Load, override, validate and hash a scene file.  Every check runs before any engine starts.

    python -m scene.load config/scenes/smoke_mono.yaml [--set particles.count=300 ...]

prints the resolved scene and its derived numbers, or the first problem, naming the field.
"""
import argparse
import copy
import hashlib
import json
import sys
from pathlib import Path

import jsonschema
import yaml

from scene.derived import dashpot_scheme, diameter_range_m, stability_bounds_s, summary
from scene.schema import SCENE_SCHEMA, unit_of

# A hexagonal packing on the base has a stiffest collective dashpot mode whose leapfrog bound is
# 0.70 of the per-contact bound (0.6994 for blocks of 72 to 400 particles of the paper's law,
# validation/hard_cases, tests/test_hard_cases.py); both engines rattle silently above it and
# the speed-error study's dt 0.9 destroyed its piles without a message, so scene.load refuses it.
DENSE_PACKING_DT_FRACTION = 0.70
# The same with the implicit normal dashpot (numerics.dashpot: implicit), of its own bound: a
# dense block, a 3000-particle heap and the smoke and paper funnels full of particles ran at
# 0.55 and blew up at 0.65 (validation/hard_cases, case implicit_dashpot).
IMPLICIT_DENSE_PACKING_DT_FRACTION = 0.55
# dt is printed with 6 significant digits (validation/speed_error): a dt at the limit may exceed
# it by that rounding
DT_ROUNDING = 1e-6


class SceneError(ValueError):
    """A scene file that cannot be run; the message names the field."""


def _field(path):
    return ".".join(str(p) for p in path) or "<scene>"


def apply_overrides(scene, overrides):
    """Set dotted keys, e.g. {"particles.count": 300}; a key must already exist in the schema."""
    scene = copy.deepcopy(scene)
    for key, value in (overrides or {}).items():
        node = scene
        parts = key.split(".")
        for p in parts[:-1]:
            if not isinstance(node.get(p), dict):
                raise SceneError(f"override {key}: '{p}' is not a section of the scene")
            node = node[p]
        node[parts[-1]] = value
    return scene


def parse_override(text):
    """'a.b=value' -> ('a.b', value) with value parsed as YAML (numbers, booleans, strings)."""
    if "=" not in text:
        raise SceneError(f"override '{text}' must look like section.field=value")
    key, raw = text.split("=", 1)
    raw = raw.strip()
    for number in (int, float):   # YAML 1.1 reads 5e-10 (no dot) as a string
        try:
            return key.strip(), number(raw)
        except ValueError:
            pass
    return key.strip(), yaml.safe_load(raw)


def load_scene_with_cli_overrides(path, set_args=(), seed=None):
    """load_scene for command lines: '--set field=value' strings and an optional --seed."""
    overrides = dict(parse_override(text) for text in set_args)
    if seed is not None:
        overrides["seed"] = seed
    return load_scene(path, overrides)


def check_schema(scene):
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


def check_physics(scene):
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
    dt = scene["numerics"]["dt_s"]
    bounds = stability_bounds_s(scene)
    mode = min(bounds, key=bounds.get)
    if dt >= bounds[mode]:
        raise SceneError(
            f"scene field numerics.dt_s = {dt:.4g} s is above the stability bound "
            f"{bounds[mode]:.4g} s of the {mode} contact (spring-dashpot, lightest particle); "
            f"use dt below it")
    fraction = (IMPLICIT_DENSE_PACKING_DT_FRACTION if dashpot_scheme(scene) == "implicit"
                else DENSE_PACKING_DT_FRACTION)
    limit = fraction * bounds[mode]
    if dt > limit * (1.0 + DT_ROUNDING):
        raise SceneError(
            f"scene field numerics.dt_s = {dt:.4g} s is above the dense-packing limit "
            f"{limit:.4g} s ({fraction} of the per-contact stability bound "
            f"{bounds[mode]:.4g} s of the {mode} contact, {dashpot_scheme(scene)} dashpot): a "
            f"packed heap's collective modes rattle or blow up above it (validation/hard_cases);"
            f" use dt below it")
    if scene["numerics"]["output_interval_s"] < dt:
        raise SceneError("scene field numerics.output_interval_s is shorter than numerics.dt_s")


def validate(scene):
    check_schema(scene)
    check_physics(scene)
    return scene


def load_scene(path, overrides=None):
    """Read a YAML scene, apply dotted overrides, validate; raise SceneError naming the field."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"scene file {path} does not exist")
    try:
        scene = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise SceneError(f"scene file {path} is not valid YAML: {exc}") from None
    if not isinstance(scene, dict):
        raise SceneError(f"scene file {path} must hold a mapping of sections")
    return validate(apply_overrides(scene, overrides))


def scene_hash(scene):
    """sha256 of the canonical JSON of the resolved scene (seed included)."""
    blob = json.dumps(scene, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(blob).hexdigest()


def explain_rows(scene, schema=None, prefix=""):
    """(field, value, unit, meaning) of every field of the schema, the scene's value or
    '(default) value' or '-' when left out without a default; in schema order."""
    schema = SCENE_SCHEMA if schema is None else schema
    rows = []
    for name, sub in schema.get("properties", {}).items():
        field = prefix + name
        value = scene.get(name) if isinstance(scene, dict) else None
        if "properties" in sub and "description" not in sub:       # a section
            rows += explain_rows(value or {}, sub, field + ".")
            continue
        if value is None:
            value = f"(default) {sub['default']}" if "default" in sub else "-"
        rows.append((field, value, unit_of(name), sub.get("description", "")))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    ap.add_argument("--explain", action="store_true",
                    help="every field with its value (or default), unit and meaning")
    args = ap.parse_args(argv)
    try:
        scene = load_scene(args.scene, dict(parse_override(s) for s in args.set))
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.explain:
        for field, value, unit, meaning in explain_rows(scene):
            print(f"{field:45s} {str(value):28s} {unit:7s} {meaning}")
        return 0
    print(yaml.safe_dump(scene, sort_keys=False))
    print(yaml.safe_dump({"derived": summary(scene), "sha256": scene_hash(scene)}, sort_keys=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
