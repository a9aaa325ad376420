"""One registry for everything a spec names by type: skills, planners and robots.

Built-in types are registered by their own modules; third-party packages add
theirs through one entry-point group per registry (``mosaic_spec.skills``,
``mosaic_spec.planners``, ``mosaic_spec.robots``). An entry point names the
object itself, or a module that registers on import::

    [project.entry-points."mosaic_spec.skills"]
    suction_pick = "my_pkg.declarations:SUCTION_PICK"   # a SkillDeclaration

A skill type is registered by its declaration only (a
``mosaic_spec.sdk.SkillDeclaration``, which this module re-exports), built-in or not:
its params model, roles and parameter space, and where its implementation lives.
Listing skills and validating a library read declarations only, so they import
neither pydrake nor torch; :meth:`Registry.get` imports the
implementation when a skill is built.

Loading never stops at a broken plug-in. Every failure (an import error, a name
that is already taken, an object of the wrong kind) is kept as a one-line
:class:`~mosaic_spec.errors.PluginError` in :attr:`Registry.errors`, which
``mosaic validate`` and ``mosaic skills list`` report; the built-ins and the
other plug-ins keep working. A name that is registered twice keeps its first
owner (the built-in) and the error names both.
"""

from __future__ import annotations

import difflib
import importlib
import types
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path
from typing import TYPE_CHECKING, Any, Generic, Protocol, TypeVar, runtime_checkable

from pydantic import BaseModel

from mosaic_spec._lazy import lazy_getattr
from mosaic_spec.errors import Location, PluginError

if TYPE_CHECKING:  # annotations only: the registry imports no skill and no planner
    from mosaic_spec.planners.base import Planner
    from mosaic_spec.sdk import Skill

__all__ = ["PLANNERS", "SKILLS", "Declaration", "Entry", "Registry",  # noqa: F822
           "SkillDeclaration", "builtin_origin", "plugin_errors", "skill_types"]

T = TypeVar("T")
D = TypeVar("D")

Declare = Callable[[str, object], tuple[Any, Any, "str | None"]]
"""Turns a registered object into ``(declaration, value or None, implementation reference)``."""


@runtime_checkable
class Declaration(Protocol):
    """What the registry reads of a skill type's declaration: the attributes of
    :class:`mosaic_spec.sdk.SkillDeclaration`, which lives in the face for skill authors
    (the registry sits below it, so it knows a declaration by its shape)."""

    @property
    def implementation(self) -> str:
        """``"module:Class"`` of the skill class."""

    @property
    def params(self) -> type[BaseModel]:
        """The ``Params`` model."""

    @property
    def roles(self) -> tuple[str, ...]:
        """The roles it supports."""

    @property
    def summary(self) -> str:
        """One line on what it does."""

    @property
    def theta_space(self) -> Callable[[Any], Mapping[str, Any]] | None:
        """Its parameter space for given params, or None."""

    @property
    def checkpoints(self) -> Callable[[Any], Mapping[str, str]] | None:
        """The files it loads for given params, by params key."""

    @property
    def check_checkpoint(self) -> str | None:
        """``"module:function"`` checking one such file."""

    @property
    def checkpoint_help(self) -> str:
        """How to make a good checkpoint."""

    @property
    def learning(self) -> str | None:
        """``"module:attr"`` of its learning pipeline."""


@dataclass
class Entry(Generic[T, D]):
    """One registered name.

    Attributes:
        name: The name a spec uses.
        origin: Who registered it: ``"mosaic_spec.skills.pick (built-in)"`` or the plug-in's
            distribution and entry point.
        declaration: What can be read without importing the implementation.
        implementation: ``"module:attr"`` still to import, or None once ``value`` is set.
        value: The registered object, once imported.
    """

    name: str
    origin: str
    declaration: D
    implementation: str | None
    value: T | None


def _plain(name: str, obj: object) -> tuple[Any, Any, str | None]:
    return obj, obj, None


def _import(reference: str) -> Any:
    module, _, attr = reference.partition(":")
    found: Any = importlib.import_module(module)
    for part in filter(None, attr.split(".")):
        found = getattr(found, part)
    return found


def _entry_point_location(ep: EntryPoint) -> Location | None:
    """Where an installed distribution declares an entry point: its ``entry_points.txt``."""
    dist = getattr(ep, "dist", None)
    files = [f for f in (dist.files or ()) if f.name == "entry_points.txt"] if dist else []
    if dist is None or not files:
        return None
    path = Path(str(dist.locate_file(files[0])))
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError:
        return Location(str(path))
    group_line = next((i for i, line in enumerate(lines) if line.strip() == f"[{ep.group}]"), -1)
    for number, line in enumerate(lines[group_line + 1:], start=group_line + 2):
        if line.split("=")[0].strip() == ep.name:
            return Location(str(path), number, 1)
    return Location(str(path))


