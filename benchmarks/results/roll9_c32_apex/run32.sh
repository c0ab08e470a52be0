#!/bin/bash
# roll9: frictional rolling with --smoothing block-elastic-apex at 32 cells/d (issue 8, fourth grid level)
cd /work/wt/roll9
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
name=fric_c32_apex
uptime > /tmp/roll9/$name.uptime_start
/usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
  --cohesion-ratio 0.25 --friction-angle 45deg --length 4.5m --run-time 2500 --smoothing block-elastic-apex \
  --frames 2 --out /tmp/roll9/$name --json --cells-per-diameter 32 > /tmp/roll9/$name.json 2> /tmp/roll9/$name.err
echo "rc $?" >> /tmp/roll9/$name.err
uptime > /tmp/roll9/$name.uptime_end
