#!/usr/bin/env bash
# Single-step vs integrated unfiltered v_z peak-to-peak on the 60 s arena figure-eight at several
# rotor-vibration amplitudes (m/s² per harmonic), deterministic flight replays.
# Usage: scripts/study/vibration_sweep.sh BUILD_DIR A [A ...]
set -euo pipefail
frlio="$1/apps/frlio"; shift
for a in "$@"; do
  d="results/study/vibration_$a"; rm -rf "$d"; mkdir -p "$d"
  "$frlio" sim --scene arena --trajectory figure8 --duration 60 --seed 1 --vibration-acc "$a" --quiet --out "$d/flight" > /dev/null
  "$frlio" replay "$d/flight" --flight --propagation single_step --quiet --no-cloud --out "$d/ss" > /dev/null &
  "$frlio" replay "$d/flight" --flight --quiet --no-cloud --out "$d/int" > /dev/null &
  wait
  "$frlio" eval --est "$d/ss/odometry.tum" --label single-step --est "$d/int/odometry.tum" --label integrated \
    --est-vel "$d/ss/odometry.csv" --est-vel "$d/int/odometry.csv" --gt "$d/flight/ground_truth_imu.tum" \
    --gt-vel "$d/flight/ground_truth_velocity.csv" --out "$d/eval" --no-plots > "$d/eval.txt" 2>&1
  echo "== vibration $a m/s² per harmonic"; grep -E "ATE RMSE|RPE 1.00 s RMSE|v_z peak-to-peak" "$d/eval.txt"
done
