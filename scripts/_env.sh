# Shared set-up for scripts/demo.sh and scripts/test.sh (sourced, not run).
# Creates .venv with the Python found on PATH (>= 3.11) and installs terramech into it with the given extras.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
PY=${PYTHON:-python3}
if ! "$PY" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
  echo "terramech needs Python >= 3.11 ($PY is $("$PY" --version 2>&1)); set PYTHON=/path/to/python3.11" >&2
  exit 1
fi
if [ ! -x .venv/bin/python ]; then
  echo "== creating .venv" >&2
  "$PY" -m venv .venv
fi
VPY=.venv/bin/python
install_terramech() {  # $1: extras, e.g. "test,fe"; empty for the core
  local spec="." stamp=".venv/.installed-core"
  if [ -n "${1:-}" ]; then spec=".[$1]"; stamp=".venv/.installed-$1"; fi
  if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
    echo "== installing terramech ($spec) into .venv" >&2
    "$VPY" -m pip install -q --upgrade pip >&2
    "$VPY" -m pip install -q -e "$spec" >&2
    touch "$stamp"
  fi
}
