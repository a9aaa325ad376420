"""Write a sweep's aggregate into docs/results.md from its raw.jsonl, as it stands.

Usage (from the repository root)::

    python docs/results/table1/update_doc.py [RAW] [--folder NAME]

RAW is ``raw.jsonl`` beside this script by default; while a sweep is still writing it,
name a copy, so that the page and the raw file committed with it hold the same trials.
The block replaced is the one between ``<!-- NAME:begin -->`` and ``<!-- NAME:end -->``,
NAME being the raw file's folder (``table1``, ``table1-600s``) unless ``--folder`` names
it (for a copy elsewhere).

The block gives the commits the trials ran on, the rounds (seeds) run so far, the success
count of each planner, the longest time any trial took past its limit, and the table that
``mosaic bench --report-only`` writes, so that the committed page never lags the committed
raw results (a test checks that it does not). The ``paper`` block (the paper's Table 1
beside ours, ``paper.py``) is rewritten too, from RAW and the other sweep's raw.jsonl as
committed (``git show HEAD:...``), so it holds the same trials as the files beside it;
and the ``acceptance`` block, issue 28's points checked on RAW (``acceptance.py``).
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

from mosaic_spec.bench.report import render_markdown, summarise
from mosaic_spec.bench.sweep import load_records

sys.path.insert(0, str(Path(__file__).resolve().parent))
from acceptance import report as acceptance_report  # the scripts beside this one
from paper import table as paper_table

HERE = Path(__file__).resolve().parent
DOC = HERE.parents[1] / "results.md"
REPO = HERE.parents[2]
SWEEPS = ("table1", "table1-600s")  # the two sweeps the paper block compares


# The trials of one round (one seed): every task of the sweep with every planner.
PER_ROUND = {"table1": 6 * 5, "table1-600s": 3 * 3}


def _rounds(records: list[dict], name: str) -> str:
    """Whole rounds (every task and planner of the sweep has the seed) and partial ones."""
    per_round = PER_ROUND.get(name) or len({(r["task"], r["planner"]) for r in records})
    per_seed = Counter(r["seed"] for r in records)
    whole = sorted(s for s, n in per_seed.items() if n >= per_round)
    part = {s: n for s, n in sorted(per_seed.items()) if n < per_round}
    text = "Whole rounds: " + (", ".join(str(s) for s in whole) or "none")
    if part:
        text += "; " + "; ".join(f"round {s}: {n} of {per_round} trials"
                                 for s, n in part.items())
    return text


def _overrun(records: list[dict]) -> str:
    """The longest a trial's planning ran past its limit (issue 28 holds it within 5 s)."""
    over = max(float(r["planning_time_s"]) - float(r["time_limit_s"]) for r in records)
    return f"The longest planning time past its limit: {max(over, 0.0):.1f} s"


def block(records: list[dict], name: str) -> str:
    """The generated part of the page."""
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    if not records:
        return f"{begin}\nNo trial yet.\n{end}"
    solved = Counter(r["planner"] for r in records if r["success"])
    ran = Counter(r["planner"] for r in records)
    counts = ", ".join(f"{p} {solved[p]} of {ran[p]}" for p in ran)
    commits = Counter(str(r.get("commit", "not recorded")) for r in records)
    on = ", ".join(f"{c} ({n} trials)" for c, n in commits.items())
    # A folder that is no sweep of rounds (overrun-check: chosen trials) says no rounds.
    rounds = f"{_rounds(records, name)} ({len(records)} trials). " if name in PER_ROUND \
        else ""
    return (f"{begin}\nCommit: {on}. {rounds}"
            f"Solved within the limit, per planner: {counts}. {_overrun(records)}.\n\n"
            f"{render_markdown(summarise(records)).strip()}\n{end}")


def _committed(name: str) -> list[dict]:
    """A sweep's raw.jsonl as the last commit has it (no trials when it has none)."""
    done = subprocess.run(["git", "show", f"HEAD:docs/results/{name}/raw.jsonl"], cwd=REPO,
                          capture_output=True, text=True, check=False)
    if done.returncode != 0 or not done.stdout.strip():
        return []
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as copy:
        copy.write(done.stdout)
    return load_records(Path(copy.name))


def _replace(text: str, name: str, body: str) -> str | None:
    """``text`` with the block ``name`` replaced by ``body`` (markers included); None when
    the text has no such block."""
    pattern = re.compile(re.escape(f"<!-- {name}:begin -->") + r".*?"
                         + re.escape(f"<!-- {name}:end -->"), re.S)
    if not pattern.search(text):
        return None
    return pattern.sub(lambda _: body, text, count=1)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("raw", nargs="?", type=Path, default=HERE / "raw.jsonl")
    parser.add_argument("--folder", help="the block's name (default: RAW's folder)")
    args = parser.parse_args()
    name = args.folder or args.raw.resolve().parent.name
    records = load_records(args.raw) if args.raw.exists() else []
    text = _replace(DOC.read_text(), name, block(records, name))
    if text is None:
        print(f"{DOC}: no <!-- {name}:begin --> ... <!-- {name}:end --> block",
              file=sys.stderr)
        return 1
    if name in SWEEPS:
        sweeps = {other: records if other == name else _committed(other) for other in SWEEPS}
        body = paper_table(sweeps["table1"], sweeps["table1-600s"])
        text = _replace(text, "paper", f"<!-- paper:begin -->\n{body}\n<!-- paper:end -->"
                        ) or text
    if name == "table1":
        points = "\n".join(f"- {line}" for line in acceptance_report(records))
        text = _replace(text, "acceptance",
                        f"<!-- acceptance:begin -->\n{points}\n<!-- acceptance:end -->") or text
    DOC.write_text(text)
    print(f"{DOC}: {name}, {len(records)} trials")
    return 0


if __name__ == "__main__":
    sys.exit(main())
