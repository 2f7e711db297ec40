#!/usr/bin/env python3
"""01: stream a sinusoid to both arms of the simulated Frank and plot the tracking.

Every control period (1 kHz) the script sends each arm a setpoint q0 + A sin(2 pi f t) with its velocity
through the runtime's streaming channel (FrankSim.send_setpoint, the same ArmRuntime channel a ROS client
uses) and advances the simulation by one period. The runtime re-plans each setpoint as a limit-respecting
quintic (so its desired state q* lags the stream a little); the compliant controller tracks q*. The plot
shows all three: sent, q* and measured.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/01_stream_sinusoid.py --out out/py
"""
import numpy as np

import _common

args = _common.parser(__doc__.splitlines()[0], duration=4.0).parse_args()
import matplotlib.pyplot as plt  # noqa: E402

import compliant_control as cc  # noqa: E402

sim = cc.FrankSim("tracking")  # the scenario's plant and controller; the arms take our commands
amplitude = np.array([0.15, 0.1, 0.1, 0.15, 0.2, 0.2, 0.2])  # [rad]
frequency = 0.5  # [Hz]
q0 = {arm: sim.observe()["arms"][arm]["q"].copy() for arm in sim.arm_names}
n = int(round(args.duration / sim.period))
t = np.zeros(n)
log = {arm: {k: np.zeros((n, 7)) for k in ("q", "q_d", "q_sent")} for arm in sim.arm_names}
w = 2 * np.pi * frequency
for k in range(n):
    tk = k * sim.period
    fade = min(1.0, tk)  # 1 s linear fade-in of the amplitude
    for arm in sim.arm_names:
        q = q0[arm] + fade * amplitude * np.sin(w * tk)
        dq = fade * amplitude * w * np.cos(w * tk) + (amplitude * np.sin(w * tk) if tk < 1.0 else 0.0)
        sim.send_setpoint(arm, q, dq)
        log[arm]["q_sent"][k] = q
    sim.step()
    o = sim.observe()
    t[k] = o["time"]
    for arm in sim.arm_names:
        log[arm]["q"][k] = o["arms"][arm]["q"]
        log[arm]["q_d"][k] = o["arms"][arm]["q_d"]

fig, axes = plt.subplots(7, 2, figsize=(11, 12), sharex=True)
for c, arm in enumerate(sim.arm_names):
    err = log[arm]["q"] - log[arm]["q_d"]
    rms = np.sqrt(np.mean(err[n // 4:] ** 2, axis=0))
    for j in range(7):
        ax = axes[j, c]
        ax.plot(t, log[arm]["q_sent"][:, j], "k--", lw=1, label="sent")
        ax.plot(t, log[arm]["q_d"][:, j], lw=1, label="q* (runtime)")
        ax.plot(t, log[arm]["q"][:, j], lw=1, label="measured")
        ax.set_ylabel(f"J{j + 1} [rad]")
        ax.text(0.01, 0.05, f"rms q - q* {rms[j] * 1e3:.2f} mrad", transform=ax.transAxes, fontsize=7)
    axes[0, c].set_title(f"{arm} arm: streamed {frequency} Hz sine")
    axes[-1, c].set_xlabel("t [s]")
axes[0, 0].legend(fontsize=7)
fig.tight_layout()
path = _common.out_path(args, "01_stream_sinusoid.png")
fig.savefig(path, dpi=90)


def rms_max(a, ref):
    return np.sqrt(np.mean((log[a]["q"] - log[a][ref])[n // 4:] ** 2, axis=0)).max() * 1e3


print(f"wrote {path}; rms error after the fade-in, worst joint: "
      + ", ".join(f"{a} {rms_max(a, 'q_d'):.2f} mrad to q*, {rms_max(a, 'q_sent'):.1f} mrad to the stream"
                  for a in sim.arm_names))
