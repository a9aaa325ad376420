"""The spec reference (docs/spec-reference.md), generated from the JSON Schema.

Every field's row comes from the model's attribute docstring, so the
reference cannot drift from the code; a test regenerates it and compares.
"""

from __future__ import annotations

import json
from typing import Any

from mosaic_spec.spec.models import SkillLibrary, Task

__all__ = ["render_reference"]

_HEADER = """# Spec reference

Generated from the pydantic models by `mosaic schema --reference docs/spec-reference.md`;
do not edit by hand. Units are SI unless a key says otherwise (`_deg`, `_s`).
Every mapping rejects unknown keys, with a did-you-mean.

"""


def _type(prop: dict[str, Any]) -> str:
    if "$ref" in prop:
        name = prop["$ref"].split("/")[-1]
        return f"[{name}](#{name.lower()})"
    if "anyOf" in prop:
        return " or ".join(_type(p) for p in prop["anyOf"])
    if "oneOf" in prop:
        return " or ".join(_type(p) for p in prop["oneOf"])
    if "const" in prop:
        return f"`{json.dumps(prop['const'])}`"
    if "enum" in prop:
        return " \\| ".join(f"`{v}`" for v in prop["enum"])
    kind = prop.get("type")
    if kind == "array":
        if "prefixItems" in prop:
            return "[" + ", ".join(_type(p) for p in prop["prefixItems"]) + "]"
        return f"list of {_type(prop.get('items', {}))}"
    if kind == "object":
        extra = prop.get("additionalProperties")
        return f"mapping of name to {_type(extra)}" if isinstance(extra, dict) else "mapping"
    return str(kind or "any")


def _default(prop: dict[str, Any], required: bool) -> str:
    if required:
        return "required"
    if "default" in prop:
        if isinstance(prop["default"], dict) and prop["default"]:
            return "see its section"
        return f"`{json.dumps(prop['default'])}`"
    return ""


def _section(name: str, schema: dict[str, Any]) -> list[str]:
    lines = [f"## {name}", ""]
    if schema.get("description"):
        lines += [" ".join(schema["description"].split()), ""]
    props = schema.get("properties", {})
    if not props:
        return lines
    required = set(schema.get("required", []))
    lines += ["| key | type | default | meaning |", "|---|---|---|---|"]
    for key, prop in props.items():
        text = " ".join(str(prop.get("description", "")).split()).replace("|", "\\|")
        lines.append(f"| `{key}` | {_type(prop)} | {_default(prop, key in required)} | {text} |")
    return [*lines, ""]


def _skill_sections() -> list[str]:
    """One section per registered skill type: its params, from its ``Params`` model."""
    from mosaic_spec.registry import SKILLS, builtin_origin
    from mosaic_spec.spec.param_table import param_rows

    lines = ["# Skill types", "",
             "The `params:` block of each built-in skill type (`mosaic skills list --params`)."
             " A parameter that names an object, a fixture or a region is checked against the "
             "task's scene by `mosaic validate`; one left out is resolved as its default says.",
             ""]
    for name in SKILLS.names():
        declared = SKILLS.declaration(name)
        if SKILLS.entry(name).origin != builtin_origin(declared):
            continue  # a plug-in installed here is not part of this reference
        lines += [f"## {name}", "", declared.summary, "",
                  f"Roles: {', '.join(declared.roles)}.", "",
                  "| param | type | unit | default | meaning |", "|---|---|---|---|---|"]
        for row in param_rows(declared.params):
            cells = [f"`{row['name']}`", row["type"], row["unit"], row["default"],
                     row["meaning"]]
            lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        lines.append("")
    return lines


def render_reference() -> str:
    """The whole reference as Markdown."""
    out = [_HEADER]
    seen: set[str] = set()
    for title, model in (("Task", Task), ("SkillLibrary", SkillLibrary)):
        schema = model.model_json_schema(by_alias=True)
        defs = schema.pop("$defs", {})
        if title not in seen:
            out += _section(title, schema)
            seen.add(title)
        for name in sorted(defs):
            if name not in seen:
                out += _section(name, defs[name])
                seen.add(name)
    out += _skill_sections()
    return "\n".join(out).rstrip() + "\n"
