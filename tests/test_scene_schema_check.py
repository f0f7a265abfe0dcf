"""scene.schema_check.is_valid judges a scene as jsonschema's Draft 2020-12 validator does."""
import copy
import math
import random
from pathlib import Path

import jsonschema
import pytest

from scene.load import read_scene_file
from scene.schema import SCENE_SCHEMA
from scene.schema_check import Unsupported, is_valid

SCENES = sorted(Path("config/scenes").glob("*.yaml"))
# values of every JSON type and the edges of the schema's bounds and types
VALUES = [None, True, False, 0, 1, -1, 2, 0.0, -0.0, 1.0, 1.5, -2.5, 1e-300, 1.05, 1.04, 79.9,
          80, 80.0, math.inf, -math.inf, math.nan, "", "a", "mono", "uniform", "sphere", "disc",
          "funnel", "rain", "explicit", "implicit", "implicit_onset", "bad name", "ok_name-1.2",
          [], [1], {}, {"value_m": 1e-3}, {"distribution": "mono", "value_m": 1e-3},
          {"distribution": "uniform", "min_m": 1e-3, "max_m": 2e-3},
          {"distribution": "mono", "value_m": 1e-3, "min_m": 1e-3}]


def reference(scene):
    return jsonschema.Draft202012Validator(SCENE_SCHEMA).is_valid(scene)


def paths(tree, prefix=()):
    """Every (path) of a nested dict's entries."""
    for key, value in tree.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from paths(value, prefix + (key,))


def mutated(scene, rng):
    """scene with one or two entries replaced, removed or added (on a copy)."""
    out = copy.deepcopy(scene)
    for _ in range(rng.randint(1, 2)):
        path = rng.choice(list(paths(out)))
        parent = out
        for key in path[:-1]:
            parent = parent[key]
        action = rng.random()
        if action < 0.7:
            parent[path[-1]] = copy.deepcopy(rng.choice(VALUES))
        elif action < 0.85:
            del parent[path[-1]]
        else:
            parent[rng.choice(["extra", f"{path[-1]}_x", 3])] = rng.choice(VALUES)
        if not out:
            break
    return out


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_every_stock_scene_is_valid_for_both(path):
    scene = read_scene_file(path)
    assert is_valid(scene, SCENE_SCHEMA) and reference(scene)


def test_mutated_scenes_get_jsonschemas_verdict():
    rng = random.Random(20261224)
    scenes = [read_scene_file(p) for p in SCENES]
    verdicts = {True: 0, False: 0}
    for _ in range(5000):
        scene = mutated(rng.choice(scenes), rng)
        expected = reference(scene)
        assert is_valid(scene, SCENE_SCHEMA) == expected, scene
        verdicts[expected] += 1
    assert min(verdicts.values()) > 300          # both verdicts were exercised


def test_types_and_bounds_as_jsonschema_has_them():
    number = {"type": "number", "exclusiveMinimum": 0}
    assert not is_valid(True, number) and not is_valid(0, number) and is_valid(math.nan, number)
    assert is_valid(2.0, {"type": "integer"}) and not is_valid(2.5, {"type": "integer"})
    assert not is_valid(1, {"enum": ["1"]}) and is_valid("1", {"const": "1"})


def test_a_keyword_it_does_not_know_is_refused():
    with pytest.raises(Unsupported, match="items"):
        is_valid([1], {"type": "array", "items": {"type": "number"}})
    with pytest.raises(Unsupported):
        is_valid(1, {"enum": [1, 2]})
