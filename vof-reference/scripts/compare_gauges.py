#!/usr/bin/env python3
"""RMS difference of wall gauges between runs and a reference run (e.g. the finest grid).

usage: compare_gauges.py <ref_dir> <run_dir> [<run_dir> ...] [--cols y_left,y_right]
       [--t-max 3.5] [--scale 0.12]

For each column, the RMS over the gauge rows with 0 <= t <= t_max where both runs have a
value, divided by --scale (the water depth for sloshing). Pure Python.
"""
import csv
import math
import sys


def load(d):
    with open(f"{d}/gauges.csv") as f:
        return {round(float(r["t"]), 4): r for r in csv.DictReader(f)}


def main():
    args = sys.argv[1:]
    cols, t_max, scale = ["y_left", "y_right"], 3.5, 0.12
    rest = []
    i = 0
    while i < len(args):
        if args[i] == "--cols":
            cols = args[i + 1].split(","); i += 2
        elif args[i] == "--t-max":
            t_max = float(args[i + 1]); i += 2
        elif args[i] == "--scale":
            scale = float(args[i + 1]); i += 2
        else:
            rest.append(args[i]); i += 1
    ref = load(rest[0])
    for run in rest[1:]:
        g = load(run)
        out = []
        for c in cols:
            d = [float(g[t][c]) - float(ref[t][c]) for t in g
                 if t <= t_max + 1e-9 and t in ref and g[t][c] != "" and ref[t][c] != ""]
            out.append(f"{c}: {math.sqrt(sum(x * x for x in d) / len(d)) / scale:.4f} (n={len(d)})")
        print(f"{run} vs {rest[0]}: " + ", ".join(out))


if __name__ == "__main__":
    main()
