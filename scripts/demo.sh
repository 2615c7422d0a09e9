#!/usr/bin/env bash
# make demo: the paper's experiments on simulated flights.
#  1. simulate the 60 s arena figure-eight (vibrating IMU) and the same flight with 1.5 s of LiDAR
#     removed;
#  2. replay both through the baseline (scan-rate, FAST-LIO behaviour) and the flight-ready
#     (IMU-rate) modes — the flight-ready runs in real time through the threaded runtime, one flight
#     after the other;
#  3. evaluate against ground truth and print the comparison beside the paper's numbers.
set -euo pipefail
build="${1:-build}"
frlio="$build/apps/frlio"
out="results/demo"
duration="${DEMO_DURATION:-60}"
dropout_start="${DEMO_DROPOUT_START:-30}"
dropout_end="$(awk "BEGIN{print ${dropout_start} + 1.5}")"
rm -rf "$out"
mkdir -p "$out"
log() { printf '\n== %s\n' "$*"; }
# Waits for every background job and fails if any failed (plain `wait` ignores their status).
wait_all() { local pid; for pid in $(jobs -p); do wait "$pid"; done; }

# The simulator's default rotor vibration (1 m/s² per harmonic) gives single-step v_z only
# ~1.3 m/s peak-to-peak; the paper's real flight shows 6.6 m/s. The vibration study flies the same
# figure-eight at the paper's level (6 m/s² per harmonic: single-step 6.8 m/s here) as well.
paper_vibration="${DEMO_PAPER_VIBRATION:-6}"
log "simulating ${duration} s arena figure-eight flights (seed 1)"
"$frlio" sim --scene arena --trajectory figure8 --duration "$duration" --seed 1 --quiet \
  --out "$out/flight" &
"$frlio" sim --scene arena --trajectory figure8 --duration "$duration" --seed 1 --quiet \
  --lidar-dropout "${dropout_start}:1.5" --out "$out/flight_dropout" &
"$frlio" sim --scene arena --trajectory figure8 --duration "$duration" --seed 1 --quiet \
  --vibration-acc "$paper_vibration" --out "$out/flight_paper_vibration" &
wait_all
# The simulated bags (~0.4 GB) are written back to disk now, not during the real-time replays.
sync

# The real-time replays run one after another, each alone on the machine: two at once on 2 cores
# measure the contention, not the runtime. The IMU thread runs under SCHED_FIFO (a refusal is
# reported in the run report) and blocks between samples; the bag player, which stands in for the
# sensor's clock, runs under SCHED_FIFO below it on the same CPU (the last one), so a pushed sample
# wakes the IMU thread without a cross-CPU wake-up. DEMO_IMU_SPIN_US > 0 polls around each
# expected sample instead (the earlier default, 500). That CPU is kept from idling (a SCHED_IDLE
# spinner, --keep-cpu-awake): on this VM a sleeping thread's wake-up otherwise waits up to tens of
# ms for the halted virtual CPU to run again, and the player's late pushes were most of the
# wall-interval σ (docs/RESULTS.md, session 12). DEMO_KEEP_CPU_AWAKE=0 measures without it.
imu_spin_us="${DEMO_IMU_SPIN_US:-0}"
keep_awake=--keep-cpu-awake
[ "${DEMO_KEEP_CPU_AWAKE:-1}" = 0 ] && keep_awake=--no-keep-cpu-awake
realtime=(--realtime --imu-fifo --player-fifo --imu-spin-us "$imu_spin_us" "$keep_awake" --quiet
  --no-cloud)
