"""The shape of Drake model directives, checked before Drake reads them.

Drake's own reader refuses a misspelt key with a long trace of the C++ types it
was visiting, placed in the text it was handed (a rewritten copy), not in the
user's file. This module checks the same shape first and says what is wrong
where the user wrote it, with the keys that would be valid. The valid keys are
read from pydrake's own serialisable structs (their ``__fields__``), so the
check follows the installed Drake rather than a copy of its schema.

It also records where each name is written (models, frames, bodies, joints,
namespaces), so that a name Drake cannot find is reported where it is written.
"""

from __future__ import annotations

import difflib
import functools
import math
import re
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from numbers import Real
from typing import Any

from pydrake.common import schema
from pydrake.multibody import parsing

from mosaic_spec.errors import Issue, Location
from mosaic_spec.spec._drake_tags import TaggedMapping

__all__ = ["DirectiveShape", "Locate", "check_directives"]

Path = tuple[str | int, ...]
Locate = Callable[[Path], "Location | None"]

_REQUIRED: dict[str, tuple[str, ...]] = {
    "add_model": ("name", "file"),
    "add_model_instance": ("name",),
    "add_frame": ("name", "X_PF"),
    "add_weld": ("parent", "child"),
    "add_collision_filter_group": ("name",),
    "add_directives": ("file",),
}
"""The keys without which Drake cannot carry out a directive."""

_TRANSFORM_KEYS = ("X_PF", "X_PC")
_NAME_KEYS = ("name", "parent", "child", "base_frame", "model_namespace", "file")
"""The keys whose values are names (strings) that Drake looks up or defines."""
_NAMED_MAPS = ("default_free_body_pose", "default_joint_positions")
"""The mappings whose keys are names of a model's bodies or joints."""


@functools.cache
def _fields(struct: type) -> tuple[str, ...]:
    return tuple(f.name for f in struct.__fields__)  # type: ignore[attr-defined]


@functools.cache
def _directive_kinds() -> dict[str, tuple[str, ...] | None]:
    """Each directive the installed Drake declares, with its keys (None for one this module
    does not know the struct of: its keys are left to Drake)."""
    structs = {"add_model": parsing.AddModel, "add_model_instance": parsing.AddModelInstance,
               "add_frame": parsing.AddFrame, "add_weld": parsing.AddWeld,
               "add_collision_filter_group": parsing.AddCollisionFilterGroup,
               "add_directives": parsing.AddDirectives}
    return {kind: _fields(structs[kind]) if kind in structs else None
            for kind in _fields(parsing.ModelDirective)}


@functools.cache
def _rotation_tags() -> dict[str, tuple[str, ...]]:
    """``!Rpy`` and the other rotation variants, with their keys."""
    return {f"!{name}": _fields(getattr(schema.Rotation, name))
            for name in ("Identity", "Rpy", "AngleAxis", "Uniform")
            if hasattr(schema.Rotation, name)}


@dataclass
class DirectiveShape:
    """What the check found: the problems, and where each name is written (the first
    place, for a name written twice)."""

    issues: list[Issue] = field(default_factory=list)
    names_at: dict[str, Location] = field(default_factory=dict)


