"""Load, override, validate and hash a scene file.  Every check runs before any engine starts.

    python -m scene.load config/scenes/smoke_mono.yaml [--set particles.count=300 ...]

prints the scene as written and the derived numbers of its resolved scene (scene.resolved), or
the first problem, naming the field; --explain prints every field (defaults filled in) with its
unit and meaning, then the derived numbers.
"""
import argparse
import copy
import hashlib
import json
import sys
from collections.abc import Mapping
from pathlib import Path

import yaml

# the dense-packing limits live with the checks in scene.resolved; importers read them here too
from scene.resolved import (DENSE_PACKING_DT_FRACTION,  # noqa: F401
                            IMPLICIT_DENSE_PACKING_DT_FRACTION, plain, resolve)  # noqa: F401
from scene.schema import SCENE_SCHEMA, SceneError, unit_of  # noqa: F401 (SceneError re-exported)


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


def validate(scene):
    """SceneError naming the first bad field of a scene dict; the dict itself when it is valid
    (resolve gives the resolved scene)."""
    resolve(scene)
    return scene


def read_scene_file(path, overrides=None):
    """A YAML scene with dotted overrides applied, not yet validated."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"scene file {path} does not exist")
    try:
        scene = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise SceneError(f"scene file {path} is not valid YAML: {exc}") from None
    if not isinstance(scene, dict):
        raise SceneError(f"scene file {path} must hold a mapping of sections")
    return apply_overrides(scene, overrides)


def load_resolved(path, overrides=None, set_args=(), seed=None):
    """The ResolvedScene of a YAML scene file, after dotted overrides (a dict), command-line
    '--set field=value' strings and an optional --seed; SceneError naming the field."""
    overrides = dict(overrides or {})
    overrides.update(parse_override(text) for text in set_args)
    if seed is not None:
        overrides["seed"] = seed
    return resolve(read_scene_file(path, overrides))


def load_scene(path, overrides=None):
    """Read a YAML scene, apply dotted overrides, validate; the scene dict as written (with the
    overrides), or SceneError naming the field."""
    return validate(read_scene_file(path, overrides))


def scene_hash(scene):
    """sha256 of the canonical JSON of the scene as written (seed included; a ResolvedScene:
    its plain scene, without the defaults filled in, so a run's hash is what it always was)."""
    blob = json.dumps(plain(scene), sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(blob).hexdigest()


def explain_rows(scene):
    """(field, value, unit, meaning) of every field of the schema, read off the resolved scene:
    the value as written, '(default) value' where the schema's default filled it in, or '-'
    when left out without a default; in schema order."""
    rs = resolve(scene)

    def rows(written, full, schema, prefix):
        out = []
        for name, sub in schema.get("properties", {}).items():
            field = prefix + name
            value = written.get(name) if isinstance(written, Mapping) else None
            if "properties" in sub and "description" not in sub:       # a section
                out += rows(value or {}, full.get(name) or {}, sub, field + ".")
                continue
            if value is None:
                value = f"(default) {full[name]}" if name in full else "-"
            out.append((field, value, unit_of(name), sub.get("description", "")))
        return out

    return rows(rs.scene, rs.full, SCENE_SCHEMA, "")


def derived_rows(rs):
    """(name, value, unit) of the derived numbers of a resolved scene: its summary, the
    stability bound of every contact mode, the Verlet skin and the step schedule."""
    out = [(name, value, unit_of(name)) for name, value in rs.summary().items()]
    out += [(f"stability_bound_s[{mode}]", bound, "s")
            for mode, bound in rs.stability_bounds_s.items()]
    out += [("diameter_min_m", rs.diameter_min_m, "m"), ("diameter_max_m", rs.diameter_max_m, "m"),
            ("mass_min_kg", rs.mass_min_kg, "kg"), ("inertia_factor", rs.inertia_factor, ""),
            ("neighbor_skin_m", rs.neighbor_skin_m, "m"),
            ("gate_open_time_s", rs.gate_open_time_s, "s")]
    out += [(f"schedule.{name}", value, "step" if name.endswith("_step") else
             "steps" if name.endswith("_steps") else unit_of(name))
            for name, value in vars(rs.schedule).items()]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE")
    ap.add_argument("--explain", action="store_true",
                    help="every field with its value (or default), unit and meaning, then the "
                         "derived numbers")
    args = ap.parse_args(argv)
    try:
        rs = load_resolved(args.scene, set_args=args.set)
    except SceneError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.explain:
        for field, value, unit, meaning in explain_rows(rs):
            print(f"{field:45s} {str(value):28s} {unit:7s} {meaning}")
        print("derived (scene.resolved.ResolvedScene):")
        for name, value, unit in derived_rows(rs):
            print(f"  {name:50s} {str(value):24s} {unit}")
        return 0
    print(yaml.safe_dump(rs.plain(), sort_keys=False))
    print(yaml.safe_dump({"derived": rs.summary(), "sha256": scene_hash(rs)}, sort_keys=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
