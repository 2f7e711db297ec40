"""Shared by the numbered examples: the output directory argument and matplotlib's file-only backend."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display


def parser(description, duration):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--out", default="out/python_examples", help="directory for the PNG (created)")
    p.add_argument("--duration", type=float, default=duration, help="simulated seconds")
    return p


def out_path(args, name):
    os.makedirs(args.out, exist_ok=True)
    return os.path.join(args.out, name)
