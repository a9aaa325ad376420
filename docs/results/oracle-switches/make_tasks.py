"""Write the tasks of issue 28's switch check: (a)-(d) with the paper's oracle, and with the
paper's oracle plus one of the three switches that cut calls which cannot join a path.

Usage (from the repository root)::

    python docs/results/oracle-switches/make_tasks.py

Each task extends the shipped scenario and sets every switch of ``planner.options.oracle``
(``OracleConfig``'s boolean fields), so a switch added later cannot slip in unnamed.
"""

from __future__ import annotations

from pathlib import Path

from mosaic_spec.planners.mosaic import OracleConfig

HERE = Path(__file__).resolve().parent
SCENARIOS = ("plate_transport", "plate_transport_clutter", "plate_transport_movable",
             "plate_transport_blocked")
NEW = ("reachable_sources_only", "islands_need_a_way_in", "untried_pairs_first")
SWITCHES = [name for name, field in OracleConfig.model_fields.items()
            if field.annotation is bool]


def task_text(scenario: str, config: str, on: set[str]) -> str:
    lines = [f"# Issue 28's switch check: {scenario} with the oracle '{config}' (every",
             "# switch off but the one named). Written by make_tasks.py.",
             f"extends: ../../../../../tasks/{scenario}.yaml",
             f"name: {scenario}",
             "planner:", "  options:", "    oracle:"]
    lines += [f"      {name}: {'true' if name in on else 'false'}" for name in SWITCHES]
    return "\n".join(lines) + "\n"


def main() -> None:
    configs = {"paper": set()} | {f"paper+{name}": {name} for name in NEW}
    for config, on in configs.items():
        folder = HERE / "tasks" / config
        folder.mkdir(parents=True, exist_ok=True)
        for scenario in SCENARIOS:
            (folder / f"{scenario}.yaml").write_text(task_text(scenario, config, on))


if __name__ == "__main__":
    main()
