#!/usr/bin/env bash
# `frlio play` on loopback, checked from the subscriber side with `frlio topic list|hz`:
# topic names and types, message counts, recorded timing at --rate 1 and --rate 2, --topics
# filtering, and the clear error when nobody publishes a topic.
# Usage: play_test.sh FRLIO_BINARY WORK_DIR
set -euo pipefail
frlio="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "cli_play: FAILED: $*" >&2; exit 1; }
# shellcheck source=../cli/claim_dds_domain.sh
source "$(dirname "$0")/claim_dds_domain.sh" || fail "no free DDS domain in 201..232"
net=(--localhost --domain "$domain")
started=()
cleanup() { for pid in "${started[@]}"; do kill "$pid" 2> /dev/null || true; done; }
trap cleanup EXIT

"$frlio" sim --scene arena --trajectory figure8 --duration 2 --seed 5 --quiet --out "$work/flight"
info="$("$frlio" bag info "$work/flight")"
count_of() { sed -n "s#.*Topic: $1 | .*| Count: \([0-9]*\) |.*#\1#p" <<< "$info"; }
imu_count=$(count_of /livox/imu)
lidar_count=$(count_of /livox/lidar)
duration_s=$(sed -n 's/^Duration: *\([0-9.]*\)s$/\1/p' <<< "$info")
bag_imu_hz=$(sed -n 's#.*Topic: /livox/imu | .*| Rate: \([0-9.]*\) Hz#\1#p' <<< "$info")
[ -n "$imu_count" ] && [ "$imu_count" -gt 300 ] || fail "bag has ${imu_count:-no} IMU messages"
[ -n "$lidar_count" ] && [ "$lidar_count" -gt 10 ] || fail "bag has ${lidar_count:-no} LiDAR messages"
[ -n "$bag_imu_hz" ] || fail "bag info shows no IMU rate"
# `topic hz` runs until SIGTERM (then prints its total and exits 0) or --duration, a hard bound.
start_hz() {  # TOPIC OUT
  "$frlio" topic hz "$1" --window 100000 --duration 30 --discover-timeout 10 "${net[@]}" > "$2" 2>&1 &
  hz_pid=$!
  started+=($hz_pid)
}
stop_hz() {  # after play ended: let the last samples arrive, then stop
  sleep 1.1  # hz prints every second: one print then covers the whole playback
  kill -TERM "$hz_pid"
  wait "$hz_pid" || fail "topic hz failed: $(cat "$1")"
}

# 1. Names and types as DDS discovery shows them while the bag loops.
"$frlio" play "$work/flight" --loop --wait-for-subscribers 0 "${net[@]}" > "$work/loop.log" 2>&1 &
started+=($!)
"$frlio" topic list -t --wait 1.5 "${net[@]}" > "$work/list.txt"
kill "${started[-1]}"
for expect in "/livox/imu [sensor_msgs/msg/Imu]" "/livox/lidar [livox_ros_driver2/msg/CustomMsg]"; do
  grep -qF -- "$expect" "$work/list.txt" || fail "topic list lacks '$expect': $(cat "$work/list.txt")"
done

# 2./3. Counts and timing: the subscriber starts first, play waits for it, then plays at --rate K.
# Checked: every IMU message arrives; the receive rate is within 10 % of the recorded rate times K
# (hz averages over the whole run: window > count); play's wall time is within 10 % of D / K.
check_rate() {
  local rate="$1" tag="rate$1"
  start_hz /livox/imu "$work/$tag.hz"
  "$frlio" play "$work/flight" --rate "$rate" --wait-for-subscribers 10 "${net[@]}" \
    > "$work/$tag.play" 2> "$work/$tag.play.err" || fail "play --rate $rate failed: $(cat "$work/$tag.play.err")"
  stop_hz "$work/$tag.hz"
  grep -q "warning" "$work/$tag.play.err" && fail "play warned: $(cat "$work/$tag.play.err")"
  grep -qE "/livox/imu +sensor_msgs/msg/Imu +published $imu_count\b" "$work/$tag.play" ||
    fail "play did not publish $imu_count IMU messages: $(cat "$work/$tag.play")"
  grep -qE "/livox/lidar +livox_ros_driver2/msg/CustomMsg +published $lidar_count\b" "$work/$tag.play" ||
    fail "play did not publish $lidar_count LiDAR messages: $(cat "$work/$tag.play")"
  local got
  got=$(sed -n 's/^received \([0-9]*\) messages on \/livox\/imu$/\1/p' "$work/$tag.hz")
  [ "$got" = "$imu_count" ] || fail "--rate $rate: hz received ${got:-none} of $imu_count IMU messages"
  local hz wall
  hz=$(sed -n 's/^average rate: \([0-9.]*\)$/\1/p' "$work/$tag.hz" | tail -1)
  wall=$(sed -n 's/^published [0-9]* messages in \([0-9.]*\) s.*/\1/p' "$work/$tag.play")
  awk -v hz="$hz" -v want="$bag_imu_hz" -v r="$rate" 'BEGIN { e = hz / (want * r) - 1;
      exit !(e < 0.10 && e > -0.10) }' || fail "--rate $rate: IMU at $hz Hz, recorded $bag_imu_hz Hz x $rate"
  awk -v w="$wall" -v d="$duration_s" -v r="$rate" 'BEGIN { e = w / (d / r) - 1;
      exit !(e < 0.10 && e > -0.10) }' || fail "--rate $rate: played in $wall s, bag is $duration_s s / $rate"
  echo "cli_play: --rate $rate: $got/$imu_count IMU received at $hz Hz (recorded $bag_imu_hz Hz), played in $wall s (bag $duration_s s)"
}
check_rate 1
check_rate 2

# 4. --topics: only the IMU is played; a subscriber of the LiDAR topic finds no publisher and
#    says so with a non-zero exit.
"$frlio" play "$work/flight" --topics /livox/imu --wait-for-subscribers 10 "${net[@]}" \
  > "$work/filter.play" 2>&1 &
play_pid=$!
started+=($play_pid)
if "$frlio" topic hz /livox/lidar --duration 1 --discover-timeout 1 "${net[@]}" > "$work/none.hz" 2>&1; then
  fail "hz on an unplayed topic succeeded: $(cat "$work/none.hz")"
fi
grep -q "no publisher of /livox/lidar found within 1.0 s" "$work/none.hz" ||
  fail "no clear no-publisher message: $(cat "$work/none.hz")"
start_hz /livox/imu "$work/filter.hz"
wait "$play_pid" || fail "play --topics failed: $(cat "$work/filter.play")"
stop_hz "$work/filter.hz"
grep -qE "/livox/lidar +skipped: not selected" "$work/filter.play" || fail "LiDAR not skipped: $(cat "$work/filter.play")"
grep -q "^published $imu_count messages" "$work/filter.play" || fail "--topics published more than the IMU: $(cat "$work/filter.play")"
grep -q "^received $imu_count messages on /livox/imu" "$work/filter.hz" || fail "filtered IMU count: $(cat "$work/filter.hz")"
echo "cli_play: 4 passed, 0 failed"
