"""Rendering task families (``.yaml.j2``) in a Jinja2 sandbox.

The environment is an ``ImmutableSandboxedEnvironment`` with ``StrictUndefined``
and no loader, so a template can neither include files nor reach Python
internals. Underscore attributes are rejected before anything is rendered;
the sandbox stops whatever slips past that at run time. ``trim_blocks`` and
``lstrip_blocks`` are on, so ``{% for %}`` lines leave no blank lines or stray
indentation in the YAML.
"""

from __future__ import annotations

import difflib
import logging
import re
import sys
import time
from collections.abc import Mapping
from typing import Any

from jinja2 import StrictUndefined, TemplateSyntaxError, UndefinedError, meta, nodes
from jinja2.exceptions import SecurityError
from jinja2.sandbox import ImmutableSandboxedEnvironment

from mosaic_spec.errors import Issue, Location, SpecError
from mosaic_spec.spec._yaml import parse_value
from mosaic_spec.spec._yaml_files import BYTES_ENV, max_bytes

_log = logging.getLogger(__name__)

MAX_RENDERED_CHARS = 10_000_000
"""The most characters a template may render to, whatever the YAML byte cap; the rendered
text is then held to that cap (``MOSAIC_MAX_YAML_BYTES``, 256 KiB), as a file is."""

MAX_RENDER_S = 5.0
"""Longest a template may render, seconds: loops that write nothing (nested ranges) are
held to it, as the character cap holds loops that write."""

_MAX_SEQUENCE = 1_000_000
_MAX_EXPONENT = 1_000
_TEMPLATE_FILENAME = "<template>"
_UNDEFINED_RE = re.compile(r"'([A-Za-z_][A-Za-z0-9_]*)' is undefined")


class _Undefined(StrictUndefined):
    """StrictUndefined that also fails as an index, so ``range(n)`` names a missing ``n``."""

    __slots__ = ()
    __index__ = StrictUndefined._fail_with_undefined_error


class _Environment(ImmutableSandboxedEnvironment):
    """The sandbox, also capping ``*`` and ``**`` so that ``'a' * 10**12`` cannot exhaust memory."""

    intercepted_binops = frozenset({"*", "**"})

    def call_binop(self, context: Any, operator: str, left: Any, right: Any) -> Any:
        if operator == "**":
            if (
                isinstance(right, int)
                and isinstance(left, int)
                and abs(left) > 1
                and right > _MAX_EXPONENT
            ):
                raise SecurityError(f"the power {left} ** {right} is too large to compute")
            return left**right
        for sequence, count in ((left, right), (right, left)):
            if (
                isinstance(sequence, str | list | tuple)
                and isinstance(count, int)
                and len(sequence) * count > _MAX_SEQUENCE
            ):
                raise SecurityError(
                    f"repeating a sequence {count} times makes more than {_MAX_SEQUENCE} items"
                )
        return left * right


def _deadline_tracer(file: str, deadline: float, compiled: list[Any]) -> Any:
    """A trace function that stops a template's own frames once ``deadline`` has passed
    (only the template's code is traced, so the cost stays in the template); the line is
    the template's, through ``compiled[0]`` (the Jinja template, once built)."""

    def local(frame: Any, event: str, arg: Any) -> Any:
        if time.monotonic() > deadline:
            line = compiled[0].get_corresponding_lineno(frame.f_lineno) if compiled else 0
            raise SpecError.single(
                "template_error", f"the template ran longer than {MAX_RENDER_S:g} s; a task "
                "renders in milliseconds, so check the loops", Location(file, line, 1))
        return local

    def tracer(frame: Any, event: str, arg: Any) -> Any:
        return local if frame.f_code.co_filename == _TEMPLATE_FILENAME else None

    return tracer


def _unsafe_names(template: nodes.Template) -> list[tuple[str, int]]:
    """Every underscore attribute the template names, with its line."""
    found: list[tuple[str, int]] = []
    for node in template.find_all((nodes.Getattr, nodes.Getitem, nodes.Filter)):
        name: object = None
        if isinstance(node, nodes.Getattr):
            name = node.attr
        elif isinstance(node, nodes.Getitem) and isinstance(node.arg, nodes.Const):
            name = node.arg.value
        elif isinstance(node, nodes.Filter) and node.name == "attr" and node.args:
            first = node.args[0]
            name = first.value if isinstance(first, nodes.Const) else None
        if isinstance(name, str) and name.startswith("_"):
            found.append((name, node.lineno))
    return found


