"""JSON Schema export of the task language.

``mosaic schema --out schemas/`` writes these files; a test fails when the
committed copies differ from what the models generate.

A skill's ``params`` are typed by its type's ``Params`` model: the schema of
every skill (in a library, or inline in a task) chooses a branch by the skill's
``type:`` (``if``/``then`` on a ``const``), so an editor completes and checks
the params of ``edge_pick`` as edge_pick's. The branches are read from the
skill registry: the built-in types, and installed plug-ins' when asked. A type
the schema does not know keeps untyped params, since a plug-in installed later
must still validate.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from mosaic_spec.spec.models import SkillLibrary, Task

__all__ = ["SCHEMAS", "SCHEMA_BASE_URL", "render_schemas", "skill_params_models",
           "write_schemas"]

SCHEMA_BASE_URL = "https://mosaic-spec.dev/schemas"
"""Where the schemas' ``$id`` URLs point."""


# A parameter's unit, read off its name as `mosaic skills list --params` reads it.
_UNIT_SUFFIXES = (("_rad_m", "rad/m"), ("_m_s", "m/s"), ("_deg", "degrees"), ("_rad", "radians"),
                  ("_m", "metres"), ("_s", "seconds"), ("_n", "newtons"))


def skill_params_models(*, plugins: bool = True) -> dict[str, type[BaseModel]]:
    """The ``Params`` model of every registered skill type, by its ``type:`` name.

    Args:
        plugins: Also the types of installed plug-ins; the built-ins only when False (the
            schemas that ship with mosaic-spec must not depend on what else is installed).
    """
    from mosaic_spec.registry import SKILLS, builtin_origin

    models = {}
    for name in SKILLS.names():
        entry = SKILLS.entry(name)
        if plugins or entry.origin == builtin_origin(entry.declaration):
            models[name] = entry.declaration.params
    return models


def _with_units(params: dict[str, Any]) -> dict[str, Any]:
    """Each property's description ends with its unit, when its name carries one."""
    for name, prop in params.get("properties", {}).items():
        unit = next((u for suffix, u in _UNIT_SUFFIXES if name.endswith(suffix)), None)
        if unit is not None and unit not in prop.get("description", unit):
            prop["description"] = f"{prop['description']} (unit: {unit})"
    return params


def _type_skill_params(schema: dict[str, Any], models: Mapping[str, type[BaseModel]]) -> None:
    """Give ``SkillSpec.params`` the schema of the ``Params`` model its ``type`` names."""
    defs = schema.get("$defs", {})
    spec = defs.get("SkillSpec")
    if spec is None or not models:
        return
    branches = []
    for type_name, model in sorted(models.items()):
        params = _with_units(model.model_json_schema(ref_template="#/$defs/{model}"))
        defs.update(params.pop("$defs", {}))
        key = f"params_of_{type_name}"
        defs[key] = params
        branches.append({"if": {"properties": {"type": {"const": type_name}},
                                "required": ["type"]},
                         "then": {"properties": {"params": {"$ref": f"#/$defs/{key}"}}}})
    spec["allOf"] = branches
    spec["properties"]["type"]["examples"] = sorted(models)


def _schema_of(model: type[BaseModel], file_name: str,
               title: str) -> Callable[[Mapping[str, type[BaseModel]]], dict[str, Any]]:
    def build(skill_params: Mapping[str, type[BaseModel]]) -> dict[str, Any]:
        schema = model.model_json_schema(by_alias=True)
        _type_skill_params(schema, skill_params)
        # `extends` is resolved by the loader before validation, so the models do not
        # have it; editors must still accept it.
        schema.setdefault("properties", {})["extends"] = {
            "type": "string",
            "description": "A base document (path relative to this file) that this one "
            "deep-merges over: mappings merge, lists and scalars replace.",
        }
        # A document that extends a base may leave required keys to the base.
        required = schema.pop("required", None)
        if required:
            schema["if"] = {"required": ["extends"]}
            schema["else"] = {"required": required}
        return {
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "$id": f"{SCHEMA_BASE_URL}/{file_name}",
            "title": title,
            **schema,
        }

    return build


SCHEMAS: dict[str, Callable[[Mapping[str, type[BaseModel]]], dict[str, Any]]] = {
    "task.schema.json": _schema_of(Task, "task.schema.json", "mosaic-spec task"),
    "skill_library.schema.json": _schema_of(
        SkillLibrary, "skill_library.schema.json", "mosaic-spec skill library"
    ),
}
"""Schema file name -> function building its content from the skill types' params models."""


def render_schemas(extra: Mapping[str, Callable[[], dict[str, Any]]] | None = None, *,
                   plugins: bool = True) -> dict[str, str]:
    """Every schema as the exact text that is committed (sorted keys, 2-space indent).

    Args:
        extra: Schemas of files defined downstream of ``spec`` (the plan file), by name.
        plugins: Type the params of installed plug-ins' skills too (built-ins always).
    """
    models = skill_params_models(plugins=plugins)
    out = {name: build(models) for name, build in SCHEMAS.items()}
    out.update({name: build() for name, build in (extra or {}).items()})
    return {name: json.dumps(s, indent=2, sort_keys=True) + "\n" for name, s in out.items()}


def write_schemas(out_dir: Path,
                  extra: Mapping[str, Callable[[], dict[str, Any]]] | None = None, *,
                  plugins: bool = True) -> list[Path]:
    """Write every schema into a directory; returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in render_schemas(extra, plugins=plugins).items():
        path = out_dir / name
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written
