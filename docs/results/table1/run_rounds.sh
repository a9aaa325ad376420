#!/bin/bash
# The Table-1 sweep on one commit, in rounds of one seed (every task and planner each round),
# so that a stopped session leaves whole rounds. Resumable: a later run skips the trials
# already in raw.jsonl.
#
#   SNAP=/path/to/a/worktree/at/the/sweep/commit docs/results/table1/run_rounds.sh [SEED...]
#
# The code and the task files are the snapshot's (a `git worktree` at the sweep's commit, so
# that later commits on main change nothing in a running or resumed sweep); raw.jsonl and the
# logs go to OUT (this folder by default). PY is a Python with mosaic-spec's dependencies and
# no plug-ins installed (default: the repository's .venv); the snapshot goes first on its
# path. TASKS, PLANNERS and LIMIT change what runs (docs/results/table1-600s/run.sh sets them).
set -u
here="$(cd "$(dirname "$0")" && pwd)"
: "${SNAP:?set SNAP to a worktree at the commit of the sweep}"
PY=${PY:-$here/../../../.venv/bin/python}
OUT=${OUT:-$here}
TASKS=${TASKS:-tasks/plate_transport.yaml tasks/plate_transport_clutter.yaml
  tasks/plate_transport_movable.yaml tasks/plate_transport_blocked.yaml
  tasks/plate_and_can_to_bin.yaml tasks/clear_the_table.yaml}
PLANNERS=${PLANNERS:-mosaic,incremental_roadmap,options,roadmap,cem}
LIMIT=${LIMIT:-120}
seeds=${*:-100 101 102 103 104 105 106 107 108 109}
cd "$SNAP" || exit 1
export PYTHONPATH=$SNAP
for seed in $seeds; do
  echo "round $seed $(date -Is) commit $(git rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/rounds.log"
  # shellcheck disable=SC2086  # TASKS is a list of paths
  flock /tmp/mosaic-heavy.lock "$PY" -m mosaic_spec.cli bench $TASKS \
    --planners "$PLANNERS" --trials 1 --seed-start "$seed" \
    --time-limit "$LIMIT" --workers 2 --out "$OUT" >> "$OUT/rounds.log" 2>&1
done
echo "done $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/rounds.log"
