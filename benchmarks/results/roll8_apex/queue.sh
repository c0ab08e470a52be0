#!/bin/bash
# roll8: frictional rolling with --smoothing block-elastic-apex at 16 then 12 cells/d, one at a time
cd /work/wt/roll8
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
run() {  # name, frames, args...
  name=$1; frames=$2; shift 2
  uptime > /tmp/roll8/$name.uptime_start
  /usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
    --cohesion-ratio 0.25 --friction-angle 45deg --length 4.5m --run-time 2500 --smoothing block-elastic-apex \
    --frames $frames --out /tmp/roll8/$name --json "$@" > /tmp/roll8/$name.json 2> /tmp/roll8/$name.err
  echo "rc $?" >> /tmp/roll8/$name.err
  uptime > /tmp/roll8/$name.uptime_end
}
run fric_c16_apex 6 --cells-per-diameter 16
run fric_c12_apex 0 --cells-per-diameter 12
echo done > /tmp/roll8/queue.done
