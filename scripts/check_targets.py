#!/usr/bin/env python3
"""Checks a `make demo` result directory against the flight layer's and the estimator's targets.

Usage: check_targets.py RESULTS_DIR [--markdown OUT.md]

Reads the reports `scripts/demo.sh` writes (eval/, eval_dropout/, eval_vibration/ report.json and
ready/, ready_dropout/ run_report.json), prints one row per target (measured value, met or short)
and exits 1 if any target is short or any report is missing, 0 otherwise. `make regression` runs
the demo and then this check, so a change that costs accuracy, rate, latency or dropout behaviour
fails there. The targets are those of docs/RESULTS.md (issues #5 and #6); the timing rows depend on
the machine (a hypervisor's pauses show in the wall-interval σ).

Standard library only: it runs with any python3.
"""
import argparse
import json
import math
import os
import sys


class MissingReport(Exception):
    pass


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError as e:
        raise MissingReport(f"{path}: missing (did `make demo` finish?)") from e
    except json.JSONDecodeError as e:
        raise MissingReport(f"{path}: not valid JSON ({e})") from e


def estimate(report, label, path):
    for e in report.get("estimates", []):
        if e.get("label") == label:
            return e
    raise MissingReport(f"{path}: no estimate labelled '{label}'")


def field(obj, *keys):
    """obj[k0][k1]...; a missing key or a non-finite number raises MissingReport."""
    cur = obj
    for k in keys:
        try:
            cur = cur[k]
        except (KeyError, IndexError, TypeError) as e:
            raise MissingReport(f"report field {'.'.join(map(str, keys))} missing") from e
    if isinstance(cur, (int, float)) and not math.isfinite(cur):
        raise MissingReport(f"report field {'.'.join(map(str, keys))} is not finite")
    return cur