def _column(source: str, line: int, needle: str) -> int:
    lines = source.splitlines()
    if 1 <= line <= len(lines):
        index = lines[line - 1].find(needle)
        if index >= 0:
            return index + 1
    return 1


def _template_line(error: BaseException) -> int:
    """The template line an exception was raised at; Jinja rewrites tracebacks to carry it."""
    line = 0
    trace = error.__traceback__
    while trace is not None:
        if trace.tb_frame.f_code.co_filename == _TEMPLATE_FILENAME:
            line = trace.tb_lineno
        trace = trace.tb_next
    return line


def _lines_may_differ(source: str, text: str) -> bool:
    """Whether a line of the rendered text can sit on another line than in the template."""
    return "{%" in source or "{#" in source or source.count("\n") != text.count("\n")


def render_template(source: str, file: str, variables: Mapping[str, str]) -> tuple[str, bool]:
    """Renders a task family template with ``--set`` variables.

    Args:
        source: The template text.
        file: The template's name, for locations.
        variables: ``name -> value`` as given with ``--set``; each is bound to the YAML value
            it spells (``"3"`` to 3, ``"[1, 2]"`` to a list), so ``{{ n * 2 }}`` and
            ``{% for s in sizes %}`` work.

    Returns:
        The rendered text, and whether its line numbers may differ from the template's.

    Raises:
        SpecError: ``template_syntax``, ``template_unsafe`` or ``template_error``.
    """
    environment = _Environment(
        undefined=_Undefined,
        autoescape=False,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    try:
        tree = environment.parse(source)
    except TemplateSyntaxError as error:
        raise SpecError.single(
            "template_syntax",
            f"template syntax error: {error.message}; check that every '{{{{' has its '}}}}' "
            "and every {% for %} or {% if %} its {% endfor %} or {% endif %}",
            Location(file, error.lineno or 0, 1),
        ) from error

    unsafe = _unsafe_names(tree)
    if unsafe:
        raise SpecError(
            issues=[
                Issue(
                    "template_unsafe",
                    f"the template reaches for the Python internal '{name}'; templates may use "
                    "only the --set variables, literals, filters and loops",
                    Location(file, line, _column(source, line, name)),
                )
                for name, line in unsafe
            ]
        )

    named = meta.find_undeclared_variables(tree)
    unused = sorted(set(variables) - named)
    if unused:
        _log.warning("%s does not use the --set variable(s) %s", file, ", ".join(unused))

    context = {name: parse_value(value) for name, value in variables.items()}
    previous = sys.gettrace()
    compiled: list[Any] = []
    sys.settrace(_deadline_tracer(file, time.monotonic() + MAX_RENDER_S, compiled))
    try:
        template = environment.from_string(tree)
        compiled.append(template)
        parts: list[str] = []
        size = 0
        limit = min(MAX_RENDERED_CHARS, max_bytes())
        for part in template.generate(context):
            size += len(part)
            if size > limit:
                raise SpecError.single(
                    "template_error",
                    f"the template renders to more than {limit} characters; a task is far "
                    f"smaller, so check the loops (set {BYTES_ENV} to raise the cap)",
                    Location(file),
                )
            parts.append(part)
    except SpecError:
        raise
    except SecurityError as error:
        line = _template_line(error)
        raise SpecError.single(
            "template_unsafe",
            f"the template did something the sandbox forbids ({error}); templates may use only "
            "the --set variables, literals, filters and loops",
            Location(file, line, 1),
        ) from error
    except UndefinedError as error:
        line = _template_line(error)
        match = _UNDEFINED_RE.fullmatch(str(error))
        if match:
            name = match.group(1)
            message = f"undefined template variable '{name}'; pass --set {name}=value"
            close = difflib.get_close_matches(name, list(variables), n=1)
            if close:
                message += f" (you passed --set {close[0]}; a misspelling?)"
        else:
            message = f"template error: {error}; use only names and keys that exist"
        raise SpecError.single("template_error", message, Location(file, line, 1)) from error
    except Exception as error:
        # A template is the task author's code: whatever it raises is a mistake in the task.
        line = _template_line(error)
        message = f"the template failed: {type(error).__name__}: {error}; fix the expression there"
        missing = sorted(named - set(variables) - set(environment.globals))
        if missing:
            message += f" (it names {', '.join(missing)}, which no --set gives)"
        raise SpecError.single("template_error", message, Location(file, line, 1)) from error
    finally:
        sys.settrace(previous)
    text = "".join(parts)
    return text, _lines_may_differ(source, text)
