#!/usr/bin/python3
"""Prints the table of `make demo` next to the paper's real-robot figures (Mitchell et al. 2025, Table I).

usage: demo_table.py DIR [SCENARIO]   (DIR as sim/compare.sh writes it: ours/, paper/, ideal/SCENARIO/metrics.json;
                                       SCENARIO pin_pick_insert, the paper's experiment, or pin_insertion)
ours: the shipped config on the realistic plant (mean / worst over the seeds); paper: the paper's published
controller run as published (config/paper_code.yaml) on the same robots; ideal: ours on the controller's own
model. Prints whether the paper's controller is within x1.5 of its real RMSE (the simulator believable for
this task) and whether ours meets its target (every pin in on every robot, RMSE mean <= half the paper's
real figures); exit status 1 only when there is nothing to show (the scenario tests assert the targets).
"""
import json
import os
import sys

PAPER_CM = {"x": 0.41, "y": 0.53, "z": 1.20}


def load(out, column, scenario):
    try:
        with open(os.path.join(out, column, scenario, "metrics.json")) as f:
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
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        return 2
    out = sys.argv[1]
    scenario = sys.argv[2] if len(sys.argv) == 3 else "pin_pick_insert"
    ours, paper, ideal = (load(out, c, scenario) for c in ("ours", "paper", "ideal"))
    if ours is None:
        print("no %s/ours/%s/metrics.json" % (out, scenario))
        return 1
    seeds = int(ours.get("seeds", 1))
    print()
    title = "Pick, carry and insert the pin (the paper's experiment)" if scenario == "pin_pick_insert" else \
        "Pin insertion from the gripper"
    print("%s, 10 repetitions per robot; realistic plant: mean / worst over %d simulated robots" % (title, seeds))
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
    if paper is not None:
        ratios = [paper.get("rmse_cm_" + a, 0.0) / PAPER_CM[a] for a in "xyz"]
        within = all(2.0 / 3.0 <= r <= 1.5 for r in ratios)
        print("  the paper's controller against its real RMSE: x %.2f, y %.2f, z %.2f of it (believable within x1.5: %s)"
              % (ratios[0], ratios[1], ratios[2], "yes" if within else "no"))
    print("Per-robot files: %s/ours/%s/seed_<k>/ (metrics.json, log.csv, notes.txt)" % (out, scenario))
    return 0


if __name__ == "__main__":
    sys.exit(main())
