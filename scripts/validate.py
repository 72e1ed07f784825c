#!/usr/bin/env python3
"""Validation tables from Talus output folders (make validate).

  validate.py martin-moyce DIR        front and height against Martin & Moyce (1952)
  validate.py surface DIR             free-surface height spread of the last frame
Writes Markdown to stdout.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import talus_output as to  # noqa: E402

G, L, H = 9.81, 0.15, 0.30
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data")


def load_mm(name):
    rows = [l for l in open(os.path.join(DATA, name)) if l.strip() and not l.startswith("#")]
    return np.array([[float(v) for v in r.split(",")] for r in rows[1:]])


def martin_moyce(d):
    s = to.read_series(d)
    t = np.asarray(s["time_s"])
    front = np.asarray(s["front_x_m"]) / L
    height = np.asarray(s["height_left_m"]) / H
    mmf, mmh = load_mm("martin_moyce_1952_front.csv"), load_mm("martin_moyce_1952_height.csv")
    print(f"Front Z = x/L against T = t sqrt(2g/L), run `{d}`\n")
    print("| T | Z (Martin & Moyce) | Z (Talus) | difference |\n|---|---|---|---|")
    for T, Z in mmf:
        if T <= 0 or T > 3.0 or T / np.sqrt(2 * G / L) > t[-1]:
            continue
        z = np.interp(T / np.sqrt(2 * G / L), t, front)
        print(f"| {T:.2f} | {Z:.2f} | {z:.2f} | {100 * (z - Z) / Z:+.1f} % |")
    print(f"\nResidual height eta = h/H against tau = t sqrt(g/L), run `{d}`\n")
    print("| tau | eta (Martin & Moyce) | eta (Talus) | difference |\n|---|---|---|---|")
    for tau, eta in mmh:
        if tau <= 0 or tau > 3.0 or tau / np.sqrt(G / L) > t[-1]:
            continue
        e = np.interp(tau / np.sqrt(G / L), t, height)
        print(f"| {tau:.2f} | {eta:.2f} | {e:.3f} | {e - eta:+.3f} |")
    print()


def surface(d, l0=0.005):
    frames = to.read_pvd(d)
    print(f"Free surface of `{d}` (spread = highest minus lowest top of the x bins of width l0)\n")
    print("| t (s) | max speed (m/s) | surface min (m) | surface max (m) | spread / l0 |")
    print("|---|---|---|---|---|")
    for t, p in frames[-5:]:
        v = to.read_vtu(p)
        m = v["kind"] <= 1
        x, y = v["Points"][m, 0], v["Points"][m, 1]
        speed = np.linalg.norm(v["velocity"][m], axis=1).max()
        b = np.floor(x / l0).astype(int)
        tops = {}
        for bi, yi in zip(b, y):
            tops[bi] = max(tops.get(bi, -1e9), yi)
        h = np.array(list(tops.values())) + 0.5 * l0
        print(f"| {t:.2f} | {speed:.3g} | {h.min():.4f} | {h.max():.4f} | {(h.max() - h.min()) / l0:.2f} |")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["martin-moyce", "surface"])
    ap.add_argument("dir")
    a = ap.parse_args()
    martin_moyce(a.dir) if a.what == "martin-moyce" else surface(a.dir)


if __name__ == "__main__":
    main()
