#!/usr/bin/python3
"""Plots of one compliant_sim run: DIR/log.csv -> DIR/tool_error.png, DIR/joint_torques.png, DIR/forces.png.

usage: plot_run.py DIR [--title TITLE]
Needs matplotlib (Debian: python3-matplotlib); without it, prints a notice and exits 0.
"""
import csv
import os
import sys


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        return 2
    out = args[0]
    title = args[args.index("--title") + 1] if "--title" in args else os.path.basename(out.rstrip("/"))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_run.py: matplotlib is not installed (apt install python3-matplotlib); plots skipped")
        return 0
    path = os.path.join(out, "log.csv")
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = {name: i for i, name in enumerate(header)}
        rows = [[float(x) for x in r] for r in reader]
    if not rows:
        print("plot_run.py: %s is empty" % path)
        return 1
    col = lambda name: [r[cols[name]] for r in rows]
    runs = col("run")
    t = col("t")
    # Concatenate repetitions on one time axis.
    offset, last_run, tt = 0.0, runs[0], []
    duration = max(t) + (t[1] - t[0] if len(t) > 1 else 0.0)
    for r, x in zip(runs, t):
        if r != last_run:
            offset += duration
            last_run = r
        tt.append(x + offset)
    arms = [a for a in ("left", "right") if "%s.tool_x" % a in cols]
    files = []

    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(10, 7))
    for ax, axis in zip(axes, "xyz"):
        for arm in arms:
            e = [1000.0 * (a - d) for a, d in zip(col("%s.tool_%s" % (arm, axis)), col("%s.tool_d_%s" % (arm, axis)))]
            ax.plot(tt, e, lw=0.8, label=arm)
        ax.set_ylabel("%s error [mm]" % axis)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title("%s: tool position error, actual FK(q) - commanded FK(q*)" % title)
    axes[-1].set_xlabel("time [s]" + (" (repetitions back to back)" if len(set(runs)) > 1 else ""))
    fig.tight_layout()
    files.append(os.path.join(out, "tool_error.png"))
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(len(arms), 1, sharex=True, figsize=(10, 3.2 * len(arms)), squeeze=False)
    for ax, arm in zip(axes[:, 0], arms):
        for j in range(7):
            ax.plot(tt, col("%s.tau.%d" % (arm, j)), lw=0.8, label="J%d" % (j + 1))
        ax.set_ylabel("%s command [N m]" % arm)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(loc="upper right", ncol=7, fontsize=8)
    axes[0, 0].set_title("%s: joint torque commands" % title)
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    files.append(os.path.join(out, "joint_torques.png"))
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, 1, figsize=(10, 3.5))
    for name, label in (("contact_fx", "contact x"), ("contact_fy", "contact y"), ("contact_fz", "contact z (MuJoCo)"),
                        ("f_est_z", "z estimated from joint torques"), ("applied_fx", "applied x"),
                        ("applied_fy", "applied y"), ("applied_fz", "applied z")):
        v = col(name)
        if any(abs(x) > 1e-9 for x in v):
            ax.plot(tt, v, lw=0.8, label=label)
    ax.set_ylabel("force [N]")
    ax.set_xlabel("time [s]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("%s: applied and contact forces" % title)
    fig.tight_layout()
    files.append(os.path.join(out, "forces.png"))
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    print("plots: " + ", ".join(files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
