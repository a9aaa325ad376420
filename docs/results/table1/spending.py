"""Where each planner's calls went, per scenario, summed over the sweep's trials.

Usage (from the repository root)::

    python docs/results/table1/spending.py [RAW]

The categories are ``mosaic explain``'s (mosaic_spec/planners/trace.py, ``Spend``): each
call counts once, in the first category that fits, so a row adds up to the calls made.
"""

from __future__ import annotations

import sys
from collections import Counter, defaultdict
from pathlib import Path

from mosaic_spec.bench.sweep import load_records
from mosaic_spec.planners.trace import Spend, TracedCall, spending

HERE = Path(__file__).resolve().parent


def main() -> None:
    records = load_records(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "raw.jsonl")
    totals: dict[tuple[str, str], Counter[Spend]] = defaultdict(Counter)
    trials: Counter[tuple[str, str]] = Counter()
    for r in records:
        key = (Path(r["task"]).stem, r["planner"])
        calls = [TracedCall.model_validate(c) for c in r["trace"]]
        for kind, spent in spending(calls).items():
            totals[key][kind] += len(spent)
        trials[key] += 1
    kinds = list(Spend)
    print("| scenario | planner | trials | calls | " + " | ".join(k.value for k in kinds) + " |")
    print("|---|---|---:|---:|" + "---:|" * len(kinds))
    for (task, planner), counts in sorted(totals.items()):
        print(f"| {task} | {planner} | {trials[(task, planner)]} | {sum(counts.values())} | "
              + " | ".join(str(counts[k]) for k in kinds) + " |")


if __name__ == "__main__":
    main()
