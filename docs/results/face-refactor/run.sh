#!/bin/bash
# Issue 18 acceptance: plans for seeds 0-4 of (a)-(d) before (fb1ef68) and after (0c8191b) the refactor.
cd /work/cmp_out
for task in plate_transport plate_transport_clutter plate_transport_movable plate_transport_blocked; do
  for s in 0 1 2 3 4; do
    for c in fb1ef68 0c8191b; do
      mkdir -p $c
      f=$c/${task}_seed$s.plan.json
      [ -f $f ] && continue
      t0=$(date +%s.%N)
      ( cd /work/cmp_$c && PYTHONPATH=/work/cmp_$c /work/main/.venv/bin/python -m mosaic_spec.cli solve tasks/$task.yaml --seed $s --time-limit 300 --quiet --out /work/cmp_out/$f ) > $c/${task}_seed$s.log 2>&1
      echo "$c $task $s rc=$? $(python3 -c "import time;print(round(time.time()-$t0,1))")s load $(cut -d' ' -f1 /proc/loadavg)" >> progress.log
    done
  done
done
echo done >> progress.log
