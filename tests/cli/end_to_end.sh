#!/usr/bin/env bash
# End-to-end check of the `frlio` command line: sim → bag info → replay (--flight) → eval.
# Usage: end_to_end.sh FRLIO_BINARY WORK_DIR
set -euo pipefail
frlio="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "cli_end_to_end: FAILED: $*" >&2; exit 1; }

"$frlio" --help > /dev/null
"$frlio" sim --scene arena --trajectory figure8 --duration 8 --seed 3 --quiet --out "$work/flight"
info="$("$frlio" bag info "$work/flight")"
for topic in /livox/lidar /livox/imu /mocap/pose; do
  grep -q -- "$topic" <<< "$info" || fail "bag info does not list $topic"
done

"$frlio" replay "$work/flight" --flight --quiet --no-cloud --out "$work/ready" > "$work/replay.log"
[ -s "$work/ready/odometry.tum" ] || fail "no odometry.tum"
poses=$(grep -vc '^#' "$work/ready/odometry.tum")
# 8 s at 200 Hz minus the static init (≈ 1.2 s): well over 1000 IMU-rate poses.
[ "$poses" -gt 1000 ] || fail "only $poses IMU-rate poses"
grep -q '"missed": 0' "$work/ready/run_report.json" || fail "missed outputs: $(grep missed "$work/ready/run_report.json")"
[ -d "$work/ready/bag" ] || fail "no output bag"
grep -q "/odom" <<< "$("$frlio" bag info "$work/ready/bag")" || fail "output bag has no /odom"

"$frlio" eval --est "$work/ready/odometry.tum" --est-vel "$work/ready/odometry.csv" \
  --gt "$work/flight/ground_truth_imu.tum" --gt-vel "$work/flight/ground_truth_velocity.csv" \
  --no-plots --out "$work/eval" > "$work/eval.txt"
grep -q "ATE RMSE" "$work/eval.txt" || fail "eval printed no ATE"
[ -s "$work/eval/report.json" ] || fail "no eval report.json"
# Bad input gives a clear error and a non-zero exit, never a crash.
if "$frlio" bag info "$work/does-not-exist" 2> "$work/err.txt"; then fail "missing bag accepted"; fi
grep -qi "does-not-exist" "$work/err.txt" || fail "error does not name the path"
echo "cli_end_to_end: 1 passed, 0 failed"
