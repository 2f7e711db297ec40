#!/usr/bin/env python3
"""02: a scripted "policy" inserts the pin, commanding only tool poses (FrankSim.send_target_pose).

Like the paper's experiment, the robot believes the hole is where the model puts it, but the real hole is
moved by up to +-1 mm (x, y). The policy runs at 100 Hz and senses what the robot senses: joint angles and
joint torques. From them it estimates the contact force quasi-statically, as the paper does,
    J^T F = g(q) - tau_link   ->   F = (J J^T + l^2 I)^-1 J (g(q) - tau_link),   tau_link = -tau_J (Kinova),
tared at the hover point. It approaches 5 mm above the estimate, descends at 5 mm/s until |Fz| > 4 N,
then presses 3 mm below the contact height and walks a spiral until the tip drops 2 mm (the hole), then
inserts 20 mm (a pin that the chamfer guides in during the descent goes straight to the insertion). The runtime's Cartesian reference source turns each pose into joint setpoints inside the
1 kHz loop; the compliant controller does the rest.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/02_pin_insertion_policy.py --out out/py [--seed 3]
"""
import numpy as np

import _common

p = _common.parser(__doc__.splitlines()[0], duration=20.0)
p.add_argument("--seed", type=int, default=3, help="hole error and sensor noise")
p.add_argument("--hole-error", type=float, default=1.0, help="[mm] per axis; beyond ~1.7 mm the spiral search runs")
args = p.parse_args()
import matplotlib.pyplot as plt  # noqa: E402

import compliant_control as cc  # noqa: E402

ARM = "right"
sim = cc.FrankSim("pin_insertion", seed=args.seed)
model = sim.model(ARM)
R_base = model.base_pose_in_root[:3, :3]  # base frame -> world
rng = np.random.default_rng(args.seed)
estimate = sim.site_position("hole_top")
sim.offset_body("hole_block", [*rng.uniform(-1e-3, 1e-3, 2) * args.hole_error, 0.0])
hole = sim.site_position("hole_top")  # the truth, for the plot only

o = sim.observe()["arms"][ARM]
quat = o["tool_pose"]["quaternion"].copy()
tip_offset = sim.site_position(f"{ARM}_pin_tip") - o["tool_pose"]["position"]  # fixed while the tool keeps its orientation


def tip(obs):
    return obs["tool_pose"]["position"] + tip_offset


def force(obs):
    """Contact force on the tool from the joint torques, world frame [N]."""
    q = obs["q"]
    J = model.jacobian(q)
    F = np.linalg.solve(J @ J.T + 0.01 * np.eye(6), J @ (model.gravity(q) + obs["tau_J"]))
    return R_base @ F[:3]


def command(tip_target):
    sim.send_target_pose(ARM, tip_target - tip_offset, quat)


log = {"t": [], "tip": [], "fz": [], "phase": []}
start = tip(o)
hover = estimate + [0, 0, 5e-3]
phase, t_phase, bias, fz, z_contact, theta = "approach", 0.0, np.zeros(3), 0.0, None, 0.0
for k in range(int(round(args.duration / 0.01))):
    t = k * 0.01
    obs = sim.observe()["arms"][ARM]
    f = force(obs) - bias
    fz += 0.01 * 2 * np.pi * 20 / (1 + 0.01 * 2 * np.pi * 20) * (f[2] - fz)  # 20 Hz low-pass
    p_tip = tip(obs)
    if phase == "approach":
        s = min(1.0, t / 2.0)
        command(start + (3 * s**2 - 2 * s**3) * (hover - start))
        if t >= 2.5:
            phase, bias, fz, t_phase = "descend", force(obs), 0.0, t
    elif phase == "descend":
        command(hover - [0, 0, 5e-3 * (t - t_phase)])
        if p_tip[2] < estimate[2] - 3e-3:  # below the block's top surface: the chamfer guided it in
            phase, z_contact, t_phase, xy = "insert", estimate[2], t, p_tip[:2].copy()
        elif abs(fz) > 4.0:  # on the block's surface, next to the hole
            phase, z_contact, t_phase = "search", p_tip[2], t
    elif phase == "search":
        if p_tip[2] < z_contact - 2e-3:
            phase, t_phase = "insert", t
            xy = p_tip[:2].copy()
        else:
            theta += np.radians(10) * 0.01 / 0.05  # 10 degrees per 50 ms
            r = 1e-3 * np.exp(0.05 * theta)
            command(np.array([estimate[0] + r * np.cos(theta), estimate[1] + r * np.sin(theta), z_contact - 3e-3]))
    elif phase == "insert":
        depth = min(20e-3, 5e-3 * (t - t_phase) + 3e-3)
        command(np.array([xy[0], xy[1], z_contact - depth]))
    sim.step(10)
    log["t"].append(t)
    log["tip"].append(p_tip)
    log["fz"].append(fz if phase != "approach" else np.nan)  # tared at the end of the approach
    log["phase"].append(phase)
    if phase == "insert" and t - t_phase > 5.0:
        break

tips = np.array(log["tip"])
depth = hole[2] - tips[-1, 2]
print(f"hole moved by ({(hole - estimate)[0] * 1e3:.2f}, {(hole - estimate)[1] * 1e3:.2f}) mm; final phase "
      f"'{log['phase'][-1]}', pin tip {depth * 1e3:.1f} mm below the hole top after {log['t'][-1]:.1f} s")
fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
ax[0].plot((tips[:, 0] - estimate[0]) * 1e3, (tips[:, 1] - estimate[1]) * 1e3, lw=0.8)
ax[0].plot(0, 0, "k+", ms=12, label="estimated hole")
ax[0].plot((hole[0] - estimate[0]) * 1e3, (hole[1] - estimate[1]) * 1e3, "go", label="real hole")
ax[0].set_xlim(-6, 6)
ax[0].set_ylim(-6, 6)
ax[0].set_aspect("equal")
ax[0].set_xlabel("x [mm]")
ax[0].set_ylabel("y [mm]")
ax[0].legend(fontsize=7)
ax[1].plot(log["t"], (tips[:, 2] - hole[2]) * 1e3)
ax[1].set_ylabel("pin tip above the real hole top [mm]")
ax[2].plot(log["t"], log["fz"])
ax[2].set_ylabel("estimated Fz [N]")
for a in ax[1:]:
    a.set_xlabel("t [s]")
fig.suptitle(f"scripted pin insertion through send_target_pose (seed {args.seed}): final phase {log['phase'][-1]}")
fig.tight_layout()
png = _common.out_path(args, "02_pin_insertion_policy.png")
fig.savefig(png, dpi=90)
print(f"wrote {png}")
