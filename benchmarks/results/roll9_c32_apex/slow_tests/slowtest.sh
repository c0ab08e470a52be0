#!/bin/bash
# roll9: one slow rolling test, nice, single thread, with CPU time; $1 = -k expression, $2 = log name
cd /work/wt/roll9
export PYTHONPATH=$PWD/src:/tmp/roll9 OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
{ date -u; uptime; } > /tmp/roll9/$2.log
/usr/bin/time -v nice -n 5 /work/main/.venv/bin/python -m pytest tests/test_fe_roll_mpm.py -m slow -k "$1" -q -s \
  -p print_runs >> /tmp/roll9/$2.log 2>&1
echo "rc $?" >> /tmp/roll9/$2.log
{ date -u; uptime; } >> /tmp/roll9/$2.log
