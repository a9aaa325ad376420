"""Summarise run.sh's logs: per seed solved, verified, planning time, evaluations, load.

Usage: python docs/results/fast-calls/summary.py TAG...
"""

import re
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

for tag in sys.argv[1:]:
    log = (HERE / f"{tag}.log").read_text()
    rows = []
    for block in log.split("== seed ")[1:]:
        seed = int(block.split()[0])
        load = re.search(r"load ([\d.]+)", block)
        timing = re.search(r"in ([\d.]+) s, (\d+) evaluations", block)
        plan = re.search(r"plan: (.*?)  \(cost", block)
        rows.append({
            "seed": seed, "solved": "solve exit 0" in block, "verified": "verify exit 0" in block,
            "time_s": float(timing.group(1)) if timing else None,
            "evaluations": int(timing.group(2)) if timing else None,
            "plan": plan.group(1) if plan else "-", "load": float(load.group(1)) if load else None,
        })
    ok = [r for r in rows if r["solved"] and r["verified"]]
    loads = [r["load"] for r in rows if r["load"] is not None]
    print(f"{tag}: {len(ok)}/{len(rows)} solved and verified; 1-min load at the starts "
          f"{min(loads):.2f}-{max(loads):.2f}" if loads else f"{tag}: no runs")
    for r in rows:
        print(f"  seed {r['seed']}: solved={r['solved']} verified={r['verified']} "
              f"time={r['time_s']} s evaluations={r['evaluations']} load={r['load']} {r['plan']}")
    if ok:
        times = [r["time_s"] for r in ok if r["time_s"] is not None]
        evals = [r["evaluations"] for r in ok if r["evaluations"] is not None]
        print(f"  median planning time {statistics.median(times):.1f} s (mean "
              f"{statistics.mean(times):.1f}); median evaluations {statistics.median(evals)}")
