#!/usr/bin/env bash
# FE -> LSA calibration loop (docs/fe-soil.md, "Worked example"); about 20-30 min on 2 shared cores.
set -euo pipefail
cd "$(dirname "$0")"
export OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 NUMBA_NUM_THREADS=1
terramech fe plate --soil "Wet Clay 1" --geometry 3d --block-depth 0.58m --mesh-growth 1.7 \
    --max-sinkage 5cm --increments 10 --csv bev_wet_clay1_3d.csv
terramech fit lsa bev_wet_clay1_3d.csv --density 2100 --youngs-modulus 5MPa --poisson 0.4 | tee fit_lsa.txt