def _describe_failure(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


_REGISTRIES: list[Registry[Any, Any]] = []
"""Every registry made, so that :func:`plugin_errors` reports all groups; a robots registry
is one ``ROBOTS = Registry("robot", "mosaic_spec.robots", (...))`` line wherever it lives."""


class Registry(Generic[T, D]):
    """Types by name, filled by built-in modules and one entry-point group on first use.

    Args:
        kind: What is registered ("skill", "planner", "robot"), for messages.
        group: The entry-point group third-party packages use.
        builtin_modules: Modules whose import registers the built-in types.
        declare: Turns a registered object into its declaration, value and implementation
            reference; raises ``PluginError`` for an object of the wrong kind. The object
            itself is all three when omitted.
    """

    def __init__(self, kind: str, group: str, builtin_modules: tuple[str, ...],
                 declare: Declare = _plain) -> None:
        self.kind = kind
        self.group = group
        self.builtin_modules = builtin_modules
        self._declare = declare
        self._entries: dict[str, Entry[T, D]] = {}
        self._errors: dict[str, PluginError] = {}
        self._failed: list[EntryPoint] = []
        self._loaded = False
        self._origin: str | None = None
        _REGISTRIES.append(self)

    # -- registering -----------------------------------------------------------------------

    def register(self, name: str) -> Callable[[Any], Any]:
        """Decorator registering a class (or object) under ``name`` (the YAML name)."""

        def decorate(obj: Any) -> Any:
            origin = self._origin or f"{getattr(obj, '__module__', '?')} (built-in)"
            self.add(name, obj, origin)
            return obj

        return decorate

    def add(self, name: str, obj: object, origin: str) -> None:
        """Register ``obj`` (a declaration or the implementation) under ``name``.

        Raises:
            PluginError: The name is taken by another object (naming both sources), or the
                object is not of this registry's kind.
        """
        declaration, value, implementation = self._declare(name, obj)
        existing = self._entries.get(name)
        if existing is None:
            self._entries[name] = Entry(name, origin, declaration, implementation, value)
            return
        if existing.declaration is declaration:
            return
        raise PluginError(f"{self.kind} type '{name}' is registered twice: by {existing.origin} "
                          f"and by {origin}; the first is kept, so rename the other or "
                          "uninstall one of them", code="duplicate_plugin")

    @contextmanager
    def registered(self, name: str, obj: object, origin: str) -> Iterator[None]:
        """``obj`` registered under ``name`` for the duration of a ``with`` block (a test's
        own plug-in), so that it never leaks into listings and references made later."""
        self.add(name, obj, origin)
        try:
            yield
        finally:
            self._entries.pop(name, None)

    @contextmanager
    def _registering_as(self, origin: str) -> Iterator[None]:
        previous, self._origin = self._origin, origin
        try:
            yield
        finally:
            self._origin = previous

    # -- loading ---------------------------------------------------------------------------

    def _load(self) -> None:
        if self._loaded:
            return
        # A built-in that fails to import is a broken installation: raise, and because
        # nothing is marked loaded, the next call tries again.
        for module in self.builtin_modules:
            importlib.import_module(module)
        for ep in entry_points(group=self.group):
            self._load_entry_point(ep)
        self._loaded = True

    def _load_entry_point(self, ep: EntryPoint) -> None:
        dist = getattr(ep, "dist", None)
        source = f"{dist.name} {dist.version}" if dist is not None else "an unknown package"
        origin = f"{source} (entry point {ep.name} = {ep.value})"
        self._errors.pop(origin, None)
        try:
            with self._registering_as(origin):
                obj = ep.load()
                if not isinstance(obj, types.ModuleType):  # a module registers on import
                    self.add(ep.name, obj, origin)
        except PluginError as exc:
            self._errors[origin] = PluginError(exc.message, code=exc.code,
                                               location=_entry_point_location(ep))
        except Exception as exc:  # a broken plug-in must not break the built-ins
            self._failed.append(ep)
            self._errors[origin] = PluginError(
                f"the {self.kind} plug-in {origin} of group {self.group} failed to load: "
                f"{_describe_failure(exc)}; fix it or uninstall {source.split()[0]}",
                code="broken_plugin", location=_entry_point_location(ep))

    def _retry_failed(self) -> None:
        """Try the plug-ins that failed to import again (something may have been installed)."""
        failed, self._failed = self._failed, []
        for ep in failed:
            self._load_entry_point(ep)

    @property
    def errors(self) -> tuple[PluginError, ...]:
        """Every plug-in of this group that failed to load or clashed, one error each."""
        self._load()
        return tuple(self._errors.values())

    # -- looking up ------------------------------------------------------------------------

    def names(self) -> list[str]:
        """Every registered name, sorted."""
        self._load()
        return sorted(self._entries)

    def entry(self, name: str) -> Entry[T, D]:
        """The entry of ``name``, without importing its implementation.

        Raises:
            PluginError: Naming the valid types, with a did-you-mean, and the plug-ins that
                failed to load.
        """
        self._load()
        if name not in self._entries and self._failed:
            self._retry_failed()
        try:
            return self._entries[name]
        except KeyError:
            raise PluginError(self.unknown_message(name), code=f"unknown_{self.kind}") from None

    def builtin(self, name: str) -> D:
        """A built-in type's declaration, loading no plug-in: what a plug-in's own module may
        ask for while it is being loaded (to extend a built-in's params).

        Raises:
            PluginError: ``name`` is not a built-in type (naming the built-ins).
        """
        for module in self.builtin_modules:
            importlib.import_module(module)
        entry = self._entries.get(name)
        if entry is None or not entry.origin.endswith("(built-in)"):
            names = sorted(n for n, e in self._entries.items() if e.origin.endswith("(built-in)"))
            raise PluginError(f"'{name}' is not a built-in {self.kind} type; built-ins: "
                              f"{', '.join(names)}", code=f"unknown_{self.kind}")
        return entry.declaration

    def declaration(self, name: str) -> D:
        """What ``name`` declares (for skills: params, roles, parameter space), light."""
        return self.entry(name).declaration

    def get(self, name: str) -> T:
        """The object registered under ``name``, its implementation imported if need be.

        Raises:
            PluginError: Unknown name, or the implementation does not import.
        """
        entry = self.entry(name)
        if entry.value is None and entry.implementation is not None:
            reference = entry.implementation
            try:
                with self._registering_as(entry.origin):
                    obj = _import(reference)
            except Exception as exc:
                raise PluginError(f"{self.kind} type '{name}' of {entry.origin}: its "
                                  f"implementation {reference} failed to import: "
                                  f"{_describe_failure(exc)}", code="broken_plugin") from exc
            entry.value, entry.implementation = obj, None
        assert entry.value is not None
        return entry.value

    def unknown_message(self, name: str) -> str:
        """The message for an unknown name: did-you-mean, the valid names, broken plug-ins."""
        self._load()
        close = difflib.get_close_matches(name, list(self._entries), n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        message = (f"unknown {self.kind} type '{name}'{hint}; registered {self.kind} types: "
                   f"{', '.join(sorted(self._entries)) or '(none)'} (a plug-in's type is "
                   f"there once its package is installed and names it under "
                   f"[project.entry-points.\"{self.group}\"] in its pyproject.toml; an "
                   "entry point added later needs the package installed again)")
        if self._errors:
            message += (f" ({len(self._errors)} plug-in(s) of {self.group} failed to load and "
                        f"may be the one: {'; '.join(e.message for e in self._errors.values())})")
        return message

    def origin(self, name: str) -> str:
        """The module or entry point that registered ``name``."""
        return self.entry(name).origin


def _declare_skill(name: str, obj: object) -> tuple[Any, Any, str | None]:
    """A skill type is its declaration (a ``mosaic_spec.sdk.SkillDeclaration``), and
    nothing else."""
    if isinstance(obj, Declaration) and not isinstance(obj, type):
        return obj, None, obj.implementation
    raise PluginError(f"skill type '{name}' is {obj!r}, not a SkillDeclaration; declare it "
                      "with mosaic_spec.sdk.SkillDeclaration('my_pkg.module:MySkill', "
                      "MyParams, roles, summary) and point the entry point at that",
                      code="bad_plugin")


def _declare_class(name: str, obj: object) -> tuple[Any, Any, str | None]:
    if not isinstance(obj, type):
        raise PluginError(f"'{name}' is {obj!r}, not a class", code="bad_plugin")
    return obj, obj, None


SKILLS: Registry[type[Skill[Any]], Declaration] = Registry(
    "skill", "mosaic_spec.skills", ("mosaic_spec.skills.declarations",), _declare_skill)
"""Skill types, by the name a library's ``type:`` uses."""

PLANNERS: Registry[type[Planner[Any]], type[Planner[Any]]] = Registry(
    "planner", "mosaic_spec.planners",
    ("mosaic_spec.planners.mosaic", "mosaic_spec.planners.roadmap",
     "mosaic_spec.planners.incremental_roadmap", "mosaic_spec.planners.options",
     "mosaic_spec.planners.cem"),
    _declare_class,
)
"""Planner types, by the name ``planner.algorithm`` uses."""


def plugin_errors() -> list[PluginError]:
    """The load errors of every registry's plug-ins (each registry loads if it has not)."""
    return [error for registry in _REGISTRIES for error in registry.errors]


def builtin_origin(declaration: Declaration) -> str:
    """The origin shown for a built-in declaration: its implementation's module."""
    return f"{declaration.implementation.partition(':')[0]} (built-in)"


def skill_types() -> list[dict[str, Any]]:
    """Every registered skill type, sorted: its ``type``, ``roles``, ``origin`` (the module or
    entry point that registered it) and ``summary``; read from declarations, so no skill is
    imported.
    """
    rows: list[dict[str, Any]] = []
    for name in SKILLS.names():
        entry = SKILLS.entry(name)
        rows.append({"type": name, "roles": list(entry.declaration.roles),
                     "origin": entry.origin, "summary": entry.declaration.summary})
    return rows


__getattr__ = lazy_getattr(__name__, {"SkillDeclaration": "mosaic_spec.sdk._declaration"})
"""``SkillDeclaration`` lives in the face (``mosaic_spec.sdk``); the registry re-exports it
on first use, since the face sits above the registry."""
