"""A validator for the subset of JSON Schema that ``ringtheory/ledger.schema.json`` uses.

Why not the ``jsonschema`` package: the schema uses six keywords (type, required,
properties, items, enum, additionalProperties), which take forty lines to check; the
package would be a new dependency, and it could only go into the ``test`` extra, which
this change may not edit.  The validator refuses any keyword outside that subset (and
the annotations ``$schema``, ``title``, ``description``), so the schema cannot grow a
constraint that would be silently ignored here.
"""
from __future__ import annotations

import json
import pathlib

#: keywords that constrain, and keywords that only annotate
KEYWORDS = {"type", "required", "properties", "items", "enum", "additionalProperties"}
ANNOTATIONS = {"$schema", "title", "description"}

_TYPES = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
}


def errors(value, schema, path="$"):
    """Every violation of ``schema`` by ``value``, as ``"path: what"`` strings (none: valid).

    Raises
    ------
    ValueError
        For a schema keyword outside the subset this validator implements.
    """
    unknown = set(schema) - KEYWORDS - ANNOTATIONS
    if unknown:
        raise ValueError(f"schema at {path} uses {sorted(unknown)}, outside the supported subset")
    out = []
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        if not any(_TYPES[t](value) for t in types):
            return [f"{path}: {type(value).__name__} {value!r:.60} is not of type {types}"]
    if "enum" in schema and not any(value == e and type(value) is type(e)
                                    for e in schema["enum"]):
        out.append(f"{path}: {value!r:.60} is not one of {schema['enum']}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        out += [f"{path}: lacks {name!r}" for name in schema.get("required", ())
                if name not in value]
        for name, v in value.items():
            if name in props:
                out += errors(v, props[name], f"{path}.{name}")
            elif schema.get("additionalProperties", True) is False:
                out.append(f"{path}: unexpected property {name!r}")
            elif isinstance(schema.get("additionalProperties"), dict):
                out += errors(v, schema["additionalProperties"], f"{path}.{name}")
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value):
            out += errors(v, schema["items"], f"{path}[{i}]")
    return out


def load_schema():
    from ringtheory.paper import LEDGER_SCHEMA

    return json.loads(pathlib.Path(LEDGER_SCHEMA).read_text())


def ledger_errors(path, schema=None):
    """Violations of the ledger schema by the ``ledger.json`` at ``path`` (strict JSON:
    NaN or infinity is a violation too)."""
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    try:
        doc = json.loads(pathlib.Path(path).read_text(), parse_constant=refuse)
    except ValueError as exc:
        return [f"{path}: {exc}"]
    return [f"{path}: {e}" for e in errors(doc, schema or load_schema())]
