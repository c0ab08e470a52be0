#!/bin/bash
# Cohesive thesis case (c/(rho g d) 1.25, Q/(rho g b d^2) 1.9, towed) on a 7 m block over 4000 T*, N cells/d,
# default rolling controls; one thread, nice 5.  Usage: run_long.sh N
N=$1
D=benchmarks/results/s6_cohesive_levels/coh_c${N}_long
mkdir -p $D
OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 nice -n 5 /usr/bin/time -v -o $D/time.txt \
  .venv/bin/terramech fe roll run --cells-per-diameter $N --length 7m --run-time 4000 --frames 1 --out $D --json \
  > $D/stdout.json 2> $D/stderr.txt
