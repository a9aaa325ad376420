"""Safe YAML with positions.

PyYAML's ``SafeLoader`` only *composes* the node tree here; the values are
built by :class:`_Builder`, which records where every key and value starts,
rejects duplicate keys and non-standard tags, and caps the expanded size so
that an alias bomb fails fast.

One exception to "no tags": where Drake reads the YAML (below a task's
``scene.directives``, or a ``.dmd.yaml`` file's ``directives``) a mapping may carry a
local tag (``rotation: !Rpy {deg: [0, 0, 90]}``), because Drake's directives spell
their variants that way. Such a mapping is a :class:`TaggedMapping`, which
keeps the tag for the directives written out for Drake; it is data, and
nothing is constructed from it.

Plain scalars are resolved by the YAML 1.2 core schema, not PyYAML's YAML 1.1
rules: ``on``, ``yes`` and ``no`` stay strings (``{on: table}`` is a region,
not ``{True: table}``), ``2e-3`` is a number, and ``2024-01-01`` is a string.
Mapping keys are always strings, taken as written.
"""

from __future__ import annotations

import math
import os
import re
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec._drake_tags import TaggedMapping, drake_tag

KeyPath = tuple[str | int, ...]
"""A path of mapping keys and sequence indices from the document root."""

MAX_VALUES = 100_000
"""Most values one document may expand to by default; the largest shipped task has a few
hundred. ``MOSAIC_MAX_YAML_VALUES`` raises it."""

VALUES_ENV = "MOSAIC_MAX_YAML_VALUES"

MAX_DEPTH = 100
"""Deepest nesting of mappings and lists; conditions nest a handful of levels at most."""

PLAIN_YAML = "task files are plain YAML (mappings, lists, strings, numbers, booleans, null)"

_STD = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_STD + t for t in ("str", "int", "float", "bool", "null"))
_SEQ, _MAP = _STD + "seq", _STD + "map"
# Untagged plain scalars get this tag from the composer, so that the builder can tell them
# apart from explicitly tagged ones and resolve them by the core schema.
_PLAIN = "tag:mosaic-spec:plain"

_NULL_RE = re.compile(r"~|null|Null|NULL|")
_BOOL_TRUE_RE = re.compile(r"true|True|TRUE")
_BOOL_FALSE_RE = re.compile(r"false|False|FALSE")
_INT_RE = re.compile(r"[-+]?[0-9]+")
_OCT_RE = re.compile(r"0o[0-7]+")
_HEX_RE = re.compile(r"0x[0-9a-fA-F]+")
_FLOAT_RE = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
_INF_RE = re.compile(r"[-+]?\.(inf|Inf|INF)")
_NAN_RE = re.compile(r"\.(nan|NaN|NAN)")

# Hints for PyYAML's most common syntax problems, so that a message says what would be valid.
_SYNTAX_HINTS = {
    "mapping values are not allowed here": (
        "check the indentation, or quote a value that contains ': '"
    ),
    "found character '\\t' that cannot start any token": "indent with spaces, not tabs",
    "could not find expected ':'": "a key needs a ':' after it; check the indentation",
    "did not find expected key": "check that the keys of a mapping line up",
    "did not find expected node content": "a value is missing after '-' or ','",
    "found undefined alias": "define the anchor (&name) before the alias (*name) uses it",
    "expected a single document in the stream": "a task file holds one document; remove '---'",
    "found unexpected end of stream": "a quote or bracket is not closed",
    "expected ',' or ']', but got '<stream end>'": "close the list with ']'",
    "expected ',' or '}', but got '<stream end>'": "close the mapping with '}'",
}


