"""MOSAIC: the mosaic graph, its oracle, and the planner that grows it."""

from mosaic_spec.planners.mosaic.graph import MosaicGraph
from mosaic_spec.planners.mosaic.oracle import Oracle, OracleConfig, ucb_score
from mosaic_spec.planners.mosaic.planner import Mosaic, MosaicOptions

__all__ = ["Mosaic", "MosaicGraph", "MosaicOptions", "Oracle", "OracleConfig", "ucb_score"]
