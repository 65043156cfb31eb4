#!/usr/bin/env bash
# Installs Debian's chromium for the report's browser test (tests/report:
# HtmlInBrowser), when it is missing. The test skips, saying so, without it.
set -euo pipefail
if command -v chromium >/dev/null 2>&1; then
  echo "chromium: $(command -v chromium)"
  exit 0
fi
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends chromium