def resolve_plain(text: str) -> Any:
    """The value of a plain (unquoted, untagged) scalar under the YAML 1.2 core schema.

    Args:
        text: The scalar as written.

    Returns:
        ``None``, a bool, an int, a float, or ``text`` itself.
    """
    if _NULL_RE.fullmatch(text):
        return None
    if _BOOL_TRUE_RE.fullmatch(text):
        return True
    if _BOOL_FALSE_RE.fullmatch(text):
        return False
    if _INT_RE.fullmatch(text):
        return int(text)
    if _OCT_RE.fullmatch(text):
        return int(text[2:], 8)
    if _HEX_RE.fullmatch(text):
        return int(text[2:], 16)
    if _FLOAT_RE.fullmatch(text):
        return float(text)
    if _INF_RE.fullmatch(text):
        return -math.inf if text.startswith("-") else math.inf
    if _NAN_RE.fullmatch(text):
        return math.nan
    return text


def short_tag(tag: str) -> str:
    """A tag as a person writes it: ``!!python/name:os.system`` rather than the full URI."""
    return "!!" + tag[len(_STD) :] if tag.startswith(_STD) else tag


class _Composer(yaml.SafeLoader):
    """SafeLoader that leaves plain scalars unresolved (tagged ``_PLAIN``) for the builder."""

    def resolve(self, kind: Any, value: Any, implicit: Any) -> Any:
        if kind is ScalarNode and implicit[0]:
            return _PLAIN
        return super().resolve(kind, value, implicit)


class _Abort(Exception):
    """Stops building at once; carries the one issue that makes going on pointless."""

    def __init__(self, issue: Issue) -> None:
        super().__init__(issue.message)
        self.issue = issue


def max_values() -> int:
    """The cap on the values of one document: ``MOSAIC_MAX_YAML_VALUES``, else MAX_VALUES."""
    text = os.environ.get(VALUES_ENV, "")
    return int(text) if text.isdigit() and int(text) > 0 else MAX_VALUES


