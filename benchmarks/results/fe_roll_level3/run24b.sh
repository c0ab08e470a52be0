#!/bin/bash
cd /work/wt/roll7
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
n=fric_c24_block
uptime > /tmp/roll7/$n.uptime_start
/usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
  --cohesion-ratio 0.25 --friction-angle 45deg --cells-per-diameter 24 --length 4.5m --run-time 2500 --smoothing block \
  --frames 2 --out /tmp/roll7/$n --json > /tmp/roll7/$n.json 2> /tmp/roll7/$n.err
echo "rc $?" >> /tmp/roll7/$n.err
uptime > /tmp/roll7/$n.uptime_end
