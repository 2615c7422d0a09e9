#!/usr/bin/env python3
"""Tests scripts/check_targets.py on result directories written here: every target met, each
target regressed alone, a missing report and a non-finite value."""
import copy
import io
import json
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
import check_targets  # noqa: E402


def eval_estimate(label, ate_m, rpe_m, v_rmse=(0.003, 0.003, 0.009), raw_pp_z=0.5):
    return {
        "label": label,
        "ate": {"translation": {"rmse_m": ate_m}},
        "rpe": [{"delta_s": 1, "translation": {"rmse_m": rpe_m}}],
        "velocity_vs_mocap": {"rmse_mps": list(v_rmse)},
        "filter_noise": {"raw_peak_to_peak_mps": [2.9, 2.8, raw_pp_z]},
        "header_intervals": {"max_ms": 5.1, "non_increasing": 0},
        "dropouts": [],
    }


def run_report(p99_us=30.0, sigma_us=200.0, missed=0):
    return {
        "missed": missed,
        "imu_to_publish": {"p99_us": p99_us},
        "publish_interval": {"stddev_us": sigma_us},
    }


def good_reports():
    dropout = eval_estimate("flight-ready", 0.019, 0.009)
    # Two corrections after the return, the second one reaching the output 10 ms after its scan.
    dropout["dropouts"] = [{"valid": True, "drift_m": -0.003, "reconverge_s": 0.21,
                            "reconverge_corrections": 2}]
    return {
        "eval/report.json": {
            "estimates": [
                eval_estimate("baseline", 0.019, 0.009, v_rmse=(0.8, 0.8, 0.09)),
                eval_estimate("flight-ready", 0.020, 0.009),
                eval_estimate("single-step", 0.021, 0.009),
            ]
        },
        "eval_dropout/report.json": {
            "estimates": [eval_estimate("baseline", 0.018, 0.009), dropout]
        },
        "eval_vibration/report.json": {
            "estimates": [
                eval_estimate("single-step", 0.047, 0.013, raw_pp_z=6.77),
                eval_estimate("integrated", 0.027, 0.010, raw_pp_z=0.52),
            ]
        },
        "ready/run_report.json": run_report(),
        "ready_dropout/run_report.json": run_report(),
    }


def write(root, reports):
    for rel, obj in reports.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            if isinstance(obj, str):
                f.write(obj)
            else:
                json.dump(obj, f)


def run(reports):
    with tempfile.TemporaryDirectory() as root:
        write(root, reports)
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            rc = check_targets.main([root])
        return rc, out.getvalue(), err.getvalue()


