"""Translating pydantic's ``ValidationError`` into Issues that point into the YAML.

Pydantic's ``loc`` mixes the YAML path with union bookkeeping: a tagged union
inserts its tag (``('goal', 'grasped', 'grasped', 'object')``) and a smart
union the name of the member it tried (``('skills', 'SkillLibrary', ...)``).
:func:`_walk` follows the model's annotations along the ``loc`` to tell the
two apart, and learns on the way which model a key was looked up in (for the
valid keys and the did-you-mean) and which type a value should have had.
"""

from __future__ import annotations

import difflib
import inspect
import re
import types
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic import BaseModel, Tag, ValidationError
from pydantic.fields import FieldInfo
from pydantic_core import ErrorDetails

from mosaic_spec.errors import Issue, Location
from mosaic_spec.spec._yaml import KeyPath, dotted
from mosaic_spec.spec.conditions import CONDITION_KEYS

Locator = Callable[[KeyPath], Location | None]
"""Finds the position of a key path (the longest known prefix)."""

_MISSING = object()

# Errors that mean "this member of a union does not even have the right shape here".
_SHAPE_ERRORS = frozenset(
    {
        "literal_error",
        "union_tag_not_found",
        "union_tag_invalid",
        "unknown_condition",
        "float_parsing",
        "int_parsing",
        "int_from_float",
        "bool_parsing",
        "model_attributes_type",
        "is_instance_of",
    }
)

_SENTENCE_END = re.compile(r"\.\s+(?=[A-Z])")

_BOUNDS = {
    "greater_than": ("gt", "greater than"),
    "greater_than_equal": ("ge", "at least"),
    "less_than": ("lt", "less than"),
    "less_than_equal": ("le", "at most"),
}


@dataclass
class _Choice:
    """A smart union on the way: at ``prefix`` pydantic tried member ``label`` of ``union``."""

    prefix: KeyPath
    label: str
    union: Any


@dataclass
class _Walk:
    """Where one pydantic ``loc`` lands in the YAML, and the types around it."""

    path: KeyPath = ()
    container: Any = None
    """Type the last segment of ``path`` was looked up in (a model for a key)."""
    final: Any = None
    """Type the value at ``path`` should have; None when unknown."""
    field_info: FieldInfo | None = None
    """Model field at ``path``, when ``path`` ends at one."""
    choices: list[_Choice] = field(default_factory=list)


@dataclass
class _Problem:
    walk: _Walk
    error: ErrorDetails | None
    """The pydantic error; None for a union no member of which fits (see ``_settle_unions``)."""

    @property
    def kind(self) -> str:
        return self.error["type"] if self.error is not None else "union_mismatch"


def _unwrap(annotation: Any) -> tuple[Any, list[Any] | None]:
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


def _tag(member: Any) -> str | None:
    if get_origin(member) is Annotated:
        for meta in get_args(member)[1:]:
            if isinstance(meta, Tag):
                return meta.tag
    return None


def _is_model(annotation: Any) -> bool:
    return inspect.isclass(annotation) and issubclass(annotation, BaseModel)


def _label(member: Any) -> str:
    """The start of the name pydantic gives a smart-union member in a ``loc``."""
    core, _ = _unwrap(member)
    origin = get_origin(core)
    if origin is Literal:
        return "literal"
    if origin is not None:
        return getattr(origin, "__name__", str(origin))
    return getattr(core, "__name__", str(core))


def _pick(members: list[Any], label: str) -> tuple[Any, bool]:
    """The member a union segment names, and whether the union is tagged."""
    tags = [_tag(m) for m in members]
    if any(t is not None for t in tags):
        return next((m for m, t in zip(members, tags, strict=True) if t == label), None), True
    for member in members:
        core, _ = _unwrap(member)
        if _is_model(core) and core.__name__ == label:
            return member, False
    for member in members:
        if not _is_model(_unwrap(member)[0]) and label.startswith(_label(member)):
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


def _walk(root: type[BaseModel], loc: Sequence[str | int]) -> _Walk:
    result = _Walk()
    path: list[str | int] = []
    current: Any = root
    for segment in loc:
        core, members = _unwrap(current) if current is not None else (None, None)
        if members is not None:
            member, tagged = _pick(members, str(segment))
            if not tagged:
                result.choices.append(_Choice(tuple(path), str(segment), current))
            current = member
            continue
        result.field_info = None
        result.container = core
        if segment == "[key]":
            continue
        path.append(segment)
        origin = get_origin(core)
        args = get_args(core)
        if core is not None and _is_model(core):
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


def _value_at(data: Any, path: KeyPath) -> Any:
    for part in path:
        in_list = isinstance(data, list) and isinstance(part, int) and 0 <= part < len(data)
        if not (in_list or (isinstance(data, dict) and part in data)):
            return _MISSING
        data = data[part]
    return data


def describe_value(value: Any) -> str:
    """A value as a message shows it: ``'heavy'``, ``null``, ``a mapping with keys a, b``."""
    if value is _MISSING:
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
    core, members = _unwrap(annotation)
    if members is not None:
        tags = {_tag(m) for m in members}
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
    if origin is dict or core is dict or _is_model(core):
        return "a mapping"
    return getattr(core, "__name__", str(core))


