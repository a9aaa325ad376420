"""The implementation of the public API that ``mosaic_spec`` exports; import it from there.

* :mod:`~mosaic_spec._api._task`: :func:`load_task` and :class:`Task`;
* :mod:`~mosaic_spec._api._solve`: :func:`solve`;
* :mod:`~mosaic_spec._api._plan`: :class:`Plan` and :class:`PlanTrajectory`;
* :mod:`~mosaic_spec._api._bench`: :func:`bench`, :class:`BenchRow` and :class:`BenchTable`.

It sits after ``runtime``, ``bench`` and ``viz``, whose parts it joins, and before the
command line, which is a shell over it.
"""

from mosaic_spec._api._bench import BenchRow, BenchTable, bench
from mosaic_spec._api._plan import Plan, PlanTrajectory
from mosaic_spec._api._solve import solve
from mosaic_spec._api._task import Task, load_task

__all__ = ["BenchRow", "BenchTable", "Plan", "PlanTrajectory", "Task", "bench", "load_task",
           "solve"]
