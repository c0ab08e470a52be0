#!/usr/bin/env bash
# The main job: set up .venv and run the worked example (prints results, writes PNG + CSV under out/).
source "$(dirname "$0")/_env.sh"
install_terramech ""
"$VPY" examples/demo.py --out "${1:-out}"
