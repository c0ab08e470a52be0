#!/bin/bash
# Issue-8 grid levels of a case whose steady sinkage is resolved (roll10): the thesis's cohesive soil
# (c/(rho g d) 1.25, DP, phi = psi = 0) and load (Q/(rho g b d^2) 1.9), towed, default rolling controls, on a soft
# soil E/(rho g d) = 50 (thesis 1000), 5 m block, 680 T* (3.06 m of travel); one run after the other, one thread,
# nice 5.  PENALTY=P (environment) sets --contact-penalty P (folders e50_cN_pP).
# Usage (from the worktree root): [PENALTY=4] benchmarks/roll10_levels.sh N [N ...]
for N in "$@"; do
  if [ -n "$PENALTY" ]; then
    benchmarks/roll10_run.sh benchmarks/results/roll10_levels/e50_c${N}_p$PENALTY $N 1.9 1.25 5m 680 \
      --stiffness-ratio 50 --contact-penalty "$PENALTY"
  else
    benchmarks/roll10_run.sh benchmarks/results/roll10_levels/e50_c$N $N 1.9 1.25 5m 680 --stiffness-ratio 50
  fi
done
