#!/bin/bash
# The Table-1 sweep on one commit, in rounds of one seed (every task and planner each round),
# so that a stopped session leaves whole rounds. Resumable: a later run skips the trials
# already in raw.jsonl.
#
#   SNAP=/path/to/a/worktree/at/the/sweep/commit docs/results/table1/run_rounds.sh [SEED...]
#
# The code and the task files are the snapshot's (a `git worktree` at the sweep's commit, so
# that later commits on main change nothing in a running or resumed sweep); raw.jsonl and the
# logs go to this folder. PY is a Python with mosaic-spec's dependencies and no plug-ins
# installed (default: the repository's .venv); the snapshot goes first on its path.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
: "${SNAP:?set SNAP to a worktree at the commit of the sweep}"
PY=${PY:-$here/../../../.venv/bin/python}
seeds=${*:-100 101 102 103 104 105 106 107 108 109}
cd "$SNAP" || exit 1
export PYTHONPATH=$SNAP
for seed in $seeds; do
  echo "round $seed $(date -Is) commit $(git rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/rounds.log"
  flock /tmp/mosaic-heavy.lock "$PY" -m mosaic_spec.cli bench tasks/plate_transport.yaml \
    tasks/plate_transport_clutter.yaml tasks/plate_transport_movable.yaml \
    tasks/plate_transport_blocked.yaml tasks/plate_and_can_to_bin.yaml \
    tasks/clear_the_table.yaml \
    --planners mosaic,incremental_roadmap,options,roadmap,cem --trials 1 --seed-start "$seed" \
    --time-limit 120 --workers 2 --out "$here" >> "$here/rounds.log" 2>&1
done
echo "done $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/rounds.log"