def collect(results):
    """Rows (target, measured text, met) for every target; MissingReport if a report is absent."""
    p_eval = os.path.join(results, "eval", "report.json")
    p_drop = os.path.join(results, "eval_dropout", "report.json")
    p_vib = os.path.join(results, "eval_vibration", "report.json")
    p_run = os.path.join(results, "ready", "run_report.json")
    p_run_drop = os.path.join(results, "ready_dropout", "run_report.json")
    ev, dr, vb = load(p_eval), load(p_drop), load(p_vib)
    run, run_drop = load(p_run), load(p_run_drop)

    rows = []

    def row(target, value, met, unit=""):
        rows.append((target, value if isinstance(value, str) else f"{value:.3g}{unit}", bool(met)))

    base = estimate(ev, "baseline", p_eval)
    ready = estimate(ev, "flight-ready", p_eval)
    ate_scan = 100 * field(base, "ate", "translation", "rmse_m")
    rpe_scan = 100 * field(base, "rpe", 0, "translation", "rmse_m")
    row("#5 scan-rate ATE RMSE <= 2 cm (demo flight)", ate_scan, ate_scan <= 2.0, " cm")
    row("#5 scan-rate RPE(1 s) <= 1.5 cm (demo flight)", rpe_scan, rpe_scan <= 1.5, " cm")

    for name, rep in (("flight", run), ("dropout flight", run_drop)):
        missed = field(rep, "missed")
        row(f"#6 outputs = IMU samples after init, {name} (missed)", f"{missed}", missed == 0)
    for name, rep in (("flight", run), ("dropout flight", run_drop)):
        p99 = field(rep, "imu_to_publish", "p99_us")
        row(f"#6 IMU->publish p99 <= 100 us, {name}", p99, p99 <= 100.0, " us")
    for name, rep in (("flight", run), ("dropout flight", run_drop)):
        sigma = field(rep, "publish_interval", "stddev_us") / 1000.0
        text = f"{sigma:.3g} ms"
        # Beside it, where the spread comes from: the same samples' arrival intervals (the
        # source's timing) and what the runtime adds to them. Context only; the target is σ.
        if "arrival_interval" in rep and "interval_added_stddev_us" in rep:
            source = field(rep, "arrival_interval", "stddev_us") / 1000.0
            added = field(rep, "interval_added_stddev_us") / 1000.0
            text += f" (arrivals {source:.3g} ms"
            schedule = rep.get("source_schedule_interval_stddev_us", -1)
            wakeups = rep.get("source_wakeup_added_stddev_us", -1)
            if isinstance(schedule, (int, float)) and isinstance(wakeups, (int, float)) \
                    and schedule >= 0 and wakeups >= 0:
                text += (f": the bag's schedule {schedule / 1000:.2g}, the player's wake-ups "
                         f"{wakeups / 1000:.2g}")
            text += f"; added by the runtime {added:.2g} ms)"
        row(f"#6 wall-interval sigma <= 0.3 ms, {name}", text, sigma <= 0.3)

    ate = 100 * field(ready, "ate", "translation", "rmse_m")
    rpe = 100 * field(ready, "rpe", 0, "translation", "rmse_m")
    row("#6 200 Hz ATE RMSE <= 2.5 cm", ate, ate <= 2.5, " cm")
    row("#6 200 Hz RPE(1 s) <= 1.5 cm", rpe, rpe <= 1.5, " cm")
    v = field(ready, "velocity_vs_mocap", "rmse_mps")
    row("#6 body-velocity RMSE <= 0.03 m/s per axis",
        " / ".join(f"{x:.3f}" for x in v) + " m/s", max(v) <= 0.03)

    single = estimate(vb, "single-step", p_vib)
    integ = estimate(vb, "integrated", p_vib)
    pp_single = field(single, "filter_noise", "raw_peak_to_peak_mps", 2)
    pp_integ = field(integ, "filter_noise", "raw_peak_to_peak_mps", 2)
    ratio = pp_integ / pp_single if pp_single > 0 else math.inf
    row("#6 unfiltered v_z p-p integrated <= 1/4 single_step (vibrating flight)",
        f"{pp_integ:.2f} / {pp_single:.2f} m/s = {ratio:.3f}x", ratio <= 0.25)

    ready_drop = estimate(dr, "flight-ready", p_drop)
    gap_ms = field(ready_drop, "header_intervals", "max_ms")
    backwards = field(ready_drop, "header_intervals", "non_increasing")
    row("#6 continuous output across the dropout (largest interval, backward stamps)",
        f"{gap_ms:.2f} ms, {backwards}", gap_ms <= 10.0 and backwards == 0)
    drops = field(ready_drop, "dropouts")
    if not drops or not drops[0].get("valid", False):
        raise MissingReport(f"{p_drop}: no valid dropout window")
    drift = field(drops[0], "drift_m")
    reconv = field(drops[0], "reconverge_s")
    # Counted in scan corrections: the second scan after the return ends 0.2 s after it, so its
    # correction reaches the output only after 0.2 s plus the processing time.
    scans = drops[0].get("reconverge_corrections")
    if scans is None:
        raise MissingReport(f"{p_drop}: no re-convergence scan count (odometry.csv not given?)")
    row("#6 drift across the 1.5 s dropout <= 0.15 m", drift, abs(drift) <= 0.15, " m")
    row("#6 back within 2 scans after LiDAR returns", f"{scans} scan corrections ({reconv:.3f} s)",
        scans <= 2)
    return rows


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="results directory of make demo (results/demo)")
    ap.add_argument("--markdown", help="also write the table to this file")
    args = ap.parse_args(argv)
    try:
        rows = collect(args.results)
    except MissingReport as e:
        print(f"check_targets: {e}", file=sys.stderr)
        return 1
    lines = ["| target | measured | |", "|---|---|---|"]
    lines += [f"| {t} | {v} | {'met' if m else '**short**'} |" for t, v, m in rows]
    met = sum(1 for _, _, m in rows if m)
    lines.append("")
    lines.append(f"{met} of {len(rows)} targets met")
    text = "\n".join(lines)
    print(text)
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    return 0 if met == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
