"""MOSAIC: the mosaic graph, its oracle, and the planner that grows it."""

from mosaic_spec.planners.mosaic.graph import GOAL, START, MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Oracle, ucb_score
from mosaic_spec.planners.mosaic.planner import Mosaic, MosaicOptions

__all__ = ["GOAL", "START", "Mosaic", "MosaicGraph", "MosaicOptions", "Oracle", "ucb_score"]
