"""The JSON Schema of the specs (`memsyn schema`), with standard bounds, and the "did you mean" of a
misspelt key."""

from __future__ import annotations

import importlib

SCHEMAS = {"design": "memsyn_cli.spec.design:DesignSpec", "hinge": "memsyn_cli.spec.hinge:HingeSpec"}


def model_for(kind: str):
    mod, cls = SCHEMAS[kind].split(":")
    return getattr(importlib.import_module(mod), cls)


def schema_for(kind: str) -> dict:
    return model_for(kind).model_json_schema(schema_generator=_generator())


def _generator():
    """pydantic's generator with one fix: a bound on an optional number (`Positive | None`) is written by
    pydantic as `gt`/`ge`/`le` keys next to `anyOf`, which JSON Schema does not know (editors ignore them).
    They become exclusiveMinimum/minimum/maximum/exclusiveMaximum on the number branch of the anyOf."""
    from pydantic.json_schema import GenerateJsonSchema

    keys = {"gt": "exclusiveMinimum", "ge": "minimum", "lt": "exclusiveMaximum", "le": "maximum"}

    def fix(node):
        if isinstance(node, dict):
            moved = {keys[k]: node.pop(k) for k in list(node) if k in keys}
            if moved:
                branches = node.get("anyOf") or node.get("oneOf")
                if branches:
                    for b in branches:
                        if isinstance(b, dict) and b.get("type") in ("number", "integer"):
                            b.update(moved)
                else:
                    node.update(moved)
            for v in node.values():
                fix(v)
        elif isinstance(node, list):
            for v in node:
                fix(v)
        return node

    class Standard(GenerateJsonSchema):
        def generate(self, schema, mode="validation"):
            return fix(super().generate(schema, mode=mode))

    return Standard


def _field_names(model) -> set[str]:
    """Every key name of a spec model and of the models inside it."""
    from typing import get_args

    from pydantic import BaseModel

    names: set[str] = set()
    seen: set = set()

    def types(t):
        yield t
        for a in get_args(t):
            yield from types(a)

    def walk(m):
        if m in seen:
            return
        seen.add(m)
        for name, f in m.model_fields.items():
            names.add(name)
            for t in types(f.annotation):
                if isinstance(t, type) and issubclass(t, BaseModel):
                    walk(t)

    walk(model)
    return names


def did_you_mean(model, key) -> str:
    """'; did you mean 'x'?' for a key close to one the spec knows, else ''."""
    import difflib

    if not isinstance(key, str):
        return ""
    close = difflib.get_close_matches(key, sorted(_field_names(model)), n=1, cutoff=0.7)
    return f"; did you mean {close[0]!r}?" if close else ""
