"""Translating pydantic's ``ValidationError`` into Issues that point into the YAML.

Each error's ``loc`` is first walked along the model's annotations
(:mod:`mosaic_spec.spec._annotations`) to find where it lands in the YAML;
smart unions are then settled to the member the author meant, and each
remaining problem becomes one :class:`~mosaic_spec.errors.Issue` whose message
shows the value and what was expected (:mod:`mosaic_spec.spec._describe`).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal, get_args, get_origin

from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo
from pydantic_core import ErrorDetails

from mosaic_spec.errors import Issue, Location
from mosaic_spec.spec._annotations import Walk, is_model, unwrap, valid_keys, walk_loc
from mosaic_spec.spec._describe import describe_field, describe_type, describe_value, value_at
from mosaic_spec.spec._yaml import KeyPath, dotted
from mosaic_spec.spec.conditions import CONDITION_KEYS

__all__ = ["Locator", "describe_value", "issues_from_validation", "valid_keys"]


Locator = Callable[[KeyPath], Location | None]
"""Finds the position of a key path (the longest known prefix)."""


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


_BOUNDS = {
    "greater_than": ("gt", "greater than"),
    "greater_than_equal": ("ge", "at least"),
    "less_than": ("lt", "less than"),
    "less_than_equal": ("le", "at most"),
}


@dataclass
class _Problem:
    walk: Walk
    error: ErrorDetails | None
    """The pydantic error; None for a union no member of which fits (see ``_settle_unions``)."""

    @property
    def kind(self) -> str:
        return self.error["type"] if self.error is not None else "union_mismatch"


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
            merged = _Problem(Walk(path=prefix, final=union), None)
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
        value = value_at(self.data, path)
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
                f"{describe_value(value)}{describe_field(walk.field_info)}",
                self.locate_value(path),
                path,
            )
        if kind == "string_pattern_mismatch":
            return Issue(
                "invalid_value",
                f"{self.where(path)}: {describe_value(value)} does not match the pattern "
                f"{context.get('pattern')}{describe_field(walk.field_info)}",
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
            message += describe_field(field_info)
        core, _ = unwrap(final) if final is not None else (None, None)
        if get_origin(core) is Literal and isinstance(value, str):
            words = [a for a in get_args(core) if isinstance(a, str)]
            close = difflib.get_close_matches(value, words, n=1)
            if close:
                message += f"; did you mean '{close[0]}'?"
        return Issue("wrong_type", message, self.locate_value(path), path)

    def _unknown_key(self, walk: Walk) -> Issue:
        path = walk.path
        key, parent = str(path[-1]), path[:-1]
        valid = valid_keys(walk.container) if is_model(walk.container) else []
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

    def _missing(self, walk: Walk) -> Issue:
        path = walk.path
        parent = path[:-1]
        if isinstance(path[-1], int):
            # A fixed-length list (a tuple) that is too short reports its first missing item.
            found = value_at(self.data, parent)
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
            f"{describe_field(walk.field_info)}",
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

    def _length(self, walk: Walk, value: Any, context: dict[str, Any], kind: str) -> Issue:
        path = walk.path
        core, _ = unwrap(walk.final) if walk.final is not None else (None, None)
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
            f"{describe_value(value)}{describe_field(walk.field_info)}",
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
    problems = [_Problem(walk_loc(model, e["loc"]), e) for e in error.errors()]
    translator = _Translator(data, locate_value, locate_key, root_name, root_extra_keys)
    return [translator.issue(p) for p in _settle_unions(problems)]
