"""One registry for everything a spec names by type: skills and planners.

Built-in types register with a decorator when their module is imported;
third-party packages add theirs through the entry-point groups
``mosaic_spec.skills`` and ``mosaic_spec.planners``. An entry point names a
module (or a callable) that registers on import, or the class itself, e.g.::

    [project.entry-points."mosaic_spec.skills"]
    suction_pick = "my_pkg.suction:SuctionPick"
"""

from __future__ import annotations

import difflib
import importlib
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any, Generic, TypeVar

from mosaic_spec.errors import PluginError

if TYPE_CHECKING:  # annotations only: the registry imports no skill and no planner
    from mosaic_spec.planners.base import Planner
    from mosaic_spec.skills.base import Skill

__all__ = ["PLANNERS", "SKILLS", "Registry", "skill_types"]

_log = logging.getLogger(__name__)

T = TypeVar("T")


@dataclass
class Registry(Generic[T]):
    """Types by name, filled by built-in modules and entry points on first use.

    Attributes:
        kind: What is registered ("skill", "planner"), for messages.
        group: The entry-point group third-party packages use.
        builtin_modules: Modules whose import registers the built-in types.
    """

    kind: str
    group: str
    builtin_modules: tuple[str, ...]
    _types: dict[str, type[T]] = field(default_factory=dict)
    _origin: dict[str, str] = field(default_factory=dict)
    _loaded: bool = False

    def register(self, name: str) -> Callable[[type[T]], type[T]]:
        """Class decorator registering a type under ``name`` (the YAML ``type:`` value)."""

        def decorate(cls: type[T]) -> type[T]:
            existing = self._types.get(name)
            if existing is not None and existing is not cls:
                raise PluginError(f"{self.kind} type '{name}' is registered twice: by "
                                  f"{self._origin[name]} and by {cls.__module__}")
            self._types[name] = cls
            self._origin[name] = cls.__module__
            return cls

        return decorate

    def _load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        for module in self.builtin_modules:
            importlib.import_module(module)
        for ep in entry_points(group=self.group):
            try:
                obj = ep.load()
            except Exception as exc:  # a broken plug-in must not break the built-ins
                raise PluginError(f"entry point '{ep.name}' ({ep.value}) of group "
                                  f"{self.group} failed to load: {exc}") from exc
            if isinstance(obj, type) and ep.name not in self._types:
                self.register(ep.name)(obj)
            self._origin.setdefault(ep.name, ep.value)

    def names(self) -> list[str]:
        """Every registered name, sorted."""
        self._load()
        return sorted(self._types)

    def get(self, name: str) -> type[T]:
        """The type registered under ``name``.

        Raises:
            PluginError: Naming the valid types, with a did-you-mean.
        """
        self._load()
        try:
            return self._types[name]
        except KeyError:
            raise PluginError(self.unknown_message(name)) from None

    def unknown_message(self, name: str) -> str:
        """The message for an unknown name: did-you-mean and the valid names."""
        self._load()
        close = difflib.get_close_matches(name, list(self._types), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        return (f"unknown {self.kind} type '{name}'{hint} Registered {self.kind} types: "
                f"{', '.join(sorted(self._types)) or '(none)'}")

    def origin(self, name: str) -> str:
        """The module or entry point that registered ``name``."""
        self._load()
        return self._origin[name]


SKILLS: Registry[Skill[Any]] = Registry(
    "skill", "mosaic_spec.skills",
    ("mosaic_spec.skills.pick", "mosaic_spec.skills.transport", "mosaic_spec.skills.rearrange",
     "mosaic_spec.skills.push"),
)
"""Skill types, by the name a library's ``type:`` uses."""

PLANNERS: Registry[Planner[Any]] = Registry(
    "planner", "mosaic_spec.planners",
    ("mosaic_spec.planners.mosaic", "mosaic_spec.planners.roadmap",
     "mosaic_spec.planners.incremental_roadmap", "mosaic_spec.planners.options",
     "mosaic_spec.planners.cem"),
)
"""Planner types, by the name ``planner.algorithm`` uses."""


def skill_types() -> list[dict[str, Any]]:
    """Every registered skill type, sorted: its ``type``, ``roles``, ``origin`` (the module or
    entry point that registered it) and ``summary`` (its docstring's first line).

    Raises:
        PluginError: If a plug-in fails to load.
    """
    rows: list[dict[str, Any]] = []
    for name in SKILLS.names():
        cls = SKILLS.get(name)
        rows.append({"type": name, "roles": list(cls.supported_roles),
                     "origin": SKILLS.origin(name),
                     "summary": ((cls.__doc__ or "").strip().splitlines() or [""])[0]})
    return rows
