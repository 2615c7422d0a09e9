# How far each dropout run of dropout_study.sh is from the same flight replayed without the
# dropout, after the LiDAR returns: |p_dropout(t) − p_reference(t)| on the 200 Hz outputs (same
# stamps; both in their own map frames, which agree before the dropout). This separates what the
# dropout left from the estimator's own error there, which the ground-truth bar 2 L also sees.
# Prints the difference at the return and 0.1 / 0.2 / 0.5 / 1 / 2 / 3 s after it, and when it
# first stays under 5 mm for 0.5 s. Plain python.
# Usage: dropout_reference.py OUTDIR REMOVAL_S
import glob
import os
import sys


def load_tum(path):
    out = {}
    for line in open(path):
        if line.strip() and not line.startswith('#'):
            f = line.split()
            out[round(float(f[0]) * 1000)] = tuple(float(x) for x in f[1:4])  # key: ms
    return out


def main(outdir, removal_s):
    print("difference to the run without the dropout (cm) at s after the return:")
    print("%-18s %6s %6s %6s %6s %6s %6s %6s   %s" % ("case", "0", "0.1", "0.2", "0.5", "1", "2", "3",
                                                   "< 0.5 cm for 0.5 s from"))
    for case in sorted(glob.glob(os.path.join(outdir, "seed*_start*"))):
        name = os.path.basename(case)
        seed = name.split("_")[0][4:]
        start = float(name.split("start")[1])
        ref = os.path.join(outdir, "reference_seed" + seed, "replay", "odometry.tum")
        run = os.path.join(case, "replay", "odometry.tum")
        if not (os.path.exists(ref) and os.path.exists(run)):
            continue
        a, b = load_tum(run), load_tum(ref)
        # The dropout's times count from the first ground-truth pose (as `frlio eval --dropout`).
        gt = os.path.join(case, "flight", "ground_truth_imu.tum")
        with open(gt) as f:
            for line in f:
                if line.strip() and not line.startswith('#'):
                    first = round(float(line.split()[0]) * 1000)
                    break
        end_ms = first + round((start + removal_s) * 1000)

        def diff(ms):
            ks = [k for k in (ms, ms + 1, ms - 1, ms + 2, ms - 2) if k in a and k in b]
            if not ks:
                return None
            p, q = a[ks[0]], b[ks[0]]
            return sum((p[i] - q[i]) ** 2 for i in range(3)) ** 0.5

        cols = []
        for dt in (0, 0.1, 0.2, 0.5, 1, 2, 3):
            d = diff(end_ms + round(dt * 1000))
            cols.append("%6.2f" % (100 * d) if d is not None else "%6s" % "-")
        # First stamp from which the difference stays under 5 mm for 0.5 s (one pass).
        settled = None
        run_start = None
        for k in sorted(k for k in a if k >= end_ms and k in b):
            if diff(k) >= 0.005:
                run_start = None
                continue
            if run_start is None:
                run_start = k
            if k - run_start >= 500:
                settled = (run_start - end_ms) / 1000
                break
        print("%-18s %s   %s" % (name, " ".join(cols),
                                 "%.2f s" % settled if settled is not None else "not within the run"))


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]))
