#!/bin/bash
# One rolling run of the issue-8 resolved-sinkage study (roll10): cohesive thesis soil, default rolling controls,
# one thread, nice 5, /usr/bin/time -v log.  Run from the worktree root.
# Usage: benchmarks/roll10_run.sh DIR N LOAD_RATIO COHESION_RATIO LENGTH RUN_TIME [more run options]
set -e
D=$1; N=$2; Q=$3; C=$4; L=$5; T=$6; shift 6
mkdir -p "$D"
uptime > "$D/uptime.txt"
PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 nice -n 5 \
  /usr/bin/time -v -o "$D/time.txt" /work/main/.venv/bin/terramech fe roll run --cells-per-diameter "$N" \
  --load-ratio "$Q" --cohesion-ratio "$C" --length "$L" --run-time "$T" --frames 2 --out "$D" --json "$@" \
  > "$D/stdout.json" 2> "$D/stderr.txt"
uptime >> "$D/uptime.txt"
