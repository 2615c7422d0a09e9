#!/usr/bin/env bash
# The live node through the real binaries on loopback: `frlio play BAG` (a simulated flight) →
# `frlio run` → `frlio topic hz /odom` shows ~200 Hz; `frlio run` (--duration only as a
# backstop), `frlio topic echo` and `frlio play --loop` stop cleanly on SIGINT.
# Usage: node_end_to_end.sh FRLIO_BINARY WORK_DIR
set -euo pipefail
frlio="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "node_end_to_end: FAILED: $*" >&2; for f in "$work"/*.log; do echo "== $f"; tail -n 30 "$f"; done >&2; exit 1; }
# shellcheck source=../cli/claim_dds_domain.sh
source "$(dirname "$0")/../cli/claim_dds_domain.sh" || fail "no free DDS domain in 201..232"
dds=(--localhost --domain "$domain")

"$frlio" sim --scene arena --trajectory figure8 --duration 7 --seed 3 --quiet --out "$work/flight" > /dev/null

"$frlio" run "${dds[@]}" --duration 30 --quiet --out "$work/run" > "$work/run.log" 2>&1 &
run_pid=$!
"$frlio" topic hz /odom "${dds[@]}" --duration 9 --discover-timeout 10 > "$work/hz.log" 2>&1 &
hz_pid=$!
"$frlio" topic echo /diagnostics "${dds[@]}" --discover-timeout 10 > "$work/echo.log" 2>&1 &
echo_pid=$!
sleep 1  # the node's readers exist before the driver starts (volatile samples are not kept)
"$frlio" play "$work/flight" "${dds[@]}" --topics /livox/lidar /livox/imu \
  --wait-for-subscribers 5 > "$work/play.log" 2>&1 || fail "frlio play failed"

kill -INT "$echo_pid"
echo_rc=0; wait "$echo_pid" || echo_rc=$?
[ "$echo_rc" -eq 0 ] || fail "topic echo exited $echo_rc after SIGINT"
grep -q "frlio: odometry" "$work/echo.log" || fail "no /diagnostics echoed"
wait "$hz_pid" || fail "topic hz failed"
sleep 0.3  # the last scan
kill -INT "$run_pid"
run_rc=0; wait "$run_pid" || run_rc=$?
[ "$run_rc" -eq 0 ] || fail "frlio run exited $run_rc after SIGINT"
grep -q "SIGINT, shutting down" "$work/run.log" || fail "frlio run did not report the SIGINT"

# ~200 Hz: at least three one-second reports between 190 and 210 Hz.
good=$(awk '/average rate:/ { if ($3 >= 190 && $3 <= 210) n++ } END { print n + 0 }' "$work/hz.log")
[ "$good" -ge 3 ] || fail "topic hz /odom never showed ~200 Hz: $(grep 'average rate' "$work/hz.log" | tr '\n' ' ')"
[ -s "$work/run/run_report.json" ] || fail "no run_report.json"
odom=$(sed -n 's/.*"odometry_published": \([0-9]*\).*/\1/p' "$work/run/node_report.json")
# 7 s at 200 Hz minus the static init (~1.2 s): over 1000 outputs.
[ "${odom:-0}" -gt 1000 ] || fail "only ${odom:-0} /odom published"
grep -q '"missed": 0' "$work/run/run_report.json" || fail "missed outputs: $(grep missed "$work/run/run_report.json")"

# Ctrl-C stops an endless `play --loop` promptly and cleanly.
"$frlio" play "$work/flight" "${dds[@]}" --loop --wait-for-subscribers 0 > "$work/loop.log" 2>&1 &
loop_pid=$!
sleep 1.5
kill -INT "$loop_pid"
loop_rc=0; wait "$loop_pid" || loop_rc=$?
[ "$loop_rc" -eq 0 ] || fail "play --loop exited $loop_rc after SIGINT"
grep -q "published" "$work/loop.log" || fail "play --loop printed no summary"
echo "node_end_to_end: 1 passed, 0 failed ($(grep -c 'average rate' "$work/hz.log") hz reports, $odom /odom)"
