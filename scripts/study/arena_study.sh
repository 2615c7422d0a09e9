#!/usr/bin/env bash
# Config study on flights the accuracy table does not use (its seed is 1): ten arena flights
# (figure8 seeds 11-14, hover 21-22, yaw_sweep 31-32, aggressive 41-42; 20-30 s) and one warehouse
# figure8 (seed 51). Prints ATE RMSE, RPE(1 s) RMSE (cm) and per-scan CPU p50 (ms) per flight and
# the means. The flights are simulated once into OUTDIR/flights and reused.
# Usage: scripts/study/arena_study.sh BUILD_DIR CONFIG.yaml OUTDIR/TAG   (~1 min on one core)
set -uo pipefail
frlio="$1/apps/frlio"
config="$2"
out="$3"
flights="$(dirname "$out")/flights"
mkdir -p "$out" "$flights"

sim() {
  local name="$1"
  shift
  [ -d "$flights/$name" ] || "$frlio" sim --quiet --out "$flights/$name" "$@" > /dev/null
  echo "$name"
}

list=()
for s in 11 12 13 14; do list+=("$(sim "a_f8_$s" --scene arena --trajectory figure8 --duration 30 --seed "$s")"); done
for s in 21 22; do list+=("$(sim "a_hov_$s" --scene arena --trajectory hover --duration 20 --seed "$s")"); done
for s in 31 32; do list+=("$(sim "a_yaw_$s" --scene arena --trajectory yaw_sweep --duration 30 --seed "$s")"); done
for s in 41 42; do list+=("$(sim "a_agg_$s" --scene arena --trajectory aggressive --duration 30 --seed "$s")"); done
list+=("$(sim w_f8_51 --scene warehouse --trajectory figure8 --duration 30 --seed 51)")

for f in "${list[@]}"; do
  run="$out/$f"
  rm -rf "$run"
  mkdir -p "$run"
  if ! "$frlio" replay "$flights/$f" --out "$run" -q --config "$config" > "$run/replay.log" 2>&1; then
    echo "$f FAILED"
    continue
  fi
  errors="$("$frlio" eval --gt "$flights/$f/ground_truth_imu.tum" --est "$run/trajectory.tum" \
    --no-plots --out "$run/eval" 2>&1 | grep -E "^\| (ATE RMSE \(cm\)|RPE 1.00 s RMSE)" |
    awk -F'|' '{gsub(/ /, "", $3); printf "%s ", $3}')"
  cpu="$(grep -i "per scan cpu" "$run/summary.txt" | head -1 | awk '{print $7}')"
  echo "$f $errors$cpu"
done | tee "$out/flights.txt"
awk '{a += $2; r += $3; if ($1 ~ /^a_/) {aa += $2; ar += $3; n++}}
  END {printf "mean: all ATE %.2f RPE %.2f | arena ATE %.2f RPE %.2f\n", a / NR, r / NR, aa / n, ar / n}' \
  "$out/flights.txt"
