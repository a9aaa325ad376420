#!/bin/bash
# Issue 28's longer-limit sweep: MOSAIC-Roadmap and CEM, with MOSAIC beside them, at 600 s
# on (a)-(c), seeds 100-102, two trials at a time, on the commit of the Table-1 sweep.
#
#   SNAP=/path/to/a/worktree/at/the/sweep/commit docs/results/table1-600s/run.sh [SEED...]
#
# The rounds of docs/results/table1/run_rounds.sh (the snapshot's code and tasks, resumable);
# commit with `docs/results/table1/commit_so_far.sh table1-600s`.
here="$(cd "$(dirname "$0")" && pwd)"
export OUT=$here LIMIT=600 PLANNERS=mosaic,roadmap,cem
export TASKS="tasks/plate_transport.yaml tasks/plate_transport_clutter.yaml tasks/plate_transport_movable.yaml"
exec "$here/../table1/run_rounds.sh" "${@:-100 101 102}"
