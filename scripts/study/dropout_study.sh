#!/usr/bin/env bash
# Drift and re-convergence across a LiDAR dropout (1.5 s unless REMOVAL_S is given) placed at
# seven start times of the 60 s arena figure-eight (seed 1, the demo's flight) and at 30 s on three
# other seeds: simulate, replay deterministically with the flight layer, evaluate. One line per
# case, then how the IMU-only drift grows with the time since the last scan (dropout_growth.py),
# then how far each run is from the same flight without the dropout (dropout_reference.py).
# Usage: scripts/study/dropout_study.sh BUILD_DIR OUTDIR [REMOVAL_S [CONFIG.yaml]]   (~2 min on one
# core; CONFIG: `frlio replay --config`, default the built-in config/mid360.yaml)
set -euo pipefail
frlio="$1/apps/frlio"
out="$2"
removal="${3:-1.5}"
config_args=()
[ -n "${4:-}" ] && config_args=(--config "$4")
mkdir -p "$out"

run() {
  local seed="$1" start="$2"
  local dir="$out/seed${seed}_start${start}"
  local end
  end="$(awk "BEGIN{print $start + $removal}")"
  "$frlio" sim --scene arena --trajectory figure8 --duration 60 --seed "$seed" --quiet \
    --lidar-dropout "$start:$removal" --out "$dir/flight" > /dev/null
  "$frlio" replay "$dir/flight" --flight --quiet --no-cloud "${config_args[@]}" --out "$dir/replay" \
    > /dev/null
  "$frlio" eval --est "$dir/replay/odometry.tum" --label flight-ready \
    --est-vel "$dir/replay/odometry.csv" --gt "$dir/flight/ground_truth_imu.tum" --dropout "$start:$end" --out "$dir/eval" \
    > "$dir/eval.txt"
  local drift reconverge scans
  drift="$(grep 'Dropout 1 drift' "$dir/eval.txt" | awk -F'|' '{gsub(/ /, "", $3); print $3}')"
  reconverge="$(grep 'Dropout 1 re-convergence (s)' "$dir/eval.txt" |
    awk -F'|' '{gsub(/ /, "", $3); print $3}')"
  scans="$(grep 'Dropout 1 re-convergence (scan' "$dir/eval.txt" |
    awk -F'|' '{gsub(/ /, "", $3); print $3}')"
  echo "seed $seed, dropout at $start s: drift $drift m, re-convergence $reconverge s, $scans scans"
}

# The same flights without the dropout, to tell what the dropout left from the estimator's own
# error there (dropout_reference.py).
reference() {
  local seed="$1"
  local dir="$out/reference_seed${seed}"
  "$frlio" sim --scene arena --trajectory figure8 --duration 60 --seed "$seed" --quiet \
    --out "$dir/flight" > /dev/null
  "$frlio" replay "$dir/flight" --flight --quiet --no-cloud "${config_args[@]}" --out "$dir/replay" \
    > /dev/null
}

for start in 15 20 25 30 35 40 45; do run 1 "$start"; done
for seed in 2 3 4; do run "$seed" 30; done
for seed in 1 2 3 4; do reference "$seed"; done
python3 "$(dirname "$0")/dropout_growth.py" "$out" "$removal"
python3 "$(dirname "$0")/dropout_reference.py" "$out" "$removal"
