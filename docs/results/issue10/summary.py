"""Summarise the acceptance logs: per seed solved, verified, time, evaluations, plan."""
import json, re, sys, statistics
from pathlib import Path
acc = Path(__file__).resolve().parent
for tag in sys.argv[1:]:
    log = (acc / f"{tag}.log").read_text() if (acc / f"{tag}.log").exists() else ""
    rows = []
    for block in log.split("== seed ")[1:]:
        seed = int(block.split()[0])
        m = re.search(r"in ([\d.]+) s, (\d+) evaluations", block)
        plan = re.search(r"plan: (.*?)  \(cost", block)
        solved = "solve exit 0" in block
        verified = "verify exit 0" in block
        data = {}
        p = acc / "plans" / f"{tag}_{seed}.plan.json"
        if p.exists():
            data = json.loads(p.read_text())
        t = float(m.group(1)) if m else None
        ev = int(m.group(2)) if m else data.get("stats", {}).get("evaluations")
        rows.append((seed, solved, verified, t, ev, plan.group(1) if plan else "-"))
    ok = [r for r in rows if r[1] and r[2]]
    print(f"{tag}: {len(ok)}/{len(rows)} solved and verified")
    for r in rows:
        print("  ", r)
    if ok:
        ts = [r[3] for r in ok]; es = [r[4] for r in ok]
        print(f"   median time {statistics.median(ts):.1f} s, mean {statistics.mean(ts):.1f}; median evals {statistics.median(es)}")
