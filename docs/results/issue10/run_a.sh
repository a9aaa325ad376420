#!/bin/bash
# Scenario (a), seeds 0-9, on the code with the process-history fixes.
cd /work/main
M=.venv/bin/mosaic
for s in 0 1 2 3 4 5 6 7 8 9; do
  echo "== seed $s $(date -Is) load $(cat /proc/loadavg)"
  $M solve tasks/plate_transport.yaml --seed $s --time-limit 300 --quiet --out out/acc2/a_$s.plan.json
  echo "solve exit $?"
  $M verify out/acc2/a_$s.plan.json
  echo "verify exit $?"
done > out/acc2/a.log 2>&1
