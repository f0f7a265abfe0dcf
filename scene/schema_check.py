"""Whether a scene satisfies the scene schema, answered without loading jsonschema.

jsonschema and what it loads (referencing, rpds, attrs, its format checkers) cost some 50 ms of
CPU at import, most of the scene's share of a fresh pile's start-up (python -m bench.startup
--breakdown), for a scene that is almost always valid.  is_valid(instance, schema) evaluates the
keywords scene.schema uses exactly as jsonschema.Draft202012Validator does (its type checker,
its comparisons, its string equality; tests/test_scene_schema_check.py compares the two on
thousands of mutated scenes); any other keyword raises Unsupported.  scene.resolved.check_schema
asks jsonschema only about a scene this calls invalid (or cannot judge), for its error message.
"""
import numbers
import re

ANNOTATIONS = frozenset({"$schema", "title", "description", "default"})


class Unsupported(ValueError):
    """A schema keyword (or keyword value) that is_valid does not evaluate."""


def is_type(instance, name):
    """jsonschema's Draft 2020-12 type checker (bool is no number; 1.0 is an integer)."""
    if name == "object":
        return isinstance(instance, dict)
    if name == "array":
        return isinstance(instance, list)
    if name == "string":
        return isinstance(instance, str)
    if name == "boolean":
        return isinstance(instance, bool)
    if name == "null":
        return instance is None
    if name == "number":
        return not isinstance(instance, bool) and isinstance(instance, numbers.Number)
    if name == "integer":
        return not isinstance(instance, bool) and (
            isinstance(instance, int) or (isinstance(instance, float) and instance.is_integer()))
    raise Unsupported(f"type {name!r}")


def strings(values):
    """values, refused unless all strings (the only enum and const values equality is
    written for here: jsonschema compares a string by ==)."""
    if not all(isinstance(v, str) for v in values):
        raise Unsupported(f"non-string enum or const {values!r}")
    return values


def _type(instance, value, schema):
    return any(is_type(instance, t) for t in ([value] if isinstance(value, str) else value))


def _number(compare):
    """A bound keyword: holds unless the instance is a number and compare(instance, bound)
    (jsonschema's own comparison, so NaN passes every bound as there)."""
    def check(instance, value, schema):
        return not is_type(instance, "number") or not compare(instance, value)
    return check


def _required(instance, value, schema):
    return not is_type(instance, "object") or all(p in instance for p in value)


def _properties(instance, value, schema):
    return not is_type(instance, "object") or all(
        is_valid(instance[p], sub) for p, sub in value.items() if p in instance)


def _additional_properties(instance, value, schema):
    if not is_type(instance, "object"):
        return True
    if "patternProperties" in schema:
        raise Unsupported("patternProperties")
    extras = [p for p in instance if p not in schema.get("properties", {})]
    if is_type(value, "object"):
        return all(is_valid(instance[p], value) for p in extras)
    return bool(value) or not extras


def _enum(instance, value, schema):
    return any(each == instance for each in strings(value))


def _const(instance, value, schema):
    return instance == strings([value])[0]


def _pattern(instance, value, schema):
    return not is_type(instance, "string") or re.search(value, instance) is not None


def _one_of(instance, value, schema):
    return sum(is_valid(instance, sub) for sub in value) == 1


KEYWORDS = {
    "type": _type,
    "minimum": _number(lambda x, bound: x < bound),
    "exclusiveMinimum": _number(lambda x, bound: x <= bound),
    "maximum": _number(lambda x, bound: x > bound),
    "exclusiveMaximum": _number(lambda x, bound: x >= bound),
    "required": _required,
    "properties": _properties,
    "additionalProperties": _additional_properties,
    "enum": _enum,
    "const": _const,
    "pattern": _pattern,
    "oneOf": _one_of,
}


def is_valid(instance, schema):
    """True when instance satisfies schema, as jsonschema's Draft 2020-12 validator judges;
    Unsupported for a keyword outside KEYWORDS."""
    for key, value in schema.items():
        if key in ANNOTATIONS:
            continue
        check = KEYWORDS.get(key)
        if check is None:
            raise Unsupported(f"schema keyword {key!r}")
        if not check(instance, value, schema):
            return False
    return True
