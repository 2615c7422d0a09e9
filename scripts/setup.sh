#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/packages.txt that are missing (idempotent, quick
# when everything is present), then the npm packages the MCAP cross-check test uses.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mapfile -t wanted < <(grep -v '^\s*#' "$here/packages.txt" | sed '/^\s*$/d')
missing=()
for pkg in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#wanted[@]} Debian packages present"
fi
# npm for the MCAP interop test: Debian's package only when no npm is on PATH (an npm that came
# with a non-Debian node conflicts with it). Optional: the test skips itself without node_modules.
if ! command -v npm >/dev/null; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm ||
    echo "setup: npm not installable; the MCAP JS cross-check will be skipped"
fi
# npm packages for the MCAP interop test.
js="$here/../tests/io/mcap_js"
if [ -f "$js/package.json" ] && [ ! -d "$js/node_modules/@mcap/core" ] && command -v npm >/dev/null; then
  (cd "$js" && npm ci --no-audit --no-fund --silent 2>/dev/null || npm install --no-audit --no-fund --silent) || echo "setup: npm install failed; MCAP JS cross-check will be skipped"
fi
