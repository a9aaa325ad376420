#!/bin/bash
# Commit a sweep's raw results as they stand, with the page written from the same trials:
# a copy of raw.jsonl is taken first, so that a trial finishing meanwhile waits for the next.
#
#   docs/results/table1/commit_so_far.sh [FOLDER]     # FOLDER: table1 (default), table1-600s
#
# It commits the raw file, the logs and docs/results.md only, and refuses to run while
# anything else is staged, so that no edit in progress rides along under "N trials so far".
set -eu
cd "$(dirname "$0")/../../.."
name=${1:-table1}
here=docs/results/$name
if ! git diff --cached --quiet; then
  echo "commit_so_far.sh: the index holds other changes; commit or unstage them first" >&2
  exit 1
fi
copy=/tmp/${name}_raw_commit.jsonl
cp $here/raw.jsonl $copy
.venv/bin/python docs/results/table1/update_doc.py $copy --folder $name
git add docs/results.md
# runs.jsonl is written when a bench run ends, rounds.log when a round starts.
for log in $here/rounds.log $here/runs.jsonl; do
  [ -f $log ] && git add $log
done
# table.md, table.csv and the plots are written by `mosaic bench --report-only` once the
# sweep is done; mid-sweep, bench may have written them from more trials than the copy.
# The raw file as copied, not as it may be by now.
blob=$(git hash-object -w $copy)
git update-index --add --cacheinfo 100644,$blob,$here/raw.jsonl
git commit -qm "$name sweep: $(wc -l < $copy) trials so far" && git log --oneline -1