class _Builder:
    """Builds plain Python values from a node tree and records every position."""

    def __init__(self, file: str, tags_below: KeyPath | None) -> None:
        self.file = file
        self.tags_below = tags_below
        self.max_values = max_values()
        self.values: dict[KeyPath, Location] = {}
        self.keys: dict[KeyPath, Location] = {}
        self.issues: list[Issue] = []
        self._count = 0
        self._seen: set[int] = set()
        self._aliased = False
        self._active: set[int] = set()

    def location(self, node: Node) -> Location:
        return Location(self.file, node.start_mark.line + 1, node.start_mark.column + 1)

    def build(self, node: Node, path: KeyPath, depth: int) -> Any:
        self._count += 1
        if id(node) in self._seen:
            self._aliased = True
        self._seen.add(id(node))
        if self._count > self.max_values:
            self._too_many(node, path)
        self.values[path] = self.location(node)
        if isinstance(node, ScalarNode):
            return self._scalar(node, path)
        if depth >= MAX_DEPTH:
            raise _Abort(
                Issue(
                    "too_deep",
                    f"the document nests more than {MAX_DEPTH} levels deep; "
                    "task files nest a few levels (flatten it)",
                    self.location(node),
                    path,
                )
            )
        if id(node) in self._active:
            raise _Abort(
                Issue(
                    "recursive_alias",
                    "this YAML alias refers to a node that contains it, so the value would be "
                    "infinite; an alias may only repeat a node defined outside itself",
                    self.location(node),
                    path,
                )
            )
        self._active.add(id(node))
        try:
            if isinstance(node, SequenceNode):
                if node.tag != _SEQ:
                    self._forbidden(node, path)
                    return None
                items = enumerate(node.value)
                return [self.build(item, (*path, i), depth + 1) for i, item in items]
            if isinstance(node, MappingNode):
                result: dict[str, Any] = {}
                if node.tag != _MAP:
                    if not drake_tag(node.tag, path, self.tags_below):
                        self._forbidden(node, path)
                        return None
                    result = TaggedMapping(node.tag)
                self._fill(node, path, depth, result)
                return result
        finally:
            self._active.discard(id(node))
        raise TypeError(f"unexpected YAML node {type(node).__name__}")  # pragma: no cover

    def _too_many(self, node: Node, path: KeyPath) -> None:
        top = path[:1]
        where = self.keys.get(top) or self.location(node)
        raise_cap = f"(set {VALUES_ENV} to raise the cap)"
        if self._aliased:
            raise _Abort(Issue(
                "alias_bomb", f"the document expands to more than {self.max_values} values "
                "through YAML aliases (an alias bomb?); a spec file needs far fewer, so repeat "
                f"less through *aliases {raise_cap}", where, top))
        raise _Abort(Issue(
            "too_large", f"the document holds more than {self.max_values} values; a spec "
            f"file needs far fewer {raise_cap}", where, top))

    def _forbidden(self, node: Node, path: KeyPath) -> None:
        self.issues.append(
            Issue(
                "forbidden_tag",
                f"YAML tag {short_tag(node.tag)} is not allowed; {PLAIN_YAML}",
                self.location(node),
                path,
            )
        )

    def _scalar(self, node: ScalarNode, path: KeyPath) -> Any:
        tag, text = node.tag, node.value
        if tag == _PLAIN:
            return resolve_plain(text)
        if tag == _STR:
            return text
        if tag in (_INT, _FLOAT, _BOOL, _NULL):
            value = resolve_plain(text)
            kind = tag[len(_STD) :]
            if kind == "float" and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            wanted = {"int": int, "float": float, "bool": bool, "null": type(None)}[kind]
            is_bool = isinstance(value, bool)
            if isinstance(value, wanted) and (kind == "bool" or not is_bool):
                return value
            self.issues.append(
                Issue(
                    "wrong_type",
                    f"{text!r} is not a valid !!{kind}; write the value without the tag, "
                    "or give one that fits it",
                    self.location(node),
                    path,
                )
            )
            return text
        self._forbidden(node, path)
        return None

    def _key(self, node: Node, path: KeyPath) -> str | None:
        if not isinstance(node, ScalarNode):
            self.issues.append(
                Issue(
                    "bad_key",
                    "a mapping key must be a name (a plain string), not a list or a mapping",
                    self.location(node),
                    path,
                )
            )
            return None
        if node.tag not in (_PLAIN, _STR, _INT, _FLOAT, _BOOL, _NULL):
            self._forbidden(node, path)
            return None
        return str(node.value)

    def _fill(self, node: MappingNode, path: KeyPath, depth: int, result: dict[str, Any]) -> None:
        """Adds the keys of ``node`` not yet in ``result``; explicit keys before merged ones."""
        first_line: dict[str, int] = {}
        merges: list[Node] = []
        for key_node, value_node in node.value:
            plain = isinstance(key_node, ScalarNode) and key_node.tag == _PLAIN
            if plain and key_node.value == "<<":
                merges.append(value_node)
                continue
            key = self._key(key_node, path)
            if key is None:
                continue
            key_location = self.location(key_node)
            if key in first_line:
                self.issues.append(
                    Issue(
                        "duplicate_key",
                        f"duplicate key '{key}' in {dotted(path)}; it is already given on line "
                        f"{first_line[key]}. Keep only one of them",
                        key_location,
                        (*path, key),
                    )
                )
                continue
            first_line[key] = key_location.line
            if key in result:
                continue
            self.keys[(*path, key)] = key_location
            result[key] = self.build(value_node, (*path, key), depth + 1)
        for merge in merges:
            sources = merge.value if isinstance(merge, SequenceNode) else [merge]
            for source in sources:
                if not isinstance(source, MappingNode) or source.tag != _MAP:
                    self.issues.append(
                        Issue(
                            "bad_merge",
                            "a merge key '<<' takes a mapping or a list of mappings "
                            "(usually *aliases of mappings)",
                            self.location(source),
                            path,
                        )
                    )
                    continue
                if id(source) in self._active:
                    raise _Abort(
                        Issue(
                            "recursive_alias",
                            "this merge key '<<' merges a mapping into itself; merge only "
                            "mappings defined outside it",
                            self.location(merge),
                            path,
                        )
                    )
                self._active.add(id(source))
                try:
                    self._fill(source, path, depth, result)
                finally:
                    self._active.discard(id(source))


