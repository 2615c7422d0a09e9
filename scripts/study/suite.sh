#!/usr/bin/env bash
# Replays the study flights (flights.sh) with one config and prints per flight: x/y/z error RMS,
# ATE / RPE(1 s) from `frlio eval`, and the replay's per-scan CPU.
# Usage: scripts/study/suite.sh TAG [BUILD_DIR] [--config CFG ...replay args]
set -uo pipefail
tag="$1"; build="${2:-build}"; shift 2 || shift $#
here="$(cd "$(dirname "$0")" && pwd)"
frlio="$build/apps/frlio"; flights="results/study/flights"
"$here/flights.sh" "$build" "$flights"
for f in a_f8_s1 a_f8_s2 a_yaw_s3 a_agg_s4 w_f8_s5; do
  fl="$flights/$f"; out="results/study/$tag/$f"; rm -rf "$out"; mkdir -p "$(dirname "$out")"
  "$frlio" replay "$fl" --out "$out" -q "$@" > /dev/null 2>&1 || { echo "$f FAILED"; continue; }
  ax=$(python3 "$here/axis_error.py" "$fl/ground_truth_imu.tum" "$out/trajectory.tum" | sed 's/n=[0-9]*  rms about mean (cm)://')
  ev=$("$frlio" eval --gt "$fl/ground_truth_imu.tum" --est "$out/trajectory.tum" --no-plots --out "$out/eval" 2>&1 |
    grep -E "^\| (ATE RMSE \(cm\)|RPE 1.00 s RMSE)" | awk -F'|' '{printf "%s ", $3}')
  cpu=$(grep -i "per scan cpu" "$out/summary.txt" | head -1 | sed 's/ \+/ /g')
  printf "%-10s %s | ATE/RPE %s | %s\n" "$f" "$ax" "$ev" "$cpu"
done
