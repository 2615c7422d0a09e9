#!/usr/bin/env bash
# make accuracy: the estimator's accuracy table (issue #5 item 8) on the simulator's flights.
# For every scene × trajectory × IMU unit (g, m/s²) × LiDAR message rate (100 Hz packets, 10 Hz
# scans): `frlio sim` (fixed seed), `frlio replay` (deterministic, default config/mid360.yaml),
# `frlio eval` (default onset alignment), one row each in results/accuracy/table.md. The headline
# row is the 60 s arena figure-eight (g, 100 Hz packets).
#
# Usage: scripts/accuracy_table.sh [BUILD_DIR]
# Environment: ACC_DURATION (s, default 20), ACC_HEADLINE_DURATION (s, default 60),
#   ACC_SCENES, ACC_TRAJECTORIES (space-separated; default: all the simulator has),
#   ACC_JOBS (flights processed in parallel, default 1), ACC_SEED (default 1),
#   ACC_OUT (default results/accuracy), ACC_KEEP=1 keeps the bags, ACC_CONFIG (a YAML for
#   `frlio replay --config`; default: the built-in config/mid360.yaml).
set -euo pipefail
build="${1:-build}"
frlio="$build/apps/frlio"
[ -x "$frlio" ] || { echo "accuracy_table: $frlio not built" >&2; exit 1; }
py=/usr/bin/python3
out="${ACC_OUT:-results/accuracy}"
duration="${ACC_DURATION:-20}"
headline_duration="${ACC_HEADLINE_DURATION:-60}"
seed="${ACC_SEED:-1}"
jobs="${ACC_JOBS:-1}"
scenes="${ACC_SCENES:-arena warehouse corridor}"
trajectories="${ACC_TRAJECTORIES:-hover figure8 yaw_sweep aggressive takeoff_land}"
mkdir -p "$out/runs"

