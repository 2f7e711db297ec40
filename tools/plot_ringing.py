#!/usr/bin/python3
"""The joint torque the sensors read on the realistic plant, the paper's controller beside ours (the README's
ringing figure): one joint of one arm from two compliant_sim runs of the same scenario.

usage: plot_ringing.py PAPER_DIR OURS_DIR OUT.png [--arm right] [--joint 3] [--from 1.0] [--to 3.0]
PAPER_DIR, OURS_DIR hold log.csv (a run with log_decimation 1, so the 20-30 Hz ringing is resolved).
"""
import csv
import sys


def series(path, column, t0, t1):
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        i_t, i_c = header.index("t"), header.index(column)
        rows = [(float(r[i_t]), float(r[i_c])) for r in reader]
    return [t for t, _ in rows if t0 <= t <= t1], [v for t, v in rows if t0 <= t <= t1]


def main():
    args = sys.argv[1:]
    if len(args) < 3:
        print(__doc__)
        return 2
    opt = {k: args[args.index(k) + 1] for k in ("--arm", "--joint", "--from", "--to") if k in args}
    arm, joint = opt.get("--arm", "right"), int(opt.get("--joint", "3"))
    t0, t1 = float(opt.get("--from", "1.0")), float(opt.get("--to", "3.0"))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    column = "%s.tau_J.%d" % (arm, joint)
    fig, ax = plt.subplots(figsize=(8, 3.2))
    for d, label in ((args[0], "paper's controller (link angle fed back)"),
                     (args[1], "ours (motor angle from the torque sensor)")):
        t, v = series(d + "/log.csv", column, t0, t1)
        ax.plot(t, v, lw=0.8, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("τ_J, %s joint %d [N·m]" % (arm, joint + 1))
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
