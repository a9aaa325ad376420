"""JSON Schema export of the task language.

``mosaic schema --out schemas/`` writes these files; a test fails when the
committed copies differ from what the models generate.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from mosaic_spec.spec.models import SkillLibrary, Task

__all__ = ["SCHEMAS", "SCHEMA_BASE_URL", "render_schemas", "write_schemas"]

SCHEMA_BASE_URL = "https://mosaic-spec.dev/schemas"
"""Where the schemas' ``$id`` URLs point."""


def _schema_of(model: type[BaseModel], file_name: str, title: str) -> Callable[[], dict[str, Any]]:
    def build() -> dict[str, Any]:
        schema = model.model_json_schema(by_alias=True)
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


SCHEMAS: dict[str, Callable[[], dict[str, Any]]] = {
    "task.schema.json": _schema_of(Task, "task.schema.json", "mosaic-spec task"),
    "skill_library.schema.json": _schema_of(
        SkillLibrary, "skill_library.schema.json", "mosaic-spec skill library"
    ),
}
"""Schema file name -> function building its content."""


def render_schemas(extra: Mapping[str, Callable[[], dict[str, Any]]] | None = None
                   ) -> dict[str, str]:
    """Every schema as the exact text that is committed (sorted keys, 2-space indent).

    Args:
        extra: Schemas of files defined downstream of ``spec`` (the plan file), by name.
    """
    out = {name: build() for name, build in {**SCHEMAS, **(extra or {})}.items()}
    return {name: json.dumps(s, indent=2, sort_keys=True) + "\n" for name, s in out.items()}


def write_schemas(out_dir: Path,
                  extra: Mapping[str, Callable[[], dict[str, Any]]] | None = None) -> list[Path]:
    """Write every schema into a directory; returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in render_schemas(extra).items():
        path = out_dir / name
        path.write_text(text, encoding="utf-8")
        written.append(path)
    return written
