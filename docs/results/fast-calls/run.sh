#!/bin/bash
# Whole solves for the fast-calls measurements, one process at a time, each plan replayed by
# `mosaic verify` in a fresh process. Usage (from the repository root, or a copy of it):
#   docs/results/fast-calls/run.sh TAG TASK SECONDS SEED...
# appends to docs/results/fast-calls/TAG.log and writes plans/TAG_SEED.plan.json.
set -u
tag=$1 task=$2 limit=$3; shift 3
here=docs/results/fast-calls
M=.venv/bin/mosaic
for s in "$@"; do
  {
    echo "== seed $s $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)"
    flock /tmp/mosaic-heavy.lock $M solve tasks/$task.yaml --seed $s --time-limit $limit --quiet \
      --out $here/plans/${tag}_$s.plan.json
    echo "solve exit $?"
    flock /tmp/mosaic-heavy.lock $M verify $here/plans/${tag}_$s.plan.json
    echo "verify exit $?"
    echo "end $(date -Is) load $(cut -d' ' -f1-3 /proc/loadavg)"
  } >> $here/$tag.log 2>&1
done
