#!/bin/bash
# Commit the sweep's raw results as they stand, with the page written from the same trials:
# a copy of raw.jsonl is taken first, so that a trial finishing meanwhile waits for the next.
set -eu
cd "$(dirname "$0")/../../.."
here=docs/results/table1
cp $here/raw.jsonl /tmp/table1_raw_commit.jsonl
.venv/bin/python $here/update_doc.py /tmp/table1_raw_commit.jsonl
git add docs/results.md $here/rounds.log $here/runs.jsonl $here/*.png $here/table.* $here/*.py $here/*.sh
git add --chmod=+x $here/commit_so_far.sh
# The raw file as copied, not as it may be by now.
blob=$(git hash-object -w /tmp/table1_raw_commit.jsonl)
git update-index --cacheinfo 100644,$blob,$here/raw.jsonl
git commit -qm "Table-1 sweep: $(wc -l < /tmp/table1_raw_commit.jsonl) trials so far" && git log --oneline -1
