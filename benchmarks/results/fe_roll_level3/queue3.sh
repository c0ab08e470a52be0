#!/bin/bash
cd /work/wt/roll7
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
while [ ! -e /tmp/roll7/queue2.done ]; do sleep 10; done
run() {  # name, args...
  name=$1; shift
  uptime > /tmp/roll7/$name.uptime_start
  /usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
    --length 4.5m --run-time 2500 --frames 6 --out /tmp/roll7/$name --json "$@" > /tmp/roll7/$name.json 2> /tmp/roll7/$name.err
  echo "rc $?" >> /tmp/roll7/$name.err
  uptime > /tmp/roll7/$name.uptime_end
}
run fric_c16_block --cohesion-ratio 0.25 --friction-angle 45deg --cells-per-diameter 16 --smoothing block
echo done > /tmp/roll7/queue3.done
