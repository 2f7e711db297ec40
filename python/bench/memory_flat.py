#!/usr/bin/env python3
"""Memory over many FrankSim steps (the issue's 10^6-step check; tests/python/test_sim.py runs 8*10^4).

    PYTHONPATH=build/python /usr/bin/python3 python/bench/memory_flat.py [--steps 1000000]

Streams a setpoint and calls step(1) once per control period, observe() every 100 cycles, and prints the
resident set size every 10 % of the way; exits 1 if it grew by more than --limit-kib after the warm-up.
"""
import argparse
import sys

import compliant_control as cc

p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
p.add_argument("--steps", type=int, default=1000000)
p.add_argument("--limit-kib", type=int, default=2048)
args = p.parse_args()


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


sim = cc.FrankSim("tracking")
q = sim.observe()["arms"]["left"]["q"].copy()
for _ in range(5000):  # warm-up
    sim.send_setpoint("left", q)
    sim.step(1)
base = rss_kib()
print(f"after 5000 warm-up steps: {base} KiB")
for k in range(1, args.steps + 1):
    sim.send_setpoint("left", q)
    sim.step(1)
    if k % 100 == 0:
        sim.observe()
    if k % (args.steps // 10) == 0:
        print(f"{k:8d} steps ({sim.observe()['time']:7.1f} s simulated): {rss_kib()} KiB ({rss_kib() - base:+d})")
grown = rss_kib() - base
print(f"grown by {grown} KiB over {args.steps} steps")
sys.exit(1 if grown > args.limit_kib else 0)
