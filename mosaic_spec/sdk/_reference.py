"""The skill authors' reference (docs/sdk-reference.md), written from the face itself.

Every name ``mosaic_spec.sdk`` exports, with its signature and its docstring, and for a
class the public methods, properties and fields it defines (not those it inherits from
pydantic or Python). The page is generated so that it cannot drift from the code: a test
renders it again and compares it with the committed file::

    python -m mosaic_spec.sdk._reference docs/sdk-reference.md
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import sys
import types
import typing
from pathlib import Path
from typing import Any

__all__ = ["render_sdk_reference"]

# Drake's own classes, re-exported for convenience: Drake documents them.
_DRAKE_CLASSES = {"RigidTransform", "RotationMatrix"}
# pydantic's own function, re-exported so that params models need one import.
_THIRD_PARTY = {"Field": "pydantic's `Field`, re-exported so that a params model needs no "
                         "second import."}
_ROLE = re.compile(r":(?:class|func|meth|attr|data|mod|exc|obj):`~?([^`]+)`")

_INTRO = """# The skill SDK: reference

Every name of `mosaic_spec.sdk`, the one module a skill library imports
(docs/writing-a-skill.md is the tutorial). Generated from the code by
`python -m mosaic_spec.sdk._reference docs/sdk-reference.md`; a test checks that this page
is current. Units are SI throughout: metres, radians, seconds, kilograms, newtons.
"""


_SECTION = re.compile(r"^(Args|Arguments|Attributes|Returns|Raises|Yields|Example|Examples):$")
_ENTRY = re.compile(r"^ {4}(\*{0,2}[\w.]+(?: \([^)]*\))?):(?: (.*))?$")


def _doc(obj: object) -> str:
    """A docstring as Markdown: Sphinx roles and RST literals become code spans, and the
    Google-style sections (``Args:``, ``Returns:``...) become lists."""
    text = inspect.getdoc(obj) or ""
    text = _ROLE.sub(lambda m: f"``{m.group(1).split('.')[-1]}``", text)
    out: list[str] = []
    in_section = False
    for line in text.splitlines():
        if _SECTION.match(line):
            out += [f"**{line[:-1]}:**", ""]
            in_section = True
            continue
        if in_section and line.startswith("    "):
            entry = _ENTRY.match(line)
            if entry is not None:
                out.append(f"- `{entry.group(1)}`: {entry.group(2) or ''}".rstrip())
            elif out and out[-1].startswith("- "):
                out[-1] += " " + line.strip()
            else:
                out.append(f"- {line.strip()}")
            continue
        in_section = False  # an unindented line ends the section
        out.append(line)
    return re.sub(r"``([^`]+)``", r"`\1`", "\n".join(out)).strip()


def _signature(name: str, obj: Any) -> str:
    try:
        return f"{name}{inspect.signature(obj)}"
    except (TypeError, ValueError):
        return name


def _own_members(cls: type) -> list[tuple[str, Any]]:
    """Public methods and properties ``cls`` (or a base of ours) defines, in source order."""
    seen: dict[str, Any] = {}
    for base in reversed(cls.__mro__):
        if not base.__module__.startswith("mosaic_spec"):
            continue
        for name, value in vars(base).items():
            if name.startswith("_") or name in ("model_config", "model_fields"):
                continue
            if isinstance(value, (staticmethod, classmethod)):
                value = value.__func__
            if callable(value) or isinstance(value, property):
                seen[name] = value
    return list(seen.items())


def _fields(cls: type) -> list[tuple[str, str, str]]:
    """(name, type, doc) of a pydantic model's or a dataclass's fields."""
    model_fields = getattr(cls, "model_fields", None)
    if isinstance(model_fields, dict) and model_fields:
        return [(name, _annotation(f.annotation), (f.description or "").strip())
                for name, f in model_fields.items()]
    if dataclasses.is_dataclass(cls):
        try:
            hints = typing.get_type_hints(cls)
        except (NameError, TypeError):
            hints = {}
        return [(f.name, _annotation(hints.get(f.name, f.type)), "")
                for f in dataclasses.fields(cls) if not f.name.startswith("_")]
    return []


def _annotation(annotation: object) -> str:
    """A type as a reader needs it: a ``Literal``'s values spelt out (the rules of a
    ``SceneRef``, a ``Reason``'s roles), module prefixes dropped."""
    if isinstance(annotation, str):
        return annotation
    if typing.get_origin(annotation) is typing.Literal:
        return " | ".join(repr(v) for v in typing.get_args(annotation))
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return " | ".join(_annotation(a) for a in typing.get_args(annotation))
    if annotation is type(None):
        return "None"
    if isinstance(annotation, type) and not typing.get_args(annotation):
        return annotation.__name__
    return re.sub(r"\b(?:typing|numpy|mosaic_spec(?:\.\w+)*)\.", "", repr(annotation))


def _class_section(name: str, cls: type) -> list[str]:
    out = [f"### `{name}`", "", f"`{_signature(name, cls)}`", "", _doc(cls), ""]
    fields = _fields(cls)
    if fields:
        out += ["| field | type | |", "|---|---|---|"]
        # A pipe inside a table cell ends the cell, code span or not: escaped.
        out += [f"| `{n}` | `{t.replace('|', chr(92) + '|')}` | {d.replace(chr(10), ' ')} |"
                for n, t, d in fields]
        out.append("")
    members = _own_members(cls)
    if members:
        out += ["Methods and properties:", ""]
    for member, value in members:
        if isinstance(value, property):
            out += [f"- **`{member}`** (property): {_first_paragraph(value)}"]
        else:
            out += [f"- **`{_signature(member, value)}`**: {_first_paragraph(value)}"]
    if out[-1] != "":
        out.append("")
    return out


def _first_paragraph(obj: object) -> str:
    return _doc(obj).split("\n\n")[0].replace("\n", " ") or "(undocumented)"


def _section(name: str, obj: Any) -> list[str]:
    if name in _DRAKE_CLASSES:
        return [f"### `{name}`", "", f"Drake's `pydrake.math.{name}`, re-exported (imported "
                "on first use).", ""]
    if name in _THIRD_PARTY:
        return [f"### `{name}`", "", _THIRD_PARTY[name], ""]
    if inspect.isclass(obj) and not isinstance(obj, type(int | str)):
        return _class_section(name, obj)
    if inspect.isfunction(obj):
        return [f"### `{name}`", "", f"`{_signature(name, obj)}`", "", _doc(obj), ""]
    # A type alias (Theta, Target, Role, Step): its definition.
    return [f"### `{name}`", "", f"A type: `{_annotation(obj)}`.", ""]


def render_sdk_reference() -> str:
    """The whole page."""
    import mosaic_spec.sdk as sdk

    lines = [_INTRO, "## Contents", "",
             ", ".join(f"[`{n}`](#{n.lower()})" for n in sdk.__all__), "", "## Names", ""]
    for name in sdk.__all__:
        lines += _section(name, getattr(sdk, name))
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m mosaic_spec.sdk._reference OUT.md", file=sys.stderr)
        return 2
    Path(argv[0]).write_text(render_sdk_reference(), encoding="utf-8")
    print(f"wrote {argv[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