def _describe_field(info: FieldInfo | None) -> str:
    """The first sentence of a field's docstring, in parentheses, or nothing."""
    if info is None or not info.description:
        return ""
    text = " ".join(info.description.split())
    return " (" + _SENTENCE_END.split(text, maxsplit=1)[0].rstrip(".") + ")"


def _is_shallow(problem: _Problem, prefix: KeyPath) -> bool:
    kind = problem.kind
    return problem.walk.path == prefix and (kind.endswith("_type") or kind in _SHAPE_ERRORS)


def _settle_unions(problems: list[_Problem]) -> list[_Problem]:
    """Keeps, for each smart union, only the errors of the member the value was meant to be.

    A member whose errors all sit at the union's own position has the wrong shape altogether
    (a string where a mapping was given); one with deeper errors is what the author meant.
    When every member has the wrong shape, their errors become one ``union_mismatch``.
    """
    prefixes = sorted({c.prefix for p in problems for c in p.walk.choices}, key=len)
    for prefix in prefixes:
        by_label: dict[str, list[_Problem]] = {}
        union: Any = None
        for problem in problems:
            for choice in problem.walk.choices:
                if choice.prefix == prefix:
                    by_label.setdefault(choice.label, []).append(problem)
                    union = choice.union
                    break
        if len(by_label) < 2:
            continue
        deep = {
            label: group
            for label, group in by_label.items()
            if not all(_is_shallow(p, prefix) for p in group)
        }
        grouped = [p for group in by_label.values() for p in group]
        if deep:
            keep = min(deep, key=lambda label: len(deep[label]))
            dropped = [p for p in grouped if p not in deep[keep]]
            problems = [p for p in problems if all(p is not d for d in dropped)]
        else:
            first = min(problems.index(p) for p in grouped)
            merged = _Problem(_Walk(path=prefix, final=union), None)
            rest = [p for p in problems if all(p is not g for g in grouped)]
            rest.insert(min(first, len(rest)), merged)
            problems = rest
    return problems


