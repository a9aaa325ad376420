"""Write the Table-1 sweep's aggregate into docs/results.md from raw.jsonl, as it stands.

Usage (from the repository root)::

    python docs/results/table1/update_doc.py [RAW]

RAW is ``raw.jsonl`` beside this script by default; while a sweep is still writing it,
name a copy, so that the page and the raw file committed with it hold the same trials.

Replaces what lies between the ``<!-- table1:begin -->`` and ``<!-- table1:end -->``
markers with the rounds run so far, the success count of each planner and the table
that ``mosaic bench --report-only`` writes, so that the committed page never lags the
committed raw results (a test checks that it does not).
"""

from __future__ import annotations

import re
import sys
from collections import Counter
from pathlib import Path

from mosaic_spec.bench.report import render_markdown, summarise
from mosaic_spec.bench.sweep import load_records

HERE = Path(__file__).resolve().parent
DOC = HERE.parents[1] / "results.md"
BEGIN, END = "<!-- table1:begin -->", "<!-- table1:end -->"
TASKS = 4 * 5  # every scenario with every planner: the trials of one round


def block(records: list[dict]) -> str:
    """The generated part of the page."""
    per_seed = Counter(r["seed"] for r in records)
    whole = sorted(s for s, n in per_seed.items() if n >= TASKS)
    part = {s: n for s, n in sorted(per_seed.items()) if n < TASKS}
    rounds = ", ".join(str(s) for s in whole) or "none"
    partial = "; ".join(f"round {s}: {n} of {TASKS} trials" for s, n in part.items())
    solved = Counter(r["planner"] for r in records if r["success"])
    ran = Counter(r["planner"] for r in records)
    counts = ", ".join(f"{p} {solved[p]} of {ran[p]}" for p in ran)
    return (f"{BEGIN}\nWhole rounds: {rounds}" + (f"; {partial}" if partial else "") +
            f" ({len(records)} trials). Solved within the limit, per planner: {counts}.\n\n"
            f"{render_markdown(summarise(records)).strip()}\n{END}")


def main() -> int:
    records = load_records(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "raw.jsonl")
    text = DOC.read_text()
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.S)
    if not pattern.search(text):
        print(f"{DOC}: no {BEGIN} ... {END} block", file=sys.stderr)
        return 1
    DOC.write_text(pattern.sub(lambda _: block(records), text, count=1))
    print(f"{DOC}: {len(records)} trials")
    return 0


if __name__ == "__main__":
    sys.exit(main())
