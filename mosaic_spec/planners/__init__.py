"""Planners: algorithms that decide which skill calls to make, over a typed boundary.

A planner sees a :class:`Problem` (start, goal, skills with their roles, prechecks
and parameter spaces) and an :class:`Evaluator` (runs calls, replays chains); it
never runs a skill or Drake itself. Every planner grows the same exact
:class:`SkillGraph` (or, for the chain-based baselines, exact chains of results)
under the same :class:`Clock`. Planners register by name in
``mosaic_spec.registry.PLANNERS``: ``mosaic``, ``roadmap``, ``incremental_roadmap``,
``options`` and ``cem``.
"""

from mosaic_spec.planners.base import (
    Budget,
    Evaluator,
    Planner,
    PlannerOptions,
    PlannerSkill,
    PlanResult,
    PlanStep,
    Problem,
    Progress,
    ProgressCallback,
    SkillCall,
)
from mosaic_spec.planners.budget import Clock, finish
from mosaic_spec.planners.graph import GOAL, START, GraphEdge, GraphNode, SkillGraph, same_state
from mosaic_spec.planners.stats import SkillStats, Stats

__all__ = [
    "GOAL",
    "START",
    "Budget",
    "Clock",
    "Evaluator",
    "GraphEdge",
    "GraphNode",
    "PlanResult",
    "PlanStep",
    "Planner",
    "PlannerOptions",
    "PlannerSkill",
    "Problem",
    "Progress",
    "ProgressCallback",
    "SkillCall",
    "SkillGraph",
    "SkillStats",
    "Stats",
    "finish",
    "same_state",
]
