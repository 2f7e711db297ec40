#!/usr/bin/python3
"""Prints the pin-insertion RMSE table of a compliant_sim run next to the paper's (Mitchell et al. 2025, Table I).

usage: demo_table.py DIR        (DIR holds metrics.json from `compliant_sim run scenarios/pin_insertion.yaml`)
"""
import json
import os
import sys

PAPER_CM = {"x": 0.41, "y": 0.53, "z": 1.20}


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    print()
    print("Pin insertion, RMSE of the commanded vs actual tool position [cm]")
    print("  %-6s %10s %12s %14s" % ("axis", "paper", "simulation", "target (<= 1/2)"))
    ok = True
    for axis in "xyz":
        sim = m.get("rmse_cm_" + axis)
        goal = PAPER_CM[axis] / 2
        good = sim is not None and sim <= goal
        ok = ok and good
        print("  %-6s %10.2f %12s %11.3f %s" % (axis, PAPER_CM[axis], "%.3f" % sim if sim is not None else "-", goal,
                                                "ok" if good else "MISSED"))
    runs = int(m.get("runs", 0))
    rate = m.get("success_rate")
    if rate is not None:
        print("  insertions: %d/%d (paper: 10/10)" % (round(rate * runs), runs))
    for key, label in (("insertion_depth_mm", "mean insertion depth [mm]"),
                       ("max_contact_force_n", "max contact force [N]"),
                       ("searches", "repetitions that needed the spiral search"),
                       ("realtime_factor", "simulated s per wall s"),
                       ("controller_us_p99", "controller time p99 [us]")):
        if key in m:
            print("  %-42s %g" % (label, m[key]))
    plots = [p for p in ("tool_error.png", "joint_torques.png", "forces.png") if os.path.exists(os.path.join(out, p))]
    if plots:
        print("Plots: " + ", ".join(os.path.join(out, p) for p in plots))
    else:
        print("Plots: none (python3-matplotlib missing?)")
    print("Log: %s, metrics: %s" % (os.path.join(out, "log.csv"), os.path.join(out, "metrics.json")))
    return 0 if ok and rate == 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
