#!/usr/bin/python3
"""The comparison tables of docs/results.md from the folders sim/compare.sh writes.

usage: compare_table.py OUT [PLANT]   (OUT holds ours/, paper/, ideal/, one folder per scenario in each;
                                      PLANT names the column, default "realistic", e.g. "stick_slip")
One markdown table per experiment: the paper's real-robot figure where it has one (Mitchell et al. 2025,
Table I), the paper's controller as published (config/paper_code.yaml) on the plant, ours on the plant (mean
/ worst over the seeds), ours on the ideal plant; plus fast_torque_rms_nm, the false positives, the cycles at
the rate limit in free motion and the faults.
    sim/stiffness_sweep.sh's OUT: compare_table.py --sweep OUT (one row per stiffness and scenario)
"""
import json
import os
import sys

# The metrics each experiment is judged by, with the paper's real-robot figure where it reports one.
EXPERIMENTS = [
    ("pin_pick_insert", [("success_rate", "1.0 (10/10)"), ("grasp_success_rate", "1.0"), ("rmse_cm_x", "0.41"),
                         ("rmse_cm_y", "0.53"), ("rmse_cm_z", "1.20"), ("max_contact_force_n", None),
                         ("searches", None)]),
    ("pin_insertion", [("success_rate", "1.0 (10/10)"), ("rmse_cm_x", "0.41"), ("rmse_cm_y", "0.53"),
                       ("rmse_cm_z", "1.20"), ("max_contact_force_n", None), ("min_insertion_depth_mm", None)]),
    ("pin_insertion_search", [("success_rate", None), ("searches", None), ("max_contact_force_n", None)]),
    ("human_push", [("left_peak_deflection_mm", None), ("expected_deflection_mm", None),
                    ("left_return_error_mm", None), ("left_static_error_mm", None), ("right_follow_rmse_mm", None)]),
    ("elbow_push", [("tool_peak_deviation_mm", None), ("expected_tool_deviation_mm", None),
                    ("elbow_peak_displacement_mm", None), ("joint_return_error_rad", None)]),
    ("elbow_push_stiff_hand", [("tool_peak_deviation_mm", None), ("elbow_peak_displacement_mm", None),
                               ("joint_return_error_rad", None)]),
    ("friction_ablation", [("rmse_mm_observer_off", None), ("rmse_mm_observer_pd", None),
                           ("rmse_mm_observer_pid", None), ("observer_rmse_ratio_pid", None)]),
    ("friction_ablation_fast", [("rmse_mm_observer_off", None), ("rmse_mm_observer_pd", None),
                                ("rmse_mm_observer_pid", None), ("observer_rmse_ratio_pid", None)]),
    ("tracking", [("joint_rmse_rad", None), ("tool_rmse_mm", None)]),
    ("mode_blend", [("max_torque_step_nm", None), ("max_tool_jump_mm", None), ("max_tool_error_change_mm", None)]),
    ("collision", [("detection_latency_ms", None), ("peak_force_n_reaction", None), ("peak_force_n_no_reaction", None),
                   ("collision_residual_peak_nm", None), ("collision_wrench_peak_n", None)]),
]
ALWAYS = ["fast_torque_rms_nm", "false_positives", "rate_limited_free_cycles", "controller_faults", "plant_warnings"]


def load(out, column, name):
    try:
        with open(os.path.join(out, column, name, "metrics.json")) as f:
            return json.load(f)
    except OSError:
        return None


def fmt(v):
    return "-" if v is None else "%.3g" % v


def seeded(m, key):
    if m is None or key not in m:
        return "-"
    worst = m.get(key + "_worst")
    return fmt(m[key]) if worst is None else "%s / %s" % (fmt(m[key]), fmt(worst))


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--sweep":
        return sweep(sys.argv[2])
    if len(sys.argv) not in (2, 3):
        print(__doc__)
        return 2
    out = sys.argv[1]
    plant = sys.argv[2] if len(sys.argv) == 3 else "realistic"
    for name, keys in EXPERIMENTS:
        ours, paper, ideal = (load(out, c, name) for c in ("ours", "paper", "ideal"))
        if ours is None and paper is None and ideal is None:
            continue
        seeds = int((ours or paper or {}).get("seeds", 0))
        print("\n**%s** (%s: mean / worst of %d robots)\n" % (name, plant, seeds))
        print("| metric | paper, real Frank | paper's controller, %s | ours, %s | ours, ideal |" % (plant, plant))
        print("|---|---|---|---|---|")
        for key, real_robot in keys + [(k, None) for k in ALWAYS]:
            print("| %s | %s | %s | %s | %s |" % (key, real_robot or "-", seeded(paper, key), seeded(ours, key),
                                                  fmt(ideal.get(key) if ideal else None)))
    return 0


def sweep(out):
    keys = ["success_rate", "fast_torque_rms_nm", "false_positives", "rate_limited_free_cycles", "stiffness_moves",
            "max_contact_force_n", "tool_rmse_mm"]
    print("| scenario | plant K_s [N·m/rad] | " + " | ".join(keys) + " |")
    print("|---" * (len(keys) + 2) + "|")
    for name in sorted(os.listdir(out)):
        runs = [d for d in os.listdir(os.path.join(out, name)) if d.startswith("K")]
        for d in sorted(runs, key=lambda d: int(d[1:]) or 10 ** 9):
            with open(os.path.join(out, name, d, "metrics.json")) as f:
                m = json.load(f)
            label = "rigid" if d == "K0" else d[1:]
            print("| %s | %s | %s |" % (name, label, " | ".join(seeded(m, k) for k in keys)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
