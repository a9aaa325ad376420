#!/bin/bash
# Item 1's check: the new default oracle on (a)-(d) seeds 0-4, two solves at a time.
set -u
PY=/work/sweepvenv/bin/python
O=/work/main/docs/results/oracle-switches/default-674263a
mkdir -p $O/ab $O/cd
cd /work/sw && export PYTHONPATH=/work/sw
echo "$(date -u +%FT%T) start load $(cut -d' ' -f1-3 /proc/loadavg)" >> $O/load.txt
$PY tests/perf/bench_solves.py tasks/plate_transport.yaml tasks/plate_transport_clutter.yaml --seeds 0 1 2 3 4 --time-limit 120 --out $O/ab > $O/ab/table.txt 2>> $O/ab/stderr.txt &
$PY tests/perf/bench_solves.py tasks/plate_transport_blocked.yaml tasks/plate_transport_movable.yaml --seeds 0 1 2 3 4 --time-limit 120 --out $O/cd > $O/cd/table.txt 2>> $O/cd/stderr.txt &
wait
echo "$(date -u +%FT%T) end load $(cut -d' ' -f1-3 /proc/loadavg)" >> $O/load.txt
