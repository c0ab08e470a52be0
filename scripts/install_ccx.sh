#!/usr/bin/env bash
# Make CalculiX's solver `ccx` available (the FE tyre engine).  Used by scripts/test.sh; safe to run again.
# On Debian/Ubuntu as root it installs the package calculix-ccx; elsewhere it says what to do and exits 0
# (the ccx tests are then skipped with a message).
if command -v ccx >/dev/null 2>&1; then exit 0; fi
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "== installing CalculiX (apt-get install calculix-ccx)" >&2
  export DEBIAN_FRONTEND=noninteractive
  (apt-get install -y -q calculix-ccx >/dev/null 2>&1 || { apt-get update -q >/dev/null 2>&1 && apt-get install -y -q calculix-ccx >/dev/null 2>&1; }) \
    || echo "warning: could not install calculix-ccx; FE tyre tests will be skipped" >&2
else
  echo "note: ccx (CalculiX) not found; install it (Debian: sudo apt-get install calculix-ccx) to run the FE tyre tests" >&2
fi
exit 0
