#!/usr/bin/python3
"""Ideal vs realistic plant, scenario by scenario, from the folders sim/measure_realistic.sh writes.

usage: realistic_table.py OUT [OUT2 ...]    (each OUT holds ideal/<scenario>/ and realistic/<scenario>/)
Prints one markdown table per OUT: the metrics the scenario tests assert, ideal (one run) and realistic
(mean and worst over the seeds), plus fast_torque_rms_nm and realtime_factor.
"""
import json
import os
import sys

KEYS = {
    "pin_insertion": ["success_rate", "rmse_cm_x", "rmse_cm_y", "rmse_cm_z", "max_contact_force_n",
                      "min_insertion_depth_mm"],
    "pin_insertion_search": ["success_rate", "searches", "max_contact_force_n", "min_insertion_depth_mm"],
    "human_push": ["left_peak_deflection_mm", "expected_deflection_mm", "left_return_error_mm",
                   "right_follow_rmse_mm"],
    "elbow_push": ["tool_peak_deviation_mm", "expected_tool_deviation_mm", "elbow_peak_displacement_mm",
                   "joint_return_error_rad"],
    "elbow_push_stiff_hand": ["tool_peak_deviation_mm", "elbow_peak_displacement_mm", "joint_return_error_rad"],
    "mode_blend": ["max_torque_step_nm", "max_tool_jump_mm", "max_tool_error_change_mm"],
    "friction_ablation": ["rmse_mm_observer_off", "rmse_mm_observer_pd", "rmse_mm_observer_pid",
                          "observer_rmse_ratio_pid"],
    "tracking": ["joint_rmse_rad", "tool_rmse_mm"],
}
ALWAYS = ["fast_torque_rms_nm", "controller_faults", "plant_warnings", "realtime_factor"]


def load(path):
    try:
        with open(os.path.join(path, "metrics.json")) as f:
            return json.load(f)
    except OSError:
        return None


def fmt(v):
    if v is None:
        return "-"
    return "%.3g" % v


def table(out):
    print("\n### %s\n" % out)
    print("| scenario | metric | ideal | realistic mean | realistic worst |")
    print("|---|---|---|---|---|")
    for name, keys in KEYS.items():
        ideal, real = load(os.path.join(out, "ideal", name)), load(os.path.join(out, "realistic", name))
        if ideal is None and real is None:
            continue
        seeds = int(real["seeds"]) if real and "seeds" in real else 0
        for k in keys + ALWAYS:
            print("| %s | %s | %s | %s | %s |" % (name + (" (%d seeds)" % seeds if k == keys[0] else ""), k,
                                                 fmt(ideal.get(k) if ideal else None),
                                                 fmt(real.get(k) if real else None),
                                                 fmt(real.get(k + "_worst") if real else None)))


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    for out in sys.argv[1:]:
        table(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
