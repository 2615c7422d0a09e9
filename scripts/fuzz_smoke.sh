#!/usr/bin/env bash
# Runs every libFuzzer target in BUILD_DIR briefly (smoke run; longer campaigns: FUZZ_SECONDS=600).
set -euo pipefail
build="${1:-build-fuzz}"
seconds="${FUZZ_SECONDS:-20}"
found=0
while IFS= read -r bin; do
  found=1
  corpus="$build/fuzz-corpus/$(basename "$bin")"
  mkdir -p "$corpus"
  seeds="$(dirname "$0")/../fuzz/seeds/$(basename "$bin")"
  extra=()
  [ -d "$seeds" ] && extra+=("$seeds")
  echo "fuzz: $(basename "$bin") for ${seconds}s"
  "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=1048576 "$corpus" "${extra[@]}" 2>&1 | tail -n 3
done < <(find "$build" -maxdepth 3 -type f -name 'fuzz_*' -perm -u+x | sort)
[ "$found" = 1 ] || { echo "fuzz: no fuzz targets found in $build"; exit 1; }
