#!/usr/bin/env bash
# Sets everything up and runs the main job on a small default case: the
# paper's cell at R = 1 with shortened phases (a few minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
./build/granlift info examples/quickstart.toml --timing-steps 0
./build/granlift run examples/quickstart.toml --out runs/quickstart