# One flight: sim → replay → eval; writes runs/NAME/row.json (the numbers of one table row).
run_one() {
  local scene="$1" traj="$2" unit="$3" rate="$4" dur="$5"
  local unit_tag="g"
  [ "$unit" = "m/s2" ] && unit_tag="ms2"
  local name="${scene}_${traj}_${unit_tag}_${rate}hz_${dur}s"
  local dir="$out/runs/$name"
  rm -rf "$dir"
  mkdir -p "$dir"
  if ! "$frlio" sim --scene "$scene" --trajectory "$traj" --duration "$dur" --seed "$seed" \
    --acc-unit "$unit" --lidar-rate "$rate" --quiet --out "$dir/bag" > "$dir/sim.log" 2>&1; then
    echo "{\"name\": \"$name\", \"error\": \"sim failed\"}" > "$dir/row.json"
    return 0
  fi
  local rc=0
  "$frlio" replay "$dir/bag" --quiet ${ACC_CONFIG:+--config "$ACC_CONFIG"} --out "$dir/replay" \
    > "$dir/replay.log" 2>&1 || rc=$?
  if [ "$rc" -eq 0 ]; then
    "$frlio" eval --est "$dir/replay/trajectory.tum" --gt "$dir/bag/ground_truth_imu.tum" \
      --no-plots --out "$dir/eval" > "$dir/eval.log" 2>&1 || rc=$?
  fi
  "$py" - "$dir" "$name" "$scene" "$traj" "$unit" "$rate" "$dur" "$rc" <<'EOF'
import csv, json, math, os, sys
d, name, scene, traj, unit, rate, dur, rc = sys.argv[1:]
row = {"name": name, "scene": scene, "trajectory": traj, "unit": unit,
       "rate_hz": int(float(rate)), "duration_s": float(dur), "rc": int(rc)}
scans = os.path.join(d, "replay", "scans.csv")
if os.path.exists(scans):
    with open(scans) as f:
        rows = list(csv.DictReader(f))
    # status 5 = ok, 6 = degraded (core::ScanStatus order)
    upd = [r for r in rows if int(float(r["status"])) in (5, 6)]
    row["scans"] = len(rows)
    row["updated"] = len(upd)
    row["degraded"] = sum(1 for r in upd if int(float(r["status"])) == 6)
    eig = sorted(float(r["min_eig_position"]) for r in upd)
    if eig:
        row["min_eig_pos_min"] = eig[0]
        row["min_eig_pos_median"] = eig[len(eig) // 2]
    facing = sorted(float(r["weak_axis_information"]) for r in upd)
    if facing:
        row["facing_info_min"] = facing[0]
        row["facing_info_median"] = facing[len(facing) // 2]
rep = os.path.join(d, "eval", "report.json")
if os.path.exists(rep):
    with open(rep) as f:
        e = json.load(f)["estimates"][0]
    row["ate_rmse_m"] = e["ate"]["translation"]["rmse_m"]
    row["ate_max_m"] = e["ate"]["translation"]["max_m"]
    rpe = [r for r in e["rpe"] if abs(r["delta_s"] - 1.0) < 1e-9]
    if rpe and rpe[0]["translation"]["count"] > 0:
        row["rpe1_rmse_m"] = rpe[0]["translation"]["rmse_m"]
with open(os.path.join(d, "row.json"), "w") as f:
    json.dump(row, f)
EOF
  [ "${ACC_KEEP:-0}" = "1" ] || rm -rf "$dir/bag"/*.mcap "$dir/bag"/*.db3 "$dir/replay/map.pcd"
  echo "done $name"
}
export -f run_one
export frlio py out seed

list="$out/flights.txt"
: > "$list"
echo "arena figure8 g 100 $headline_duration" >> "$list"
for scene in $scenes; do
  for traj in $trajectories; do
    for unit in g m/s2; do
      for rate in 100 10; do
        echo "$scene $traj $unit $rate $duration" >> "$list"
      done
    done
  done
done
start=$(date +%s)
xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ < "$list"
elapsed=$(($(date +%s) - start))

"$py" - "$out" "$list" "$elapsed" "$seed" <<'EOF'
import json, os, sys
out, lst, elapsed, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
ATE_TARGET, RPE_TARGET, DIVERGED_M = 0.02, 0.015, 0.5
rows = []
for line in open(lst):
    scene, traj, unit, rate, dur = line.split()
    tag = "ms2" if unit == "m/s2" else "g"
    name = f"{scene}_{traj}_{tag}_{rate}hz_{dur}s"
    p = os.path.join(out, "runs", name, "row.json")
    rows.append(json.load(open(p)) if os.path.exists(p) else {"name": name, "error": "missing"})

def cm(v):
    return "–" if v is None else f"{100 * v:.2f}"

def verdict(r):
    # Diverged: replay failed, no evaluation, an error above 0.5 m, or < 90 % of scans updated.
    if "ate_max_m" not in r or r.get("rc", 1) != 0:
        return True
    return r["ate_max_m"] > DIVERGED_M or r.get("updated", 0) < 0.9 * max(1, r.get("scans", 0) - 2)

lines = ["| scene | trajectory | s | unit | LiDAR msgs | ATE RMSE cm | RPE 1 s cm | max cm | "
         "diverged | updated / scans | degraded | weak-axis facing info (min / median) | "
         "min eig pos (min / median) | targets |",
         "|---|---|---:|---|---|---:|---:|---:|---|---:|---:|---:|---:|---|"]
met = 0
for r in rows:
    if "error" in r:
        lines.append(f"| {r['name']} | {r['error']} |" + " |" * 12)
        continue
    div = verdict(r)
    ate, rpe = r.get("ate_rmse_m"), r.get("rpe1_rmse_m")
    ok = (not div) and ate is not None and ate <= ATE_TARGET and rpe is not None and rpe <= RPE_TARGET
    met += ok
    eig = (f"{r['min_eig_pos_min']:.1f} / {r['min_eig_pos_median']:.1f}"
           if "min_eig_pos_min" in r else "–")
    facing = (f"{r['facing_info_min']:.1f} / {r['facing_info_median']:.1f}"
              if "facing_info_min" in r else "–")
    msgs = "100 Hz packets" if r["rate_hz"] == 100 else "10 Hz scans"
    lines.append(
        f"| {r['scene']} | {r['trajectory']} | {r['duration_s']:g} | {r['unit']} | {msgs} | "
        f"{cm(ate)} | {cm(rpe)} | {cm(r.get('ate_max_m'))} | {'**yes**' if div else 'no'} | "
        f"{r.get('updated', 0)} / {r.get('scans', 0)} | {r.get('degraded', 0)} | {facing} | {eig} | "
        f"{'met' if ok else 'short'} |")
head = [
    "# Accuracy table (issue #5 item 8)", "",
    f"`scripts/accuracy_table.sh` (seed {seed}, default `config/mid360.yaml`, vibrating IMU as "
    "`frlio sim` defaults), "
    f"{len(rows)} flights in {elapsed} s wall. ATE/RPE from `frlio eval` (onset alignment, "
    "scan-rate trajectory vs the 200 Hz IMU-frame ground truth). Targets: ATE RMSE ≤ 2 cm, "
    "RPE(1 s) ≤ 1.5 cm, no divergence (max error ≤ 0.5 m, ≥ 90 % of scans updated). "
    "'min eig pos' is the smallest eigenvalue of the position block of HᵀH per scan (unweighted, "
    "Σ n nᵀ over effective points), 'weak-axis facing info' the Σ (n·axis)² of the points whose "
    "plane faces that eigenvector within 60° (docs/estimator.md): minimum and median over the "
    "updated scans; a scan is 'degraded' when the facing information is below "
    "`degeneracy_min_facing_information` on `degeneracy_confirm_scans` scans in a row (and stays "
    "so until as many are above).", "",
    f"Rows meeting both targets: {met} of {len(rows)}.", ""]
text = "\n".join(head + lines) + "\n"
open(os.path.join(out, "table.md"), "w").write(text)
print(text)
EOF
