"""``mosaic explain``: where a solve's skill calls went, read from its plan file.

:func:`explain_plan` reads a plan file's trace (:mod:`mosaic_spec.planners.trace`) and
sorts its calls by what they were spent on; the kinds and the calls that were not
traced add up to the solve's call count. :func:`render_explanation` writes it as
lines of text. Neither needs Drake: the trace is data.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mosaic_spec.errors import PlanFileError
from mosaic_spec.planners.trace import Spend, TracedCall, spending
from mosaic_spec.runtime.plan_file import PlanFile, load_plan

__all__ = ["Explanation", "explain_plan", "explain_record", "render_explanation"]


@dataclass
class Explanation:
    """A solve's calls by what they were spent on.

    Attributes:
        plan: The plan file.
        by_kind: Every call of the trace under its kind (every kind present, maybe empty).
        evaluations: The solve's call count, from its statistics.
    """

    plan: PlanFile
    by_kind: dict[Spend, list[TracedCall]]
    evaluations: int

    @property
    def untraced(self) -> int:
        """Calls counted but not in the trace (a solve a skill's crash stopped loses the
        result that stopped it)."""
        return self.evaluations - len(self.plan.trace) - self.plan.shortcut_calls

    def to_json(self) -> dict[str, Any]:
        """Counts per kind and the indices of the calls under each, for ``--json``."""
        return {"task": self.plan.task_name, "planner": self.plan.planner,
                "seed": self.plan.seed, "solved": self.plan.solved,
                "evaluations": self.evaluations, "untraced": self.untraced,
                "kinds": {kind.name.lower(): {"label": str(kind), "count": len(calls),
                                              "calls": [c.index for c in calls]}
                          for kind, calls in self.by_kind.items()}}

    def __str__(self) -> str:
        return "\n".join(render_explanation(self))


def explain_plan(path: Path) -> Explanation:
    """Sort the calls of a plan file's trace by what they were spent on.

    Raises:
        PlanFileError: If the file cannot be read, or holds no trace although the solve
            made calls (a file written before traces existed).
    """
    return explain_record(load_plan(path), str(path))


def explain_record(plan: PlanFile, source: str = "the plan") -> Explanation:
    """:func:`explain_plan` of a plan record in memory; ``source`` names it in errors.

    Raises:
        PlanFileError: If the record holds no trace although the solve made calls.
    """
    evaluations = int(plan.stats.get("evaluations", len(plan.trace)))
    if not plan.trace and evaluations:
        raise PlanFileError(f"{source}: the plan has no call trace ({evaluations} calls were "
                            "made); solve the task again to record one")
    return Explanation(plan, spending(plan.trace), evaluations)


def _boundaries(call: TracedCall) -> str:
    if call.purpose in ("connect", "revalidate"):
        made = f" = {call.node}" if call.node else ""
        return f"{call.source} -> {call.target}{made}"
    return call.node or ""


def _call_line(call: TracedCall) -> str:
    outcome = "ok" if call.ok else (call.reason or "failed")
    where = "" if call.xy_start is None else (
        f" at ({call.xy_start[0]:.2f}, {call.xy_start[1]:.2f})")
    what = call.purpose or call.role
    return (f"    #{call.index:<4} {call.skill:<12} {what:<10} {_boundaries(call):<22} "
            f"{outcome:<15} {call.wall_s:6.1f} s  {call.object or '-'}{where}")


def _by_skill(calls: list[TracedCall]) -> str:
    counts = Counter(c.skill for c in calls)
    return ", ".join(f"{skill} {n}" for skill, n in counts.most_common())


def _shortening(change: dict[str, Any]) -> str:
    steps = ", ".join(f"{i} ({s})" for i, s in zip(change.get("steps", []),
                                                     change.get("skills", []), strict=False))
    return (f"{change.get('kind')} of step(s) {steps}: cost {change.get('cost_before')} -> "
            f"{change.get('cost_after')}")


def render_explanation(explanation: Explanation, *, calls: bool = True) -> list[str]:
    """The explanation as lines of text: one count per kind, then each off-path call.

    Args:
        explanation: What :func:`explain_plan` returned.
        calls: Also list every call off the path under its kind.
    """
    plan, by_kind = explanation.plan, explanation.by_kind
    outcome = "solved" if plan.solved else f"not solved ({plan.message})"
    wall = plan.stats.get("wall_time_s")
    took = f" in {wall:.1f} s" if isinstance(wall, int | float) else ""
    lines = [f"{plan.task_name}, planner {plan.planner}, seed {plan.seed}: {outcome}, "
             f"{explanation.evaluations} calls{took}"]
    width = max(len(str(kind)) for kind in Spend)
    for kind, spent in by_kind.items():
        if spent or kind is Spend.ON_PATH:
            seconds = sum(c.wall_s for c in spent)
            lines.append(f"  {kind!s:<{width}} {len(spent):4d}  {seconds:7.1f} s  "
                         f"{_by_skill(spent)}")
    if plan.shortcut_calls:
        lines.append(f"  {'shortcut after the search':<{width}} {plan.shortcut_calls:4d}")
    if explanation.untraced:
        lines.append(f"  {'not traced':<{width}} {explanation.untraced:4d}")
    if plan.steps_found is not None and plan.solved:
        lines.append(f"plan: {len(plan.steps)} steps, {plan.steps_found} as found by the "
                     f"search" + ("" if plan.shortened else " (no shortcut verified)"))
        lines.extend(f"  removed: {_shortening(change)}" for change in plan.shortened)
    if calls:
        for kind, spent in by_kind.items():
            if kind is Spend.ON_PATH or not spent:
                continue
            lines.append(f"{kind} ({len(spent)}):")
            lines.extend(_call_line(c) for c in spent)
    return lines
