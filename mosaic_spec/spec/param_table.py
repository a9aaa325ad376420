"""The parameter table of a skill's ``Params`` model: name, type, unit, default, meaning.

``mosaic skills list --params`` and the spec reference print it; it reads the model's
annotations, its attribute docstrings and which params name scene things.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel

from mosaic_spec.spec.scene_markers import robot_defaults
from mosaic_spec.spec.skill_refs import _RULE_WORDS, scene_refs

__all__ = ["param_rows"]

_UNITS = {"_m": "m", "_s": "s", "_deg": "deg", "_rad": "rad", "_n": "N", "_m_s": "m/s",
          "_rad_m": "rad/m"}


def param_rows(model: type[BaseModel]) -> list[dict[str, str]]:
    """One row per parameter of a ``Params`` model: name, type, unit, default and meaning,
    from its annotations and attribute docstrings (``mosaic skills list``, the reference)."""
    schema = model.model_json_schema()
    refs = scene_refs(model)
    from_robot = robot_defaults(model)
    rows = []
    for name, info in model.model_fields.items():
        prop = schema.get("properties", {}).get(name, {})
        ref = refs.get(name)
        unit = next((u for suffix, u in sorted(_UNITS.items(), key=lambda kv: -len(kv[0]))
                     if name.endswith(suffix)), "")
        if ref is not None:
            kind = f"{ref.kind} name" + ("s" if "array" in str(prop) else "")
            default = ("required" if info.is_required() else
                       f"{_RULE_WORDS[ref.resolve]}" if ref.resolve and info.default is None
                       else json.dumps(info.default))
        else:
            kind = _short_type(prop)
            default = ("required" if info.is_required() else
                       f"the robot model's {from_robot[name].attribute}"
                       if name in from_robot and info.default is None
                       else "read from the task" if info.default is None
                       and "null" not in json.dumps(prop.get("anyOf", prop.get("type")))
                       else json.dumps(info.default))
        rows.append({"name": name, "type": kind, "unit": unit, "default": default,
                     "meaning": " ".join((info.description or "").split())})
    return rows


def _short_type(prop: Mapping[str, Any]) -> str:
    if "enum" in prop:
        return " | ".join(str(v) for v in prop["enum"])
    if "anyOf" in prop:
        return " or ".join(_short_type(p) for p in prop["anyOf"])
    kind = prop.get("type", "any")
    if kind == "array":
        items = prop.get("prefixItems")
        if items:
            return "[" + ", ".join(_short_type(p) for p in items) + "]"
        return f"list of {_short_type(prop.get('items', {}))}"
    return str(kind)
