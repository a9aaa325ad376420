#!/bin/bash
# Issue 28's longer-limit sweep: MOSAIC-Roadmap and CEM, with MOSAIC beside them, at 600 s
# on (a)-(c), seeds 100-102, two trials at a time, on the commit of the Table-1 sweep.
#
#   SNAP=/path/to/a/worktree/at/the/sweep/commit docs/results/table1-600s/run.sh [SEED...]
#
# As docs/results/table1/run_rounds.sh: the snapshot's code and tasks, rounds of one seed,
# resumable; commit with `docs/results/table1/commit_so_far.sh table1-600s`.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
: "${SNAP:?set SNAP to a worktree at the commit of the sweep}"
PY=${PY:-$here/../../../.venv/bin/python}
seeds=${*:-100 101 102}
cd "$SNAP" || exit 1
export PYTHONPATH=$SNAP
for seed in $seeds; do
  echo "round $seed $(date -Is) commit $(git rev-parse --short HEAD) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/rounds.log"
  flock /tmp/mosaic-heavy.lock "$PY" -m mosaic_spec.cli bench tasks/plate_transport.yaml \
    tasks/plate_transport_clutter.yaml tasks/plate_transport_movable.yaml \
    --planners mosaic,roadmap,cem --trials 1 --seed-start "$seed" \
    --time-limit 600 --workers 2 --out "$here" >> "$here/rounds.log" 2>&1
done
echo "done $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$here/rounds.log"