log "replaying: flight-ready (real time, threaded; ${duration} s each, one after the other)"
"$frlio" replay "$out/flight" "${realtime[@]}" --out "$out/ready" > "$out/ready.log"
"$frlio" replay "$out/flight_dropout" "${realtime[@]}" --out "$out/ready_dropout" > "$out/ready_dropout.log"
log "replaying: baseline and single-step (deterministic)"
# Deterministic (modelled anchor latency): results do not depend on load, so these run in parallel.
"$frlio" replay "$out/flight" --flight --mode scan_rate --quiet --no-cloud --out "$out/baseline" > "$out/baseline.log" &
"$frlio" replay "$out/flight_dropout" --flight --mode scan_rate --quiet --no-cloud --out "$out/baseline_dropout" > "$out/baseline_dropout.log" &
"$frlio" replay "$out/flight" --flight --propagation single_step --quiet --no-cloud --out "$out/single_step" > "$out/single_step.log" &
wait_all
log "replaying: the vibration study (paper-level vibration; deterministic)"
vib="$out/flight_paper_vibration"
"$frlio" replay "$vib" --flight --propagation single_step --quiet --no-cloud --out "$out/vibration_single_step" > "$out/vibration_single_step.log" &
"$frlio" replay "$vib" --flight --quiet --no-cloud --out "$out/vibration_integrated" > "$out/vibration_integrated.log" &
wait_all

gt="$out/flight/ground_truth_imu.tum"
gt_vel="$out/flight/ground_truth_velocity.csv"
[ -f "$gt" ] || gt="$(ls "$out"/flight/*.tum | head -1)"
[ -f "$gt_vel" ] || gt_vel="$(ls "$out"/flight/*.csv | head -1)"

log "evaluating"
"$frlio" eval --est "$out/baseline/odometry.tum" --label baseline \
  --est "$out/ready/odometry.tum" --label flight-ready \
  --est "$out/single_step/odometry.tum" --label single-step \
  --est-vel "$out/baseline/odometry.csv" --est-vel "$out/ready/odometry.csv" \
  --est-vel "$out/single_step/odometry.csv" \
  --gt "$gt" --gt-vel "$gt_vel" --out "$out/eval" | tee "$out/eval.txt"
"$frlio" eval --est "$out/baseline_dropout/odometry.tum" --label baseline \
  --est "$out/ready_dropout/odometry.tum" --label flight-ready \
  --est-vel "$out/baseline_dropout/odometry.csv" --est-vel "$out/ready_dropout/odometry.csv" \
  --gt "$gt" --dropout "${dropout_start}:${dropout_end}" --out "$out/eval_dropout" | tee "$out/eval_dropout.txt"

log "vibration study: the same flight at the paper's vibration level (${paper_vibration} m/s² per rotor harmonic)"
"$frlio" eval --est "$out/vibration_single_step/odometry.tum" --label single-step \
  --est "$out/vibration_integrated/odometry.tum" --label integrated \
  --est-vel "$out/vibration_single_step/odometry.csv" --est-vel "$out/vibration_integrated/odometry.csv" \
  --gt "$vib/ground_truth_imu.tum" --gt-vel "$vib/ground_truth_velocity.csv" --no-plots \
  --out "$out/eval_vibration" | tee "$out/eval_vibration.txt"

log "real-time behaviour of the flight-ready run (threaded runtime)"
cat "$out/ready/run_report.md"
log "real-time behaviour of the flight-ready dropout run"
cat "$out/ready_dropout/run_report.md"

cat <<'PAPER'

== the paper's numbers (real flight, Jetson Orin NX) for comparison
| metric | baseline FAST-LIO | paper (flight-ready) |
|---|---|---|
| odometry interval mean / σ / p99 | 100.5 ms / 6.4 ms / 107.8 ms | 5.00 ms / 0.90 ms / 6.95 ms |
| ATE RMSE / median / max | 11.7 / 4.7 / 32.4 cm | 5.2 / 3.8 / 28.3 cm |
| RPE (1 s) | 4.9 cm | 2.4 cm |
| body velocity RMSE x, y / z | – (no twist) | 0.05 / 0.10 m/s |
| v_z peak-to-peak unfiltered → filtered | – | 6.6 → 2.1 m/s |
| drift across a 1.5 s LiDAR dropout | frozen | 0.49 m |
PAPER
log "targets (docs/RESULTS.md; \`make regression\` fails when one is short)"
python3 "$(dirname "$0")/check_targets.py" "$out" --markdown "$out/targets.md" || true
log "results in $out (plots in $out/eval and $out/eval_dropout)"