def dotted(path: KeyPath, root: str = "the document") -> str:
    """A key path as people write it: ``goal.all[0].grasped``; ``root`` for the empty path."""
    if not path:
        return root
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _syntax_issue(error: yaml.YAMLError, file: str) -> Issue:
    mark = getattr(error, "problem_mark", None)
    problem = getattr(error, "problem", None) or str(error)
    context = getattr(error, "context", None)
    location = (
        Location(file, mark.line + 1, mark.column + 1) if mark is not None else Location(file)
    )
    message = f"YAML syntax error: {problem}"
    context_mark = getattr(error, "context_mark", None)
    if context and context_mark is not None and mark is not None and context_mark.line != mark.line:
        message += f" ({context} on line {context_mark.line + 1})"
    hint = _SYNTAX_HINTS.get(problem)
    if hint is None and isinstance(error, yaml.reader.ReaderError):
        hint = "a task file is UTF-8 text without control characters"
    message += f"; {hint}" if hint else "; check the indentation and the quoting"
    return Issue("yaml_syntax", message, location)


def parse_yaml(
    text: str, file: str, *, tags_below: KeyPath | None = ("scene", "directives")
) -> tuple[Any, dict[KeyPath, Location], dict[KeyPath, Location]]:
    """Parses one YAML document safely and records the position of every key and value.

    Args:
        text: The document.
        file: The name that locations carry.
        tags_below: Where Drake reads the values, so that a mapping may carry its local tag
            (``!Rpy``); None: nowhere.

    Returns:
        The value (``None`` for an empty document), the start of every value by key path,
        and the start of every mapping key by key path.

    Raises:
        SpecError: On a syntax error, a duplicate key, a non-standard tag, an alias bomb,
            or nesting too deep.
    """
    composer: _Composer | None = None
    try:  # the reader checks the characters as it is built: a NUL byte raises there
        composer = _Composer(text)
        node = composer.get_single_node()
    except yaml.YAMLError as error:
        raise SpecError(issues=[_syntax_issue(error, file)]) from error
    except RecursionError as error:
        raise SpecError.single(
            "too_deep",
            "the document nests too deep to read; task files nest a few levels (flatten it)",
            Location(file),
        ) from error
    finally:
        if composer is not None:
            composer.dispose()
    if node is None:
        return None, {}, {}
    builder = _Builder(file, tags_below)
    try:
        data = builder.build(node, (), 0)
    except _Abort as stop:
        raise SpecError(issues=[*builder.issues, stop.issue]) from None
    if builder.issues:
        raise SpecError(issues=builder.issues)
    return data, builder.values, builder.keys


def parse_scalar(text: str) -> Any:
    """A ``--set`` value as the YAML scalar it spells: ``3`` is 3, ``'007'`` is ``"007"``.

    Args:
        text: The value as given on the command line.

    Returns:
        The scalar, or ``text`` unchanged when it is empty or not a single scalar.
    """
    value = parse_value(text)
    return text if isinstance(value, dict | list) else value


def parse_value(text: str) -> Any:
    """A ``--set`` value as the YAML value it spells: scalars as :func:`parse_scalar`, and
    flow lists and mappings too (``[0.1, 0.2]``, ``{x: 1}``), so templates can loop over them.

    Args:
        text: The value as given on the command line (or by a ``--params`` file).

    Returns:
        The value, or ``text`` unchanged when it is empty or not one YAML value.
    """
    if not text.strip():
        return text
    try:
        value, _, _ = parse_yaml(text, "<--set>")
    except SpecError:
        return text
    return value
