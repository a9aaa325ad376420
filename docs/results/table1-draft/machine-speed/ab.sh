#!/bin/bash
# Per-call wall time, de801d1 (the draft's fast rounds) against a49b5e9 (the sweep), one solve at a time.
set -u
PY=/work/sweepvenv/bin/python
O=/work/queue/ab
mkdir -p $O
flock /tmp/mosaic-heavy.lock sh -c "
  cd /work/main && git worktree add -q /work/ab-old de801d1 2>/dev/null
  for c in old new; do
    if [ \$c = old ]; then W=/work/ab-old; else W=/work/table1sweep; fi
    for s in 104 105; do
      echo \"\$c seed \$s start load \$(cut -d' ' -f1-3 /proc/loadavg)\" >> $O/log
      (cd \$W && PYTHONPATH=\$W $PY -m mosaic_spec.cli solve tasks/plate_transport.yaml --seed \$s --time-limit 120 --out $O/\$c-\$s.plan.json --quiet >> $O/log 2>&1)
    done
  done
  echo \"end load \$(cut -d' ' -f1-3 /proc/loadavg)\" >> $O/log"
