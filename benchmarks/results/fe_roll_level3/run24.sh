#!/bin/bash
cd /work/wt/roll7
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
uptime > /tmp/roll7/fric_c24.uptime_start
/usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
  --cohesion-ratio 0.25 --friction-angle 45deg --cells-per-diameter 24 --length 4.5m --run-time 2500 \
  --frames 0 --out /tmp/roll7/fric_c24 --json > /tmp/roll7/fric_c24.json 2> /tmp/roll7/fric_c24.err
echo "rc $?" >> /tmp/roll7/fric_c24.err
uptime > /tmp/roll7/fric_c24.uptime_end
