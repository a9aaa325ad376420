#!/bin/bash
# The acceptance measurements of issue 10, one process at a time.
cd /work/main
M=.venv/bin/mosaic
echo "restart $(date -Is) load $(cat /proc/loadavg)" >> out/acc/load.log


sweep() {  # task tag seeds...
  local task=$1 tag=$2; shift 2
  for s in "$@"; do
    echo "$tag seed $s $(date -Is) load $(cat /proc/loadavg)" >> out/acc/load.log
    echo "== seed $s"
    $M solve tasks/$task.yaml --seed $s --time-limit 300 --quiet --out out/acc/${tag}_$s.plan.json
    echo "solve exit $?"
    $M verify out/acc/${tag}_$s.plan.json
    echo "verify exit $?"
  done > out/acc/$tag.log 2>&1
}
sweep plate_transport_blocked d 0 1 2 3 4 5 6 7 8 9
sweep plate_transport_clutter b 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19
sweep plate_transport_movable c 0 1 2 3 4 5 6 7 8 9
sweep plate_transport a 0 1 2 3 4 5 6 7 8 9
$M skills bench tasks/plate_transport_blocked.yaml --samples 20 --format json > out/acc/bench_d.json 2> out/acc/bench_d.err
echo "end $(date -Is) load $(cat /proc/loadavg)" >> out/acc/load.log
