#!/usr/bin/env python3
"""03: replay a CSV of robot states through the controller and plot each term of the law.

The CSV has compliant_replay's input format, one row per cycle: time, q_des (7), dq_des (7), q (7), dq (7),
tau_J (7), an optional header line. Without --input the script records one first: 2 s of the simulated left
arm following the tracking scenario's sine (FrankSim with the scenario's targets). Each row goes through
CompliantController.update() with the recorded period; the plot shows tau and its terms per joint.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/03_replay_csv.py --out out/py [--input states.csv]
"""
import csv

import numpy as np

import _common

p = _common.parser(__doc__.splitlines()[0], duration=2.0)
p.add_argument("--input", help="states CSV (default: record one from the simulator)")
p.add_argument("--config", default="frank", help="controller configuration (a file or a name in config/)")
p.add_argument("--arm", default="left")
args = p.parse_args()
import matplotlib.pyplot as plt  # noqa: E402

import compliant_control as cc  # noqa: E402


def record(path, arm, duration):
    sim = cc.FrankSim("tracking", targets=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [f"{k}_{j}" for k in ("q_des", "dq_des", "q", "dq", "tau_J") for j in range(1, 8)])
        for _ in range(int(round(duration / sim.period))):
            sim.step()
            o = sim.observe()
            a = o["arms"][arm]
            w.writerow([repr(x) for x in [o["time"], *a["q_d"], *a["dq_d"], *a["q"], *a["dq"], *a["tau_J"]]])


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r]
    try:
        float(rows[0][0])
    except ValueError:
        rows = rows[1:]  # a header
    return np.array(rows, dtype=np.float64)


path = args.input or _common.out_path(args, "03_states.csv")
if not args.input:
    record(path, args.arm, args.duration)
data = read(path)
arm = cc.load_setup(args.config).arm(args.arm)
controller = cc.CompliantController(arm.model, arm.options, arm.profile(arm.initial_profile))
terms = ("tau", "tau_joint", "tau_task", "tau_friction", "gravity")
out = {k: np.zeros((len(data), 7)) for k in terms}
for i, row in enumerate(data):
    v = row[1:].reshape(5, 7)  # q_des, dq_des, q, dq, tau_J
    dt = arm.options.nominal_period if i == 0 else row[0] - data[i - 1, 0]
    o = controller.update(v[2], v[3], v[4], v[0], v[1], dt=dt)
    for k in terms:
        out[k][i] = getattr(o, k)

t = data[:, 0]
fig, axes = plt.subplots(7, 1, figsize=(9, 12), sharex=True)
for j, ax in enumerate(axes):
    for k in terms:
        ax.plot(t, out[k][:, j], lw=1.2 if k == "tau" else 0.8, label=k)
    ax.set_ylabel(f"J{j + 1} [N·m]")
axes[0].legend(ncol=5, fontsize=7)
axes[0].set_title(f"{len(data)} rows of {path} through arm '{arm.name}'")
axes[-1].set_xlabel("t [s]")
fig.tight_layout()
png = _common.out_path(args, "03_replay_terms.png")
fig.savefig(png, dpi=90)
print(f"wrote {png}: {len(data)} rows, {controller.fault_count} faulty, "
      f"max |tau_friction| {np.abs(out['tau_friction']).max():.2f} N·m")
