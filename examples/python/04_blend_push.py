#!/usr/bin/env python3
"""04: switch the blend between joint and task impedance while a person pushes the arm.

The left arm holds its pose. A 20 N push on its forearm (FrankSim.apply_force, a force on a MuJoCo body,
held until cleared) lasts 1.5 s; the push comes twice: first with blend 0 (the joint-space profile), then,
after set_blend(1) has ramped the gains to the task-space profile, again. Joint impedance keeps the joints
and lets the hand move with them; task impedance keeps the hand and lets the elbow give way (the
redundant arm's null space). The plot shows the tool and the elbow displacement of each push.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/04_blend_push.py --out out/py
"""
import numpy as np

import _common

args = _common.parser(__doc__.splitlines()[0], duration=8.0).parse_args()
import matplotlib.pyplot as plt  # noqa: E402

import compliant_control as cc  # noqa: E402

sim = cc.FrankSim("tracking")
arm, body = "left", "left_forearm_link"
force = np.array([0.0, 0.0, -20.0])  # [N], world
half = args.duration / 2
push = (0.5, min(2.0, 0.5 + 0.4 * half))  # [s] into each half
sim.set_blend(arm, 0.0, 0.1)
t, tool, elbow, blend = [], [], [], []
step = 10  # observe every 10 ms
for k in range(int(round(args.duration / sim.period / step))):
    now = k * step * sim.period
    phase = now % half
    if abs(now - half) < 1e-9:
        sim.set_blend(arm, 1.0, 0.3)  # ramped by the controller over 0.3 s
    if abs(phase - push[0]) < 1e-9:
        sim.apply_force(body, force)
    if abs(phase - push[1]) < 1e-9:
        sim.clear_forces()
    sim.step(step)
    o = sim.observe()
    t.append(o["time"])
    tool.append(o["arms"][arm]["tool_pose"]["position"])
    elbow.append(sim.body_position(body))
    blend.append(1.0 if now >= half else 0.0)
t, tool, elbow = np.array(t), np.array(tool), np.array(elbow)

fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
for name, p, a in (("tool", tool, ax[0]), ("forearm", elbow, ax[1])):
    d = np.linalg.norm(p - p[0], axis=1) * 1e3
    a.plot(t, d, lw=1.2)
    a.set_ylabel(f"{name} displacement [mm]")
    for start in (push[0], half + push[0]):
        a.axvspan(start, start + push[1] - push[0], color="orange", alpha=0.2)
ax[0].set_title("20 N forearm push: blend 0 (joint profile), then blend 1 (task profile)")
ax[1].axvline(half, color="k", ls="--", lw=0.8)
ax[1].set_xlabel("t [s]")
fig.tight_layout()
png = _common.out_path(args, "04_blend_push.png")
fig.savefig(png, dpi=90)


def peak(p, t0):
    sel = (t >= t0 + push[0]) & (t <= t0 + push[1])
    return np.linalg.norm(p[sel] - p[0], axis=1).max() * 1e3


print(f"wrote {png}; peak tool / forearm displacement: joint profile {peak(tool, 0):.1f} / {peak(elbow, 0):.1f} mm, "
      f"task profile {peak(tool, half):.1f} / {peak(elbow, half):.1f} mm")
