#!/bin/bash
# The Table-1 sweep in rounds of one seed (every task and planner each round), so that a
# stopped session leaves whole rounds; resumable: a later run skips the trials in raw.jsonl.
cd "$(dirname "$0")/../../.."
[ -n "${SNAP:-}" ] && export PYTHONPATH=$SNAP  # run a copy of the code, so that edits do not change a running sweep
for start in 100 101 102 103 104 105 106 107 108 109; do
  echo "round $start $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> docs/results/table1/rounds.log
  flock /tmp/mosaic-heavy.lock .venv/bin/mosaic bench tasks/plate_transport.yaml \
    tasks/plate_transport_clutter.yaml tasks/plate_transport_movable.yaml \
    tasks/plate_transport_blocked.yaml \
    --planners mosaic,incremental_roadmap,options,roadmap,cem --trials 1 --seed-start $start \
    --time-limit 120 --workers 2 --out docs/results/table1 >> docs/results/table1/rounds.log 2>&1
  .venv/bin/python docs/results/table1/update_doc.py >> docs/results/table1/rounds.log 2>&1
done
echo "done $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> docs/results/table1/rounds.log