class CheckTargets(unittest.TestCase):
    def test_all_met_exits_zero(self):
        rc, out, _ = run(good_reports())
        self.assertEqual(rc, 0)
        self.assertIn("15 of 15 targets met", out)
        self.assertNotIn("short", out)

    def test_each_regression_alone_is_caught(self):
        def set_drift(r):
            r["eval_dropout/report.json"]["estimates"][1]["dropouts"][0]["drift_m"] = -0.2

        def set_reconv(r):
            r["eval_dropout/report.json"]["estimates"][1]["dropouts"][0].update(
                reconverge_s=0.31, reconverge_corrections=3)

        def set_gap(r):
            r["eval_dropout/report.json"]["estimates"][1]["header_intervals"]["max_ms"] = 40.0

        def set_backwards(r):
            r["eval_dropout/report.json"]["estimates"][1]["header_intervals"]["non_increasing"] = 1

        def set_vz(r):
            r["eval_vibration/report.json"]["estimates"][1]["filter_noise"][
                "raw_peak_to_peak_mps"][2] = 2.0

        cases = {
            "scan-rate ATE": lambda r: r["eval/report.json"]["estimates"][0]["ate"][
                "translation"].update(rmse_m=0.021),
            "scan-rate RPE": lambda r: r["eval/report.json"]["estimates"][0]["rpe"][0][
                "translation"].update(rmse_m=0.016),
            "200 Hz ATE": lambda r: r["eval/report.json"]["estimates"][1]["ate"][
                "translation"].update(rmse_m=0.026),
            "200 Hz RPE": lambda r: r["eval/report.json"]["estimates"][1]["rpe"][0][
                "translation"].update(rmse_m=0.016),
            "body-velocity": lambda r: r["eval/report.json"]["estimates"][1].update(
                velocity_vs_mocap={"rmse_mps": [0.003, 0.031, 0.009]}),
            "missed": lambda r: r["ready_dropout/run_report.json"].update(missed=3),
            "p99": lambda r: r["ready/run_report.json"]["imu_to_publish"].update(p99_us=101.0),
            "sigma": lambda r: r["ready/run_report.json"]["publish_interval"].update(
                stddev_us=301.0),
            "drift": set_drift,
            "reconverge": set_reconv,
            "gap": set_gap,
            "backwards": set_backwards,
            "v_z": set_vz,
        }
        for name, mutate in cases.items():
            with self.subTest(name):
                reports = copy.deepcopy(good_reports())
                mutate(reports)
                rc, out, _ = run(reports)
                self.assertEqual(rc, 1)
                self.assertIn("14 of 15 targets met", out)
                self.assertEqual(out.count("**short**"), 1)

    def test_sigma_row_names_the_arrivals_and_the_added_spread_when_reported(self):
        reports = good_reports()
        reports["ready/run_report.json"].update(
            publish_interval={"stddev_us": 339.4}, arrival_interval={"stddev_us": 339.1},
            interval_added_stddev_us=6.2)
        rc, out, _ = run(reports)
        self.assertEqual(rc, 1)  # the context does not change the verdict: 0.339 ms is short
        line = next(l for l in out.splitlines() if "sigma <= 0.3 ms, flight |" in l)
        self.assertIn("0.339 ms (arrivals 0.339 ms; added by the runtime 0.0062 ms)", line)
        self.assertIn("**short**", line)
        reports["ready/run_report.json"].update(source_schedule_interval_stddev_us=81.7,
                                                source_wakeup_added_stddev_us=329.0)
        _, out, _ = run(reports)
        line = next(l for l in out.splitlines() if "sigma <= 0.3 ms, flight |" in l)
        self.assertIn("(arrivals 0.339 ms: the bag's schedule 0.082, the player's wake-ups 0.33; "
                      "added by the runtime 0.0062 ms)", line)

    def test_missing_report_is_an_error_naming_it(self):
        reports = good_reports()
        del reports["ready_dropout/run_report.json"]
        rc, out, err = run(reports)
        self.assertEqual(rc, 1)
        self.assertIn("ready_dropout", err)
        self.assertIn("missing", err)

    def test_a_dropout_without_the_scan_count_is_an_error(self):
        reports = good_reports()
        reports["eval_dropout/report.json"]["estimates"][1]["dropouts"][0][
            "reconverge_corrections"] = None
        rc, _, err = run(reports)
        self.assertEqual(rc, 1)
        self.assertIn("scan count", err)

    def test_corrupt_and_non_finite_reports_are_errors(self):
        reports = good_reports()
        reports["eval/report.json"] = "{not json"
        rc, _, err = run(reports)
        self.assertEqual(rc, 1)
        self.assertIn("not valid JSON", err)
        reports = good_reports()
        reports["ready/run_report.json"]["imu_to_publish"]["p99_us"] = float("nan")
        rc, _, err = run(reports)
        self.assertEqual(rc, 1)
        self.assertIn("not finite", err)

    def test_a_missing_estimate_label_is_an_error(self):
        reports = good_reports()
        reports["eval_vibration/report.json"]["estimates"].pop()
        rc, _, err = run(reports)
        self.assertEqual(rc, 1)
        self.assertIn("integrated", err)


if __name__ == "__main__":
    unittest.main()
