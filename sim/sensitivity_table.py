#!/usr/bin/python3
"""The pin insertion's sensitivity table from the folders sim/sensitivity.sh writes.

usage: sensitivity_table.py OUT
"""
import json
import os
import sys

ROWS = ["ideal", "mismatch", "cables", "distributed_gripper", "elastic_joints", "latency", "jitter", "lost_cycles",
        "torque_offset_drift", "encoder_velocity", "stiction", "load_friction", "friction_variation", "realistic"]


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    print("| effect alone | success (worst) | RMSE x / y / z [cm] mean | z worst | max force [N] worst "
          "| fast τ_J RMS [N·m] worst |")
    print("|---|---|---|---|---|---|")
    for row in ROWS:
        try:
            with open(os.path.join(sys.argv[1], row, "metrics.json")) as f:
                m = json.load(f)
        except OSError:
            continue
        print("| %s | %.2f (%.2f) | %.3f / %.3f / %.3f | %.3f | %.0f | %.3f |" % (
            row.replace("_", " "), m["success_rate"], m["success_rate_worst"], m["rmse_cm_x"], m["rmse_cm_y"],
            m["rmse_cm_z"], m["rmse_cm_z_worst"], m["max_contact_force_n_worst"], m["fast_torque_rms_nm_worst"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