class _Translator:
    def __init__(
        self,
        data: Any,
        locate_value: Locator,
        locate_key: Locator,
        root_name: str,
        root_extra_keys: Sequence[str],
    ) -> None:
        self.data = data
        self.locate_value = locate_value
        self.locate_key = locate_key
        self.root_name = root_name
        self.root_extra_keys = list(root_extra_keys)

    def where(self, path: KeyPath) -> str:
        return dotted(path, self.root_name)

    def issue(self, problem: _Problem) -> Issue:
        walk, error, kind = problem.walk, problem.error, problem.kind
        path = walk.path
        value = _value_at(self.data, path)
        if error is None:
            return self._wrong_type(path, walk.final, value)
        context = error.get("ctx") or {}
        if kind == "extra_forbidden":
            return self._unknown_key(walk)
        if kind == "missing":
            return self._missing(walk)
        if kind == "unknown_condition":
            return self._unknown_condition(path, value)
        if kind in ("value_error", "assertion_error"):
            return self._value_error(path, value, str(context.get("error") or error["msg"]))
        if kind in ("too_short", "too_long"):
            return self._length(walk, value, context, kind)
        if kind in _BOUNDS:
            name, words = _BOUNDS[kind]
            return Issue(
                "invalid_value",
                f"{self.where(path)}: must be {words} {context.get(name)}, got "
                f"{describe_value(value)}{_describe_field(walk.field_info)}",
                self.locate_value(path),
                path,
            )
        if kind == "string_pattern_mismatch":
            return Issue(
                "invalid_value",
                f"{self.where(path)}: {describe_value(value)} does not match the pattern "
                f"{context.get('pattern')}{_describe_field(walk.field_info)}",
                self.locate_value(path),
                path,
            )
        if kind.endswith("_type") or kind in _SHAPE_ERRORS:
            return self._wrong_type(path, walk.final, value, kind, walk.field_info)
        message = error["msg"]
        return Issue(
            "invalid_value",
            f"{self.where(path)}: {message[:1].lower()}{message[1:]}, got {describe_value(value)}",
            self.locate_value(path),
            path,
        )

    def _wrong_type(
        self,
        path: KeyPath,
        final: Any,
        value: Any,
        kind: str = "",
        field_info: FieldInfo | None = None,
    ) -> Issue:
        expected = "a whole number" if kind == "int_from_float" else describe_type(final)
        message = f"{self.where(path)}: expected {expected}, got {describe_value(value)}"
        if field_info is not None:
            message += _describe_field(field_info)
        core, _ = _unwrap(final) if final is not None else (None, None)
        if get_origin(core) is Literal and isinstance(value, str):
            words = [a for a in get_args(core) if isinstance(a, str)]
            close = difflib.get_close_matches(value, words, n=1)
            if close:
                message += f"; did you mean '{close[0]}'?"
        return Issue("wrong_type", message, self.locate_value(path), path)

    def _unknown_key(self, walk: _Walk) -> Issue:
        path = walk.path
        key, parent = str(path[-1]), path[:-1]
        valid = valid_keys(walk.container) if _is_model(walk.container) else []
        if not parent:
            valid += self.root_extra_keys
        message = f"unknown key '{key}' in {self.where(parent)}"
        close = difflib.get_close_matches(key, valid, n=1)
        if close:
            message += f"; did you mean '{close[0]}'? Valid keys: {', '.join(valid)}"
        elif valid:
            message += f"; valid keys: {', '.join(valid)}"
        else:
            message += "; remove it"
        return Issue("unknown_key", message, self.locate_key(path), path)

    def _missing(self, walk: _Walk) -> Issue:
        path = walk.path
        parent = path[:-1]
        if isinstance(path[-1], int):
            # A fixed-length list (a tuple) that is too short reports its first missing item.
            found = _value_at(self.data, parent)
            return Issue(
                "wrong_type",
                f"{self.where(parent)}: expected {describe_type(walk.container)}, got "
                f"{describe_value(found)}",
                self.locate_value(parent),
                parent,
            )
        return Issue(
            "missing_field",
            f"missing required key '{path[-1]}' in {self.where(parent)}"
            f"{_describe_field(walk.field_info)}",
            self.locate_key(parent),
            path,
        )

    def _unknown_condition(self, path: KeyPath, value: Any) -> Issue:
        valid = ", ".join(CONDITION_KEYS)
        where = self.where(path)
        if isinstance(value, dict) and len(value) == 1:
            key = str(next(iter(value)))
            message = f"unknown condition '{key}' in {where}"
            close = difflib.get_close_matches(key, CONDITION_KEYS, n=1)
            if close:
                message += f"; did you mean '{close[0]}'? Valid conditions: {valid}"
            else:
                message += f"; valid conditions: {valid}"
            return Issue("unknown_condition", message, self.locate_key((*path, key)), path)
        if isinstance(value, dict) and value:
            message = (
                f"{where}: a condition has exactly one key, but this one has {len(value)} "
                f"({', '.join(str(k) for k in value)}); to require several, list them under "
                "all: [...]"
            )
        else:
            message = (
                f"{where}: expected a condition (a mapping with one key, one of {valid}), "
                f"got {describe_value(value)}"
            )
        return Issue("unknown_condition", message, self.locate_value(path), path)

    def _value_error(self, path: KeyPath, value: Any, message: str) -> Issue:
        message = message.removeprefix("Value error, ").removeprefix("Assertion failed, ")
        location = self.locate_value(path)
        if isinstance(value, dict):
            # Point at the one key the validator's message names, if it names exactly one.
            named = [k for k in value if isinstance(k, str) and _names(message, k)]
            if len(named) == 1:
                location = self.locate_value((*path, named[0]))
            else:
                location = self.locate_key(path)
        return Issue("invalid_value", f"{self.where(path)}: {message}", location, path)

    def _length(self, walk: _Walk, value: Any, context: dict[str, Any], kind: str) -> Issue:
        path = walk.path
        core, _ = _unwrap(walk.final) if walk.final is not None else (None, None)
        if get_origin(core) is tuple:
            return self._wrong_type(path, walk.final, value)
        if kind == "too_short":
            bound, words = context.get("min_length"), "at least"
        else:
            bound, words = context.get("max_length"), "at most"
        noun = "item" if bound == 1 else "items"
        return Issue(
            "invalid_value",
            f"{self.where(path)}: needs {words} {bound} {noun}, got "
            f"{describe_value(value)}{_describe_field(walk.field_info)}",
            self.locate_value(path),
            path,
        )


def _names(message: str, key: str) -> bool:
    start = message.find(key)
    while start >= 0:
        before = message[start - 1] if start > 0 else " "
        end = start + len(key)
        after = message[end] if end < len(message) else " "
        if not (before.isalnum() or before == "_") and not (after.isalnum() or after == "_"):
            return True
        start = message.find(key, start + 1)
    return False


def issues_from_validation(
    error: ValidationError,
    model: type[BaseModel],
    data: Any,
    *,
    locate_value: Locator,
    locate_key: Locator,
    root_name: str,
    root_extra_keys: Sequence[str] = (),
) -> list[Issue]:
    """Every problem of one pydantic validation, as Issues located in the YAML.

    Args:
        error: What ``model.model_validate(data)`` raised.
        model: The model validated against.
        data: The validated data, as built from the YAML.
        locate_value: Finds where the value at a key path starts.
        locate_key: Finds where the key of a key path starts.
        root_name: How messages name the document, e.g. ``the task``.
        root_extra_keys: Top-level keys the loader accepts besides the model's (``extends``).

    Returns:
        One issue per problem, in pydantic's order.
    """
    problems = [_Problem(_walk(model, e["loc"]), e) for e in error.errors()]
    translator = _Translator(data, locate_value, locate_key, root_name, root_extra_keys)
    return [translator.issue(p) for p in _settle_unions(problems)]
