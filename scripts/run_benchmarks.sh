#!/usr/bin/env bash
# Runs every benchmark program built under BUILD_DIR/bench and stores its output in
# results/bench/<name>.txt (the numbers quoted in docs/RESULTS.md come from these runs).
set -euo pipefail
build="${1:-build}"
out="results/bench"
mkdir -p "$out"
found=0
while IFS= read -r bin; do
  found=1
  name="$(basename "$bin")"
  echo "bench: $name"
  if "$bin" --help 2>&1 | grep -q -- "--benchmark_filter"; then
    "$bin" --benchmark_min_time=0.2 | tee "$out/$name.txt"
  else
    "$bin" | tee "$out/$name.txt"
  fi
done < <(find "$build/bench" -type f -perm -u+x -not -path '*CMakeFiles*' | sort)
[ "$found" = 1 ] || { echo "bench: no benchmark programs found under $build/bench"; exit 1; }
