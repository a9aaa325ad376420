"""Following a pydantic ``loc`` along a model's annotations.

Pydantic's ``loc`` mixes the YAML path with union bookkeeping: a tagged union
inserts its tag (``('goal', 'grasped', 'grasped', 'object')``) and a smart
union the name of the member it tried (``('skills', 'SkillLibrary', ...)``).
:func:`walk_loc` follows the model's annotations along the ``loc`` to tell the
two apart, and learns on the way which model a key was looked up in (for the
valid keys and the did-you-mean) and which type a value should have had.
"""

from __future__ import annotations

import inspect
import types
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel, Tag
from pydantic.fields import FieldInfo

from mosaic_spec.spec._yaml import KeyPath

__all__ = ["Choice", "Walk", "is_model", "tag", "unwrap", "valid_keys", "walk_loc"]


@dataclass
class Choice:
    """A smart union on the way: at ``prefix`` pydantic tried member ``label`` of ``union``."""

    prefix: KeyPath
    label: str
    union: Any


@dataclass
class Walk:
    """Where one pydantic ``loc`` lands in the YAML, and the types around it."""

    path: KeyPath = ()
    container: Any = None
    """Type the last segment of ``path`` was looked up in (a model for a key)."""
    final: Any = None
    """Type the value at ``path`` should have; None when unknown."""
    field_info: FieldInfo | None = None
    """Model field at ``path``, when ``path`` ends at one."""
    choices: list[Choice] = field(default_factory=list)


def unwrap(annotation: Any) -> tuple[Any, list[Any] | None]:
    """Strips ``Annotated`` and ``Optional``; returns the core type, or the union's members."""
    while True:
        origin = get_origin(annotation)
        if origin is Annotated:
            annotation = get_args(annotation)[0]
            continue
        if origin is Union or origin is types.UnionType:
            members = [m for m in get_args(annotation) if m is not type(None)]
            if len(members) == 1:
                annotation = members[0]
                continue
            return annotation, members
        return annotation, None


def tag(member: Any) -> str | None:
    """The tag of a tagged-union member (``Annotated[..., Tag(...)]``), or None."""
    if get_origin(member) is Annotated:
        for meta in get_args(member)[1:]:
            if isinstance(meta, Tag):
                return meta.tag
    return None


def is_model(annotation: Any) -> bool:
    """Whether an annotation is a pydantic model class."""
    return inspect.isclass(annotation) and issubclass(annotation, BaseModel)


def _label(member: Any) -> str:
    """The start of the name pydantic gives a smart-union member in a ``loc``."""
    core, _ = unwrap(member)
    origin = get_origin(core)
    if origin is Literal:
        return "literal"
    if origin is not None:
        return getattr(origin, "__name__", str(origin))
    return getattr(core, "__name__", str(core))


def _pick(members: list[Any], label: str) -> tuple[Any, bool]:
    """The member a union segment names, and whether the union is tagged."""
    tags = [tag(m) for m in members]
    if any(t is not None for t in tags):
        return next((m for m, t in zip(members, tags, strict=True) if t == label), None), True
    for member in members:
        core, _ = unwrap(member)
        if is_model(core) and core.__name__ == label:
            return member, False
    for member in members:
        if not is_model(unwrap(member)[0]) and label.startswith(_label(member)):
            return member, False
    return None, False


def _model_field(model: type[BaseModel], key: str | int) -> FieldInfo | None:
    for name, info in model.model_fields.items():
        if key in (info.alias, name):
            return info
    return None


def valid_keys(model: type[BaseModel]) -> list[str]:
    """The keys a model accepts in YAML (aliases where they exist)."""
    return [info.alias or name for name, info in model.model_fields.items()]


def walk_loc(root: type[BaseModel], loc: Sequence[str | int]) -> Walk:
    """Follows a pydantic ``loc`` from ``root`` to where it lands in the YAML."""
    result = Walk()
    path: list[str | int] = []
    current: Any = root
    for segment in loc:
        core, members = unwrap(current) if current is not None else (None, None)
        if members is not None:
            member, tagged = _pick(members, str(segment))
            if not tagged:
                result.choices.append(Choice(tuple(path), str(segment), current))
            current = member
            continue
        result.field_info = None
        result.container = core
        if segment == "[key]":
            continue
        path.append(segment)
        origin = get_origin(core)
        args = get_args(core)
        if core is not None and is_model(core):
            info = _model_field(core, segment)
            result.field_info = info
            current = info.annotation if info is not None else None
        elif origin is dict:
            current = args[1] if len(args) == 2 else None
        elif origin is tuple:
            if len(args) == 2 and args[1] is Ellipsis:
                current = args[0]
            elif isinstance(segment, int) and segment < len(args):
                current = args[segment]
            else:
                current = None
        elif origin in (list, set, frozenset):
            current = args[0] if args else None
        else:
            current = None
    result.path = tuple(path)
    result.final = current
    return result
