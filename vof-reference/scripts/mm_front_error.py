#!/usr/bin/env python3
"""Dam-break front error of a run folder against Martin & Moyce (1952), Table 2.

usage: mm_front_error.py <run_dir> [<run_dir> ...]

Reads gauges.csv (columns t, x_front, ...). For each station Z_i the simulated arrival time
is the first time x_front / a reaches Z_i (linear interpolation between gauge rows), in the
dimensionless time T = t sqrt(2 g / a), a = 0.146 m, g = 9.81 m/s^2; the first row where
x_front is empty after the run (the front has reached the right wall) counts as x_front =
4a, so that the last station is bracketed even when the front crosses it and reaches the
wall within one gauge interval. Prints the RMS of
T_sim - T_exp over the stations (raw), and after the best constant shift (the mean
difference, which is also printed). Stations the front never reached are reported missing.
Pure Python, no dependencies.
"""
import csv
import math
import sys

A = 0.146
G = 9.81
WIDTH = 4 * A  # tank width: the first empty x_front row after the run counts as x = WIDTH
STATIONS = [(1.11, 0.41), (1.22, 0.84), (1.44, 1.19), (1.67, 1.43), (1.89, 1.63),
            (2.11, 1.83), (2.33, 1.98), (2.56, 2.2), (2.78, 2.32), (3.0, 2.51),
            (3.22, 2.65), (3.44, 2.83), (3.67, 2.98), (3.89, 3.11)]


def arrival_times(rows, width):
    scale = math.sqrt(2.0 * G / A)
    pts = []
    for r in rows:
        if r["x_front"] != "":
            pts.append((float(r["t"]), float(r["x_front"]) / A))
        elif pts:
            # The front reached the right wall between this row and the previous one.
            pts.append((float(r["t"]), width / A))
            break
    out = []
    for z, _ in STATIONS:
        t_hit = None
        for (t0, z0), (t1, z1) in zip(pts, pts[1:]):
            if z0 >= z:
                t_hit = t0
                break
            if z0 < z <= z1:
                t_hit = t0 + (z - z0) / (z1 - z0) * (t1 - t0)
                break
        out.append(None if t_hit is None else t_hit * scale)
    return out


def main():
    for run in sys.argv[1:]:
        with open(f"{run}/gauges.csv") as f:
            rows = list(csv.DictReader(f))
        sim = arrival_times(rows, WIDTH)
        diffs = [s - e for s, (_, e) in zip(sim, STATIONS) if s is not None]
        missing = sum(s is None for s in sim)
        if not diffs:
            print(f"{run}: no station reached")
            continue
        raw = math.sqrt(sum(d * d for d in diffs) / len(diffs))
        shift = sum(diffs) / len(diffs)
        shifted = math.sqrt(sum((d - shift) ** 2 for d in diffs) / len(diffs))
        print(f"{run}: stations {len(diffs)}/{len(STATIONS)} (missing {missing}), "
              f"RMS raw {raw:.4f}, best shift {shift:+.4f} (sim minus exp, T units), "
              f"RMS shifted {shifted:.4f}")
        print("   Z     T_exp  T_sim  diff")
        for (z, e), s in zip(STATIONS, sim):
            print(f"  {z:4.2f}  {e:5.2f}  " + ("  -  " if s is None else f"{s:5.3f}  {s - e:+.3f}"))


if __name__ == "__main__":
    main()
