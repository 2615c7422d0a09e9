# What the estimate does while the vehicle still stands, from a `frlio replay` output directory and
# the flight's ground truth (plain python3):
#   standstill.py REPLAY_DIR FLIGHT_DIR
# Prints the estimated z change from the first pose to the last pose before the vehicle has moved
# 5 mm (minus the true change; the world frame starts at the init pose), the largest |z - z0| in
# that span, and, when scans.csv has the `standstill` column, when the hold's last scan ended
# against the first true motion (1 mm or 1 mrad from the first pose).
import csv
import math
import sys


def load_tum(path):
    return [[float(x) for x in l.split()] for l in open(path) if l.strip() and not l.startswith('#')]


def first_motion(gt, dist_m, angle_rad):
    g0 = gt[0]
    for g in gt:
        dot = min(1.0, abs(sum(a * b for a, b in zip(g[4:8], g0[4:8]))))
        if math.dist(g[1:4], g0[1:4]) > dist_m or 2.0 * math.acos(dot) > angle_rad:
            return g
    return gt[-1]


replay, flight = sys.argv[1], sys.argv[2]
gt = load_tum(flight + '/ground_truth_imu.tum')
est = load_tum(replay + '/trajectory.tum')
moved = first_motion(gt, 0.005, math.inf)
standing = [e for e in est if e[0] <= moved[0]]
e0, e1 = standing[0], standing[-1]
gt_at = lambda t: min(gt, key=lambda g: abs(g[0] - t))
dz = (e1[3] - e0[3]) - (gt_at(e1[0])[3] - gt_at(e0[0])[3])
max_dz = max(abs(e[3] - e0[3]) for e in standing)
print('standing %.1f s: z change %.2f cm, max |z - z0| %.2f cm' %
      (e1[0] - e0[0], 100 * dz, 100 * max_dz))
with open(replay + '/scans.csv') as f:
    rows = list(csv.DictReader(f))
if rows and 'standstill' in rows[0]:
    held = [float(r['t_s']) for r in rows if float(r['standstill']) > 0]
    onset = first_motion(gt, 0.001, 0.001)[0]
    if held:
        print('hold: %d scans, the last ended %+.2f s from the first true motion' %
              (len(held), held[-1] - onset))
    else:
        print('hold: no scan held')
