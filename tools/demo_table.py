#!/usr/bin/python3
"""Prints the pin-insertion table of `make demo` next to the paper's (Mitchell et al. 2025, Table I).

usage: demo_table.py DIR      (DIR as sim/compare.sh writes it: ours/, paper/, ideal/pin_insertion/metrics.json)
ours: the shipped config on the realistic plant (mean / worst over the seeds); paper: the paper's published
controller (config/paper_code.yaml) on the same robots; ideal: ours on the controller's own model.
Prints whether ours meets issue 10's targets (every pin in on every robot, RMSE mean <= half the paper's);
exit status 1 only when there is nothing to show (the scenario tests in `make test` assert the targets).
"""
import json
import os
import sys

PAPER_CM = {"x": 0.41, "y": 0.53, "z": 1.20}


def load(out, column):
    try:
        with open(os.path.join(out, column, "pin_insertion", "metrics.json")) as f:
            return json.load(f)
    except OSError:
        return None


def cell(m, key, fmt="%.3f"):
    if m is None or key not in m:
        return "-"
    if key + "_worst" in m:
        return (fmt + " / " + fmt) % (m[key], m[key + "_worst"])
    return fmt % m[key]


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    ours, paper, ideal = load(out, "ours"), load(out, "paper"), load(out, "ideal")
    if ours is None:
        print("no %s/ours/pin_insertion/metrics.json" % out)
        return 1
    seeds = int(ours.get("seeds", 1))
    print()
    print("Pin insertion, 10 repetitions per robot; realistic plant: mean / worst over %d simulated robots" % seeds)
    row = "  %-26s %-12s %-22s %-22s %-10s"
    print(row % ("", "paper, real", "paper's ctrl, realistic", "ours, realistic", "ours, ideal"))
    ok = ours.get("success_rate_worst", ours.get("success_rate")) == 1.0
    for axis in "xyz":
        key = "rmse_cm_" + axis
        ok = ok and ours.get(key, 1e9) <= PAPER_CM[axis] / 2
        print(row % ("RMSE %s [cm]" % axis, "%.2f" % PAPER_CM[axis], cell(paper, key), cell(ours, key),
                     cell(ideal, key)))
    print(row % ("success rate", "1.0", cell(paper, "success_rate", "%.2f"), cell(ours, "success_rate", "%.2f"),
                 cell(ideal, "success_rate", "%.2f")))
    for key, label in (("max_contact_force_n", "max contact force [N]"), ("searches", "spiral searches"),
                       ("fast_torque_rms_nm", "τ_J RMS above 10 Hz [N·m]"), ("realtime_factor", "× real time")):
        print(row % (label, "-", cell(paper, key, "%.3g"), cell(ours, key, "%.3g"), cell(ideal, key, "%.3g")))
    print("  target (ours): every pin in on every robot, RMSE mean <= half the paper's (0.205 / 0.265 / 0.60 cm): %s"
          % ("met" if ok else "MISSED"))
    print("Per-robot files: %s/ours/pin_insertion/seed_<k>/ (metrics.json, log.csv, notes.txt)" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
