#!/usr/bin/env bash
# Sets everything up and runs the test suite (ctest). Long validations are
# opt-in: GRANLIFT_LONG_TESTS=1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The report's browser test needs Debian's chromium (installed once, without recommends).
bash tests/report/setup_chromium.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
