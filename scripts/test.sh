#!/usr/bin/env bash
# Set up .venv with everything the tests need and run them.  Extra arguments go to pytest (e.g. -m slow).
source "$(dirname "$0")/_env.sh"
install_terramech "test"
bash scripts/install_ccx.sh
set +e
"$VPY" -m pytest "$@"
rc=$?
[ "$rc" -eq 5 ] && { echo "pytest collected no tests" >&2; exit 1; }
exit "$rc"