def _valid(word: str, valid: tuple[str, ...] | list[str]) -> str:
    close = difflib.get_close_matches(word, valid, n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    return f"{hint}valid: {', '.join(valid)}"


class _Checker:
    def __init__(self, locate: Locate) -> None:
        self.locate = locate
        self.shape = DirectiveShape()
        self.added: dict[str, Path] = {}   # model instances by name
        self.welded: dict[str, Path] = {}  # weld children by name

    def problem(self, path: Path, message: str) -> None:
        self.shape.issues.append(Issue("bad_directive", message, self.locate(path)))

    def keys(self, body: Any, path: Path, what: str, valid: tuple[str, ...]) -> bool:
        if not isinstance(body, dict):
            self.problem(path, f"{what} must be a mapping with keys {', '.join(valid)}")
            return False
        for key in body:
            if key not in valid:
                self.problem((*path, key), f"unknown key '{key}' in {what}; {_valid(key, valid)}")
        return True

    def directive(self, item: Any, path: Path) -> None:
        kinds = _directive_kinds()
        if not isinstance(item, dict) or len(item) != 1:
            self.problem(path, f"each directive is a mapping with one key: {', '.join(kinds)}")
            return
        [(kind, body)] = item.items()
        if kind not in kinds:
            self.problem((*path, kind), f"unknown directive '{kind}'; {_valid(kind, list(kinds))}")
            return
        where, valid = (*path, kind), kinds[kind]
        if valid is None:
            return
        if not self.keys(body, where, kind, valid):
            return
        for key in _REQUIRED.get(kind, ()):
            misspelt = difflib.get_close_matches(key, [k for k in body if k not in valid], n=1)
            if key in valid and key not in body and not misspelt:
                self.problem(where, f"{kind} needs '{key}'")
        if not self.names(body, where, kind):
            return
        self.once(kind, body, where)
        for key in _TRANSFORM_KEYS:
            if key in body:
                self.transform(body[key], (*where, key), f"{kind}.{key}")
        poses = body.get("default_free_body_pose")
        if poses is not None and not isinstance(poses, dict):
            self.problem((*where, "default_free_body_pose"), "default_free_body_pose maps "
                         "body names to poses ({base_link: {translation: [x, y, z]}})")
            return
        for name, pose in (poses or {}).items():
            self.transform(pose, (*where, "default_free_body_pose", name),
                           f"default_free_body_pose of '{name}'")
        if not self.joint_positions(body.get("default_joint_positions"),
                                    (*where, "default_joint_positions")):
            return
        model = body.get("name") if isinstance(body.get("name"), str) else ""
        for key in _NAMED_MAPS:
            for name in body.get(key) or {}:  # a body or joint of this model: scoped to it
                self.written(f"{model}::{name}" if model else str(name), (*where, key, name))

    def written(self, name: str, path: Path) -> None:
        self.shape.names_at.setdefault(name, self.locate(path) or Location(""))

    def names(self, body: dict[str, Any], path: Path, what: str) -> bool:
        """Record the names a directive writes; False (with a problem) for one that is no
        string, which Drake could not read."""
        ok = True
        for key in _NAME_KEYS:
            if key not in body:
                continue
            if not isinstance(body[key], str):
                self.problem((*path, key), f"{what}.{key} must be a string (a name or a file), "
                             f"not {type(body[key]).__name__}")
                ok = False
            elif key != "file":
                self.written(body[key], (*path, key))
        return ok

    def once(self, kind: str, body: dict[str, Any], path: Path) -> None:
        """A model added twice, or a body welded twice, in one file: said at the second."""
        seen, key, what, rule = (
            (self.added, "name", "a model instance named", "each needs a name of its own")
            if kind in ("add_model", "add_model_instance") else
            (self.welded, "child", "a weld of", "a body has one weld to its parent")
            if kind == "add_weld" else ({}, "", "", ""))
        name = body.get(key)
        if not isinstance(name, str):
            return
        if name in seen:
            first = self.locate(seen[name])
            at = f" (line {first.line})" if first is not None and first.line else ""
            self.problem((*path, key), f"{what} '{name}' is already in this file{at}: {rule}")
        else:
            seen[name] = (*path, key)

    def transform(self, value: Any, path: Path, what: str) -> None:
        if not self.keys(value, path, what, _fields(schema.Transform)):
            return
        if "base_frame" in value and isinstance(value["base_frame"], str):
            self.written(value["base_frame"], (*path, "base_frame"))
        translation = value.get("translation")
        if translation is not None and not _numbers(translation, 3):
            self.problem((*path, "translation"),
                         f"{what}.translation must be three numbers [x, y, z] in metres, "
                         "each finite")
        if "rotation" in value:
            self.rotation(value["rotation"], (*path, "rotation"), f"{what}.rotation")

    def rotation(self, value: Any, path: Path, what: str) -> None:
        tags = _rotation_tags()
        tag = value.tag if isinstance(value, TaggedMapping) else None
        if tag is None:
            self.problem(path, f"{what} needs Drake's tag for its kind, e.g. "
                         "!Rpy {deg: [roll, pitch, yaw]} or !AngleAxis {angle_deg: a, axis: "
                         f"[x, y, z]}}; tags: {', '.join(tags)}")
            return
        if tag not in tags:
            self.problem(path, f"unknown rotation tag '{tag}' in {what}; {_valid(tag, list(tags))}")
            return
        if self.keys(value, path, f"{what} ({tag})", tags[tag]):
            for key, size in (("deg", 3), ("axis", 3)):
                if key in value and not _numbers(value[key], size):
                    self.problem((*path, key), f"{what}.{key} must be {size} numbers, each finite")

    def joint_positions(self, value: Any, path: Path) -> bool:
        """Whether ``default_joint_positions`` is a mapping (its lists checked)."""
        if value is None:
            return True
        if not isinstance(value, dict):
            self.problem(path, "default_joint_positions maps joint names to lists of numbers")
            return False
        for joint, positions in value.items():
            if not _numbers(positions, None):
                self.problem((*path, joint), f"default_joint_positions of '{joint}' must be a "
                             "list of numbers (radians or metres), each finite")
        return True


def _numbers(value: Any, size: int | None) -> bool:
    """A list of ``size`` finite numbers (Drake takes a NaN, and the plant fails later)."""
    return (isinstance(value, list) and (size is None or len(value) == size)
            and all(isinstance(v, Real) and not isinstance(v, bool) and math.isfinite(v)
                    for v in value))


def check_directives(items: Any, locate: Locate) -> DirectiveShape:
    """Check a ``directives:`` list (plain Python values; tagged mappings as TaggedMapping).

    Args:
        items: The list.
        locate: Where the value at a path below the list was written.
    """
    checker = _Checker(locate)
    if not isinstance(items, list):
        checker.problem((), "directives must be a list of Drake model directives")
        return checker.shape
    for i, item in enumerate(items):
        checker.directive(item, (i,))
    return checker.shape


def _quoted(message: str) -> Iterator[str]:
    yield from message.split("'")[1::2]


_STATIC_WELD = "sdformat_model_static_world_welds_to_"


def explain_drake_error(message: str, names_at: dict[str, Location],
                        instances: Sequence[str] = ()) -> tuple[str, Location] | None:
    """A Drake error about a name the directives write, as (what is wrong, where it is).

    Drake quotes the name it could not find (or found twice). Of the places the directives
    write it, alone or as ``model::name``, the one in the model the message names is taken
    (Drake names it, or its index in ``instances``), else the last: Drake stops at the
    first failing directive, after the ones that named it well. Drake's lists of valid
    names cover every model instance; the one the name was scoped to is kept.
    """
    head = message.partition(" (valid names")[0]
    in_model = re.search(r"model instance (?:named )?'([^']+)'", head)
    index = re.search(r"model instance (\d+)\)", head)
    model = in_model.group(1) if in_model else (
        instances[int(index.group(1))] if index and int(index.group(1)) < len(instances)
        else None)
    for quoted in _quoted(head):
        static = quoted.startswith(_STATIC_WELD)
        wanted = quoted.removeprefix(_STATIC_WELD)
        named = [n for n in names_at if n == wanted or n.endswith(f"::{wanted}")
                 or n.startswith(f"{wanted}::")]
        if not named:
            continue
        scoped = [n for n in named if model is not None and n.startswith(f"{model}::")]
        name = (scoped or named)[-1]
        if static:
            return (f"'{name}' is <static> in its model file, so Drake welds it to the world "
                    "where the file puts it; remove this add_weld (or use a model that is not "
                    "static)", names_at[name])
        return _short(message, quoted, name), names_at[name]
    return None


def _listed(message: str, model: str) -> list[str]:
    """The names Drake lists as valid in one model instance (none of Drake's own)."""
    marker = f"valid names in model instance '{model}' are: "
    start = message.find(marker)
    if start < 0:
        return []
    listed = message[start + len(marker):].split(";")[0].rstrip(")").split(", ")
    return [v.strip() for v in listed if v.strip() and not v.strip().startswith("__")]


def _short(message: str, quoted: str, name: str) -> str:
    """Drake's message without its C++ function name, its lists of valid names cut to the
    model instance ``name`` is scoped to (the world's for an unscoped name), with a close
    match."""
    text = message.split(": ", 1)[1] if message.split(": ", 1)[0].endswith("()") else message
    head = text.partition(" (valid names")[0]
    if "Namespace" in head and "does not exist" in head:
        return (f"{head.rstrip('.')}: add '- add_model_instance: {{name: {quoted}}}' before the "
                "add_directives that uses it")
    model = name.rpartition("::")[0] if "::" in name else ""
    valid = (_listed(message, model) if model else
             _listed(message, "WorldModelInstance") + _listed(message, "DefaultModelInstance"))
    if not valid:
        return head.rstrip(".")
    where = f" in model '{model}'" if model else ""
    return f"no '{quoted}'{where}; {_valid(quoted, valid)}"
