#!/bin/bash
# runs after the 24 cells/d run, one at a time
cd /work/wt/roll7
export PYTHONPATH=$PWD/src OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
while kill -0 $(cat /tmp/roll7/run24.pid) 2>/dev/null; do sleep 10; done
run() {  # name, args...
  name=$1; shift
  uptime > /tmp/roll7/$name.uptime_start
  /usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -c "from terramech.cli import main; main()" fe roll run \
    --length 4.5m --run-time 2500 --frames 0 --out /tmp/roll7/$name --json "$@" > /tmp/roll7/$name.json 2> /tmp/roll7/$name.err
  echo "rc $?" >> /tmp/roll7/$name.err
  uptime > /tmp/roll7/$name.uptime_end
}
run coh_c12_default --cells-per-diameter 12
run coh_c12_cell --cells-per-diameter 12 --smoothing cell
run fric_c12_cell --cohesion-ratio 0.25 --friction-angle 45deg --cells-per-diameter 12 --smoothing cell
run fric_c12_default --cohesion-ratio 0.25 --friction-angle 45deg --cells-per-diameter 12
echo done > /tmp/roll7/queue.done
