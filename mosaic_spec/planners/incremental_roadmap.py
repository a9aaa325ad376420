"""Incremental MOSAIC-Roadmap: the roadmap of ``roadmap``, extended online in small batches.

The same roadmap as :mod:`mosaic_spec.planners.roadmap` (islands from generators,
k-nearest connections by connectors, exact re-runs, Dijkstra and end-to-end
replay), with two differences: a batch is small (``nodes_per_generator`` 1 by
default), and the roadmap is searched after every chunk of calls rather than once
a batch is fully connected, so a path is used as soon as it exists. There is
still no oracle: the order of work is the fixed sample-then-connect schedule.
"""

from __future__ import annotations

from typing import ClassVar

from pydantic import Field

from mosaic_spec.planners.base import PlannerOptions
from mosaic_spec.planners.roadmap import Roadmap, RoadmapOptions
from mosaic_spec.registry import PLANNERS

__all__ = ["IncrementalRoadmap", "IncrementalRoadmapOptions"]


class IncrementalRoadmapOptions(RoadmapOptions):
    """Options of the ``incremental_roadmap`` planner."""

    nodes_per_generator: int = Field(1, ge=1)
    """Islands each generator proposes per batch: one, so that the roadmap grows in small
    steps and is searched between them."""


@PLANNERS.register("incremental_roadmap")
class IncrementalRoadmap(Roadmap):
    """The roadmap extended online in small batches, searched after every chunk of calls."""

    Options: ClassVar[type[PlannerOptions]] = IncrementalRoadmapOptions
    online: ClassVar[bool] = True
