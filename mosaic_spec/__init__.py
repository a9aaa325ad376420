"""mosaic-spec: long-horizon manipulation planning from typed YAML task specs, on Drake.

The Python API, as a notebook uses it::

    import mosaic_spec as ms

    task = ms.load_task("tasks/plate_transport.yaml")
    print(task.issues)                      # every problem mosaic validate finds, as data
    plan = ms.solve(task, seed=0, time_limit=60)
    print(plan.explain())                   # where the skill calls went
    plan.save("out/plan.json")
    plan.show(meshcat)                      # meshcat = pydrake.geometry.StartMeshcat()

Every name below is imported on first use, so that ``import mosaic_spec`` (and the
command line's ``--help``) does not pay for Drake. Mistakes raise the
:class:`MosaicError` hierarchy of :mod:`mosaic_spec.errors`, each located; outcomes (a
plan not found, a failed replay) are returned as data.
"""

from __future__ import annotations

import sys
import types
from typing import TYPE_CHECKING, Any

from mosaic_spec._lazy import lazy_getattr

if TYPE_CHECKING:
    from mosaic_spec._api._bench import BenchRow, BenchTable, bench
    from mosaic_spec._api._plan import Plan, PlanTrajectory
    from mosaic_spec._api._solve import solve
    from mosaic_spec._api._task import Task, load_task
    from mosaic_spec.errors import (
        CheckpointError,
        ConfigError,
        Issue,
        Location,
        MosaicError,
        PlanFileError,
        PluginError,
        SceneError,
        SpecError,
    )
    from mosaic_spec.planners.base import Progress, StopToken
    from mosaic_spec.runtime.explain import Explanation
    from mosaic_spec.runtime.plan_file import PlanStepRecord
    from mosaic_spec.verification import Verification

_HOMES = {
    "mosaic_spec._api._task": ("Task", "load_task"),
    "mosaic_spec._api._solve": ("solve",),
    "mosaic_spec._api._plan": ("Plan", "PlanTrajectory"),
    "mosaic_spec._api._bench": ("BenchRow", "BenchTable", "bench"),
    "mosaic_spec.errors": ("CheckpointError", "ConfigError", "Issue", "Location",
                           "MosaicError", "PlanFileError", "PluginError", "SceneError",
                           "SpecError"),
    "mosaic_spec.planners.base": ("Progress", "StopToken"),
    "mosaic_spec.runtime.explain": ("Explanation",),
    "mosaic_spec.runtime.plan_file": ("PlanStepRecord",),
    "mosaic_spec.verification": ("Verification",),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

__all__ = [
    "BenchRow",
    "BenchTable",
    "CheckpointError",
    "ConfigError",
    "Explanation",
    "Issue",
    "Location",
    "MosaicError",
    "Plan",
    "PlanFileError",
    "PlanStepRecord",
    "PlanTrajectory",
    "PluginError",
    "Progress",
    "SceneError",
    "SpecError",
    "StopToken",
    "Task",
    "Verification",
    "bench",
    "load_task",
    "solve",
]

__getattr__ = lazy_getattr(__name__, _HOME_OF)


def __dir__() -> list[str]:
    return sorted(__all__)


class _Package(types.ModuleType):
    """This package's module type: ``mosaic_spec.bench`` stays the API's function.

    Importing a submodule sets it as an attribute of its package, so once anything had
    imported the subpackage ``mosaic_spec.bench`` (the sweeps), ``ms.bench`` was that
    module, and ``ms.bench(...)`` raised "'module' object is not callable". The subpackage
    is still imported by its name (``sys.modules``, ``from mosaic_spec.bench import ...``);
    only the attribute is not set, so the name resolves through :func:`__getattr__`.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "bench" and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
