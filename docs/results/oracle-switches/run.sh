#!/bin/bash
# Issue 28's switch check: (a)-(d), seeds 0-2, the paper's oracle and the paper's oracle
# plus each new switch, on the sweep's commit (worktree /work/table1sweep), two solves at a time.
set -u
PY=/work/sweepvenv/bin/python
R=/work/main/docs/results/oracle-switches
cd /work/table1sweep && export PYTHONPATH=/work/table1sweep
for config in paper paper+reachable_sources_only paper+islands_need_a_way_in paper+untried_pairs_first; do
  T=$R/tasks/$config
  O=$R/$config-a49b5e9
  mkdir -p $O/ab $O/cd
  flock /tmp/mosaic-heavy.lock sh -c "
    echo \"\$(date -u +%FT%T) start load \$(cut -d' ' -f1-3 /proc/loadavg)\" >> $O/load.txt
    $PY tests/perf/bench_solves.py $T/plate_transport.yaml $T/plate_transport_clutter.yaml --seeds 0 1 2 --time-limit 120 --out $O/ab > $O/ab/table.txt 2>> $O/ab/stderr.txt &
    $PY tests/perf/bench_solves.py $T/plate_transport_blocked.yaml $T/plate_transport_movable.yaml --seeds 0 1 2 --time-limit 120 --out $O/cd > $O/cd/table.txt 2>> $O/cd/stderr.txt &
    wait
    echo \"\$(date -u +%FT%T) end load \$(cut -d' ' -f1-3 /proc/loadavg)\" >> $O/load.txt"
done
echo done > /work/queue/switches.done
