# How far the flight layer's IMU-only output drifts with the time since the LiDAR went away, for
# the cases of dropout_study.sh. Drift at τ = |e(t0 + τ) − e(t0)|, e = output position − ground
# truth (zero-order hold on the 200 Hz output, ground truth interpolated), t0 = dropout start.
# Also prints the output's own position σ (√(var_x + var_y + var_z), odometry.csv) at τ, so the
# reported covariance can be compared with the drift it should bound. Plain python.
# Usage: dropout_growth.py OUTDIR REMOVAL_S
import bisect
import glob
import math
import os
import sys


def load_tum(path):
    return [[float(x) for x in line.split()] for line in open(path)
            if line.strip() and not line.startswith('#')]


def load_sigma(path):
    """(t_s, position σ) per output row of odometry.csv."""
    rows = []
    with open(path) as f:
        header = f.readline().strip().split(',')
        t, vx, vy, vz = (header.index(k) for k in ('t_ns', 'var_x', 'var_y', 'var_z'))
        for line in f:
            v = line.split(',')
            rows.append((float(v[t]) * 1e-9, math.sqrt(float(v[vx]) + float(v[vy]) + float(v[vz]))))
    return rows


def main():
    out, removal = sys.argv[1], float(sys.argv[2])
    taus = [t for t in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0) if t <= removal + 1e-9]
    drift = {t: [] for t in taus}
    sigma = {t: [] for t in taus}
    print('drift (m) after τ s without LiDAR: ' + ' '.join('%6.1f' % t for t in taus))
    for case in sorted(glob.glob(os.path.join(out, 'seed*_start*'))):
        start = float(case.rsplit('start', 1)[1])
        gt = load_tum(os.path.join(case, 'flight', 'ground_truth_imu.tum'))
        est = load_tum(os.path.join(case, 'replay', 'odometry.tum'))
        sig = load_sigma(os.path.join(case, 'replay', 'odometry.csv'))
        gt_t = [r[0] for r in gt]
        est_t = [r[0] for r in est]
        sig_t = [r[0] for r in sig]

        def error(t):
            r = est[max(0, bisect.bisect_right(est_t, t) - 1)]
            j = min(max(1, bisect.bisect_left(gt_t, r[0])), len(gt) - 1)
            a, b = gt[j - 1], gt[j]
            w = (r[0] - a[0]) / (b[0] - a[0])
            return [r[k] - (a[k] + (b[k] - a[k]) * w) for k in (1, 2, 3)]

        t0 = gt[0][0] + start
        e0 = error(t0)
        row = []
        for tau in taus:
            e = error(t0 + tau)
            d = math.sqrt(sum((e[k] - e0[k]) ** 2 for k in range(3)))
            drift[tau].append(d)
            sigma[tau].append(sig[max(0, bisect.bisect_right(sig_t, t0 + tau) - 1)][1])
            row.append(d)
        print('%-34s' % os.path.basename(case) + ' '.join('%6.3f' % d for d in row))
    if not drift[taus[0]]:
        sys.exit('dropout_growth.py: no cases in ' + out)
    print('%-34s' % 'max drift' + ' '.join('%6.3f' % max(drift[t]) for t in taus))
    print('%-34s' % 'mean drift' + ' '.join('%6.3f' % (sum(drift[t]) / len(drift[t])) for t in taus))
    print('%-34s' % 'mean reported position σ' +
          ' '.join('%6.3f' % (sum(sigma[t]) / len(sigma[t])) for t in taus))


if __name__ == '__main__':
    main()
