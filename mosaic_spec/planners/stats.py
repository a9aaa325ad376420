"""What a solve spent: skill calls per skill, their failure reasons, and the wall time split."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

from mosaic_spec.results import SkillResult

__all__ = ["SkillStats", "Stats"]


@dataclass
class SkillStats:
    """Per-skill counters."""

    calls: int = 0
    successes: int = 0
    reasons: Counter[str] = field(default_factory=Counter)
    solve_time_s: float = 0.0
    sim_time_s: float = 0.0
    simulated_s: float = 0.0

    @property
    def success_rate(self) -> float:
        """Successes per call (0 before the first call)."""
        return self.successes / self.calls if self.calls else 0.0

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {"calls": self.calls, "successes": self.successes,
                "failure_reasons": dict(self.reasons),
                "solve_time_s": round(self.solve_time_s, 3),
                "sim_time_s": round(self.sim_time_s, 3),
                "simulated_s": round(self.simulated_s, 3)}


@dataclass
class Stats:
    """What a solve spent, per skill, and the wall time split."""

    per_skill: dict[str, SkillStats] = field(default_factory=dict)
    wall_time_s: float = 0.0
    evaluation_wall_s: float = 0.0
    verifications: int = 0
    verification_failures: list[str] = field(default_factory=list)

    @property
    def evaluations(self) -> int:
        """Skill calls made."""
        return sum(s.calls for s in self.per_skill.values())

    @property
    def search_time_s(self) -> float:
        """Wall time outside skill evaluation (oracle, graph search, bookkeeping)."""
        return max(0.0, self.wall_time_s - self.evaluation_wall_s)

    def record(self, result: SkillResult) -> None:
        """Count one result."""
        stats = self.per_skill.setdefault(result.skill, SkillStats())
        stats.calls += 1
        stats.successes += int(result.ok)
        if not result.ok:
            stats.reasons[str(result.reason)] += 1
        stats.solve_time_s += result.solve_time_s
        stats.sim_time_s += result.sim_wall_time_s
        stats.simulated_s += result.simulated_s

    def failure_summary(self) -> list[str]:
        """One line per skill: calls, successes and failure reasons, most frequent first."""
        lines = []
        for name, skill in self.per_skill.items():
            reasons = ", ".join(f"{count} {reason}" for reason, count in
                                skill.reasons.most_common())
            lines.append(f"{name}: {skill.successes}/{skill.calls} ok"
                         + (f"; failed: {reasons}" if reasons else ""))
        return lines

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict, as written into plan files."""
        solve = sum(s.solve_time_s for s in self.per_skill.values())
        sim = sum(s.sim_time_s for s in self.per_skill.values())
        return {
            "evaluations": self.evaluations,
            "per_skill": {k: v.to_json() for k, v in self.per_skill.items()},
            "wall_time_s": round(self.wall_time_s, 3),
            "time_split_s": {"skills_solve": round(solve, 3), "simulation": round(sim, 3),
                             "evaluation_wall": round(self.evaluation_wall_s, 3),
                             "search": round(self.search_time_s, 3)},
            "verifications": self.verifications,
            "verification_failures": self.verification_failures,
        }
