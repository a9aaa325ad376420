#!/bin/bash
# The time limit inside a call, measured where it was passed: every trial of the Table-1
# sweep on a49b5e9 that ended more than 5 s past its 120 s limit, re-run on a later commit
# (same task, planner and seed; two workers, under the heavy lock). The calls differ from
# the sweep's, since the code does, so this shows the limit held on those trials, not the
# same calls stopped.
#
#   SNAP=/path/to/a/worktree/at/the/commit PY=python docs/results/overrun-check/run.sh
set -u
here="$(cd "$(dirname "$0")" && pwd)"
: "${SNAP:?set SNAP to a worktree at the commit to measure}"
PY=${PY:-$here/../../../.venv/bin/python}
cd "$SNAP" || exit 1
export PYTHONPATH=$SNAP
# task planner seed: the trials past limit + 5 s in docs/results/table1/raw.jsonl (a49b5e9)
while read -r task planner seed; do
  echo "trial $task $planner $seed $(date -Is) commit $(git rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/runs.log"
  flock /tmp/mosaic-heavy.lock "$PY" -m mosaic_spec.cli bench "tasks/$task.yaml" \
    --planners "$planner" --trials 1 --seed-start "$seed" --time-limit 120 --workers 2 \
    --out "$here" >> "$here/runs.log" 2>&1
done <<'TRIALS'
plate_and_can_to_bin incremental_roadmap 100
clear_the_table options 106
clear_the_table cem 106
plate_transport_clutter cem 108
TRIALS
echo "done $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/runs.log"
