#!/bin/bash
# roll8: frictional rolling with --smoothing block-elastic-apex at 24 cells/d (after queue.sh)
cd /work/wt/roll8
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
name=fric_c24_apex
uptime > /tmp/roll8/$name.uptime_start
/usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
  --cohesion-ratio 0.25 --friction-angle 45deg --length 4.5m --run-time 2500 --smoothing block-elastic-apex \
  --frames 2 --out /tmp/roll8/$name --json --cells-per-diameter 24 > /tmp/roll8/$name.json 2> /tmp/roll8/$name.err
echo "rc $?" >> /tmp/roll8/$name.err
uptime > /tmp/roll8/$name.uptime_end
