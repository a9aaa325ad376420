"""Issue 28's switch check: search calls per solve, per oracle and scenario.

Usage (from the repository root)::

    python docs/results/oracle-switches/summary.py [--write]

``--write`` puts the table into docs/results.md between the ``switches`` markers.

Reads each run's ``solves.jsonl`` (written by ``tests/perf/bench_solves.py``; every plan
verified by ``mosaic verify`` in a fresh process). A solve's search calls are its calls
less the shortcut's, which every planner pays alike after the search. Seeds 0-2 are the
seeds every oracle ran; the default and the code before the switches also ran 3 and 4.
"""

from __future__ import annotations

import json
import re
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE.parent
RUNS = {
    "before (02f6f80: the six switches of issue 20 and 27)":
        RESULTS / "face-refactor-25" / "after-02f6f80",
    "paper (every switch off)": HERE / "paper-a49b5e9",
    "paper + reachable_sources_only": HERE / "paper+reachable_sources_only-a49b5e9",
    "paper + islands_need_a_way_in": HERE / "paper+islands_need_a_way_in-a49b5e9",
    "paper + untried_pairs_first": HERE / "paper+untried_pairs_first-a49b5e9",
    "default (674263a: all nine switches but bridge_components)": HERE / "default-674263a",
}
SCENARIOS = {"plate_transport": "(a)", "plate_transport_clutter": "(b)",
             "plate_transport_movable": "(c)", "plate_transport_blocked": "(d)"}


def rows_of(folder: Path) -> list[dict]:
    return [json.loads(line) for path in sorted(folder.rglob("solves.jsonl"))
            for line in path.read_text().splitlines() if line.strip()]


def cell(rows: list[dict], seeds: set[int]) -> str:
    mine = [r for r in rows if r["seed"] in seeds]
    if not mine:
        return "–"
    ok = [r for r in mine if r["verified"]]
    calls = [r["calls"] - (r.get("shortcut_calls") or 0) for r in ok]
    median = f"{statistics.median(calls):g}" if calls else "–"
    every = "/".join(str(r["calls"] - (r.get("shortcut_calls") or 0)) if r["verified"]
                     else "x" for r in sorted(mine, key=lambda r: r["seed"]))
    return f"{len(ok)}/{len(mine)}, median {median} ({every})"


def table() -> str:
    lines = ["| oracle | seeds | " + " | ".join(SCENARIOS.values()) + " |",
             "|---|---|" + "---|" * len(SCENARIOS)]
    for name, folder in RUNS.items():
        if not folder.is_dir():
            continue
        rows = rows_of(folder)
        for seeds, label in (({0, 1, 2}, "0-2"), ({0, 1, 2, 3, 4}, "0-4")):
            if label == "0-4" and not any(r["seed"] > 2 for r in rows):
                continue
            cells = [cell([r for r in rows if Path(r["task"]).stem == task], seeds)
                     for task in SCENARIOS]
            lines.append(f"| {name} | {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    text = table()
    if "--write" not in sys.argv[1:]:
        print(text)
        return
    doc = RESULTS.parent / "results.md"
    begin, end = "<!-- switches:begin -->", "<!-- switches:end -->"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    page = doc.read_text()
    if not pattern.search(page):
        raise SystemExit(f"{doc}: no {begin} ... {end} block")
    doc.write_text(pattern.sub(lambda _: f"{begin}\n{text}\n{end}", page, count=1))
    print(f"{doc}: switches table written")


if __name__ == "__main__":
    main()
