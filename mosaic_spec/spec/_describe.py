"""How messages show a value from the YAML and the type it should have had."""

from __future__ import annotations

import re
from typing import Any, Literal, get_args, get_origin

from pydantic.fields import FieldInfo

from mosaic_spec.spec._annotations import is_model, tag, unwrap
from mosaic_spec.spec._yaml import KeyPath
from mosaic_spec.spec.conditions import CONDITION_KEYS

__all__ = ["MISSING", "describe_field", "describe_type", "describe_value", "value_at"]


MISSING = object()
"""What :func:`value_at` returns where the data has nothing."""


_SENTENCE_END = re.compile(r"\.\s+(?=[A-Z])")


def value_at(data: Any, path: KeyPath) -> Any:
    """The value at a key path of the data built from the YAML, or :data:`MISSING`."""
    for part in path:
        in_list = isinstance(data, list) and isinstance(part, int) and 0 <= part < len(data)
        if not (in_list or (isinstance(data, dict) and part in data)):
            return MISSING
        data = data[part]
    return data


def describe_value(value: Any) -> str:
    """A value as a message shows it: ``'heavy'``, ``null``, ``a mapping with keys a, b``."""
    if value is MISSING:
        return "nothing"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, str):
        return repr(value if len(value) <= 40 else value[:37] + "...")
    if isinstance(value, dict):
        if not value:
            return "an empty mapping"
        keys = ", ".join(str(k) for k in list(value)[:5]) + (", ..." if len(value) > 5 else "")
        return f"a mapping with keys {keys}"
    if isinstance(value, list):
        if not value:
            return "an empty list"
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    return type(value).__name__


def _plural(description: str) -> str:
    for article in ("a ", "an "):
        if description.startswith(article) and " " not in description[len(article) :]:
            return description[len(article) :] + "s"
    return f"items, each {description}"


def describe_type(annotation: Any) -> str:
    """What a value of this type looks like in YAML: ``a list of 3 numbers``."""
    if annotation is None:
        return "a valid value"
    core, members = unwrap(annotation)
    if members is not None:
        tags = {tag(m) for m in members}
        if set(CONDITION_KEYS) <= tags:
            return "a condition"
        if None not in tags:
            return "a mapping"
        descriptions = list(dict.fromkeys(describe_type(m) for m in members))
        return " or ".join(descriptions)
    if core is Any:
        return "any value"
    simple = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}
    if core in simple:
        return simple[core]
    origin = get_origin(core)
    args = get_args(core)
    if origin is Literal:
        shown = [describe_value(a) for a in args]
        return shown[0] if len(shown) == 1 else "one of " + ", ".join(shown)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_plural(describe_type(args[0]))}"
        items = {describe_type(a) for a in args}
        noun = _plural(items.pop()) if len(items) == 1 else "values"
        return f"a list of {len(args)} {noun}"
    if origin in (list, set, frozenset):
        return f"a list of {_plural(describe_type(args[0]))}" if args else "a list"
    if origin is dict or core is dict or is_model(core):
        return "a mapping"
    return getattr(core, "__name__", str(core))


def describe_field(info: FieldInfo | None) -> str:
    """The first sentence of a field's docstring, in parentheses, or nothing."""
    if info is None or not info.description:
        return ""
    text = " ".join(info.description.split())
    return " (" + _SENTENCE_END.split(text, maxsplit=1)[0].rstrip(".") + ")"
