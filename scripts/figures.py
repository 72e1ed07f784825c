#!/usr/bin/python3
"""Figures from Talus output folders (matplotlib, Agg backend; run with /usr/bin/python3).

  snapshots     a grid of particle snapshots: one column per run, one row per time
      /usr/bin/python3 scripts/figures.py snapshots --runs out/a out/b --labels "mixed" "density" \
          --times 0.1 0.2 0.3 0.4 --out snapshots.png [--color pressure|speed]

  martin-moyce  dam-break surge front and residual column height against Martin & Moyce (1952)
      /usr/bin/python3 scripts/figures.py martin-moyce --runs out/a --labels "l0 = 5 mm" \
          --L 0.15 --H 0.30 --data ../shared/data --out martin_moyce.png

  deposits      final solid deposits with the fitted slope line and angle (after `talus repose`)
      /usr/bin/python3 scripts/figures.py deposits --runs out/solid1 out/solid2 --out deposits.png

Only reads: <run>/particles.pvd with its VTU frames, and <run>/series.csv (columns by name).
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import talus_output as to  # noqa: E402

DPI = 120
WALL_GREY = "0.62"
AXIS_NAMES = "xyz"


class FigureError(Exception):
    """A problem with the inputs of a figure; reported without a traceback."""


def _labels(runs: list[str], labels: list[str] | None) -> list[str]:
    if not labels:
        return [os.path.basename(os.path.normpath(r)) for r in runs]
    if len(labels) != len(runs):
        raise FigureError(f"{len(labels)} labels for {len(runs)} runs")
    return labels


def _spacing(xy: np.ndarray, sample: int = 400) -> float:
    """Median nearest-neighbour distance (m): the particle spacing, for the marker size."""
    n = xy.shape[0]
    if n < 2:
        return 1.0
    rng = np.random.default_rng(0)
    idx = rng.choice(n, size=min(sample, n), replace=False)
    best = np.full(idx.size, np.inf)
    for k in range(0, idx.size, 32):  # chunks keep the distance block small
        block = idx[k : k + 32]
        d2 = ((xy[None, :, :] - xy[block, None, :]) ** 2).sum(axis=2)
        d2[np.arange(block.size), block] = np.inf
        best[k : k + 32] = d2.min(axis=1)
    positive = best[np.isfinite(best) & (best > 0)]
    if positive.size:
        return float(np.sqrt(np.median(positive)))
    extent = float(np.max(xy.max(axis=0) - xy.min(axis=0)))
    return extent / 100.0 if extent > 0 else 1.0


def _write(fig, out: str) -> None:
    folder = os.path.dirname(os.path.abspath(out))
    os.makedirs(folder, exist_ok=True)
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    print(f"wrote {out}")


# ---------------------------------------------------------------------------------------------
def snapshots(args: argparse.Namespace) -> None:
    labels = _labels(args.runs, args.labels)
    ax0, ax1 = (AXIS_NAMES.index(c) for c in args.plane)
    depth_axis = ({0, 1, 2} - {ax0, ax1}).pop()

    # panels[row][col] = (frame time, positions (N, 2), colour value, moving mask)
    panels: list[list[tuple]] = [[None] * len(args.runs) for _ in args.times]
    first_points = None  # all coordinates of the first frame, to measure the spacing
    for col, run in enumerate(args.runs):
        frames = to.read_pvd(run)
        if not frames:
            raise FigureError(f"{run}: particles.pvd lists no frames")
        gaps = np.diff([f[0] for f in frames])
        tol = 0.5 * float(np.median(gaps)) if gaps.size else 0.0
        for row, t in enumerate(args.times):
            ft, path = to.nearest_frame(frames, t)
            if abs(ft - t) > tol + 1e-12:
                print(f"warning: {run}: nearest frame to t = {t:g} s is at {ft:g} s", file=sys.stderr)
            d = to.read_vtu(path)
            pts = d["Points"]
            keep = np.ones(pts.shape[0], dtype=bool)
            if args.slab is not None:
                keep = (pts[:, depth_axis] >= args.slab[0]) & (pts[:, depth_axis] <= args.slab[1])
            kind = d["kind"][keep]
            if args.color == "pressure":
                value = d["pressure"][keep]
            else:
                value = np.linalg.norm(d["velocity"][keep], axis=1)
            xy = pts[keep][:, [ax0, ax1]]
            moving = (kind == to.KIND_FLUID) | (kind == to.KIND_SOLID)
            panels[row][col] = (ft, xy, value, moving)
            if first_points is None and pts.shape[0] > 1:
                first_points = pts

    all_xy = np.concatenate([p[1] for r in panels for p in r])
    if all_xy.size == 0:
        raise FigureError("the selected frames hold no particles")
    moving_values = np.concatenate([p[2][p[3]] for r in panels for p in r])
    moving_values = moving_values[np.isfinite(moving_values)]
    if moving_values.size == 0:
        moving_values = np.zeros(1)
    # Robust range: a few pressure spikes (typical of MPS) must not wash out the colours.
    vmin = args.vmin if args.vmin is not None else float(np.percentile(moving_values, 0.5))
    vmax = args.vmax if args.vmax is not None else float(np.percentile(moving_values, 99.5))
    if args.color == "speed" and args.vmin is None:
        vmin = 0.0
    if not vmax > vmin:
        vmax = vmin + 1.0
    norm = Normalize(vmin=vmin, vmax=vmax)
    cmap = plt.get_cmap("viridis" if args.color == "pressure" else "plasma")

    l0 = args.l0 if args.l0 else _spacing(first_points if first_points is not None else all_xy)
    pad = 1.0 * l0
    lo, hi = all_xy.min(axis=0) - pad, all_xy.max(axis=0) + pad
    if args.xlim:
        lo[0], hi[0] = args.xlim
    if args.ylim:
        lo[1], hi[1] = args.ylim
    width, height = hi - lo
    nrows, ncols = len(args.times), len(args.runs)
    panel_w = args.panel_width
    panel_h = float(np.clip(panel_w * height / width, 0.8, 3.0 * panel_w))
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(ncols * panel_w + 1.2, nrows * (panel_h + 0.35) + 0.5),
        sharex=True,
        sharey=True,
        squeeze=False,
        layout="constrained",
    )

    mappable = None
    for row in range(nrows):
        for col in range(ncols):
            ax = axes[row][col]
            ft, xy, value, moving = panels[row][col]
            # Discs of diameter l0 in data units: the picture keeps the particle size at any dpi.
            if np.any(~moving):
                ax.add_collection(
                    EllipseCollection(
                        l0, l0, 0.0, units="xy", offsets=xy[~moving],
                        offset_transform=ax.transData, facecolors=WALL_GREY, linewidths=0,
                    )
                )
            if np.any(moving):
                coll = EllipseCollection(
                    l0, l0, 0.0, units="xy", offsets=xy[moving],
                    offset_transform=ax.transData, cmap=cmap, norm=norm, linewidths=0,
                )
                coll.set_array(value[moving])
                ax.add_collection(coll)
                mappable = coll
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_aspect("equal")
            title = f"t = {ft:.3f} s"
            if row == 0:
                title = f"{labels[col]}\n{title}"
            ax.set_title(title, fontsize=10)
            if row == nrows - 1:
                ax.set_xlabel(f"{AXIS_NAMES[ax0]} (m)")
            if col == 0:
                ax.set_ylabel(f"{AXIS_NAMES[ax1]} (m)")
            ax.tick_params(labelsize=8)

    if mappable is None:
        mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    label = "gauge pressure (Pa)" if args.color == "pressure" else "speed (m/s)"
    cbar = fig.colorbar(mappable, ax=axes, shrink=min(1.0, 0.9 / max(1, nrows) + 0.6), pad=0.02)
    cbar.set_label(label)
    cbar.ax.tick_params(labelsize=8)
    if args.title:
        fig.suptitle(args.title)
    _write(fig, args.out)


# ---------------------------------------------------------------------------------------------
def read_reference(path: str) -> dict[str, np.ndarray]:
    """A CSV of measurements: '#' comment lines, then a header line, then numbers."""
    with open(path, "r", encoding="utf-8") as fh:
        lines = [ln.strip() for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise FigureError(f"{path}: no header")
    names = [c.strip() for c in lines[0].split(",")]
    table = np.array([[float(c) for c in ln.split(",")] for ln in lines[1:]], dtype=float)
    table = table.reshape(-1, len(names))
    return {n: table[:, k] for k, n in enumerate(names)}


def _column(series: dict[str, np.ndarray], name: str, run: str) -> np.ndarray:
    if name not in series:
        raise FigureError(f"{run}/series.csv has no column {name!r} (has: {', '.join(series)})")
    return series[name]


def martin_moyce(args: argparse.Namespace) -> None:
    labels = _labels(args.runs, args.labels)
    L, H, g = args.L, args.H, args.g
    if not (L > 0 and H > 0 and g > 0):
        raise FigureError("--L, --H and --g must be positive")
    front = read_reference(os.path.join(args.data, "martin_moyce_1952_front.csv"))
    height = read_reference(os.path.join(args.data, "martin_moyce_1952_height.csv"))
    for ref, cols, name in ((front, ("T", "Z"), "front"), (height, ("tau", "eta"), "height")):
        for c in cols:
            if c not in ref:
                raise FigureError(f"martin_moyce_1952_{name}.csv has no column {c!r}")

    t_front_max = 1.15 * float(front["T"].max())
    t_height_max = 1.15 * float(height["tau"].max())

    fig, (axf, axh) = plt.subplots(1, 2, figsize=(10.0, 4.2), layout="constrained")
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    zmax, etamin = float(front["Z"].max()), float(height["eta"].min())
    for k, (run, label) in enumerate(zip(args.runs, labels)):
        s = to.read_series(run)
        t = _column(s, "time_s", run)
        colour = cycle[k % len(cycle)]
        T = t * math.sqrt(2.0 * g / L)
        Z = (_column(s, "front_x_m", run) - args.x0) / L
        m = T <= t_front_max
        axf.plot(T[m], Z[m], "-", color=colour, lw=1.6, label=label)
        if np.any(m & np.isfinite(Z)):
            zmax = max(zmax, float(np.nanmax(Z[m])))
        tau = t * math.sqrt(g / L)
        eta = (_column(s, "height_left_m", run) - args.y0) / H
        m = tau <= t_height_max
        axh.plot(tau[m], eta[m], "-", color=colour, lw=1.6, label=label)
        if np.any(m & np.isfinite(eta)):
            etamin = min(etamin, float(np.nanmin(eta[m])))

    exp = dict(ls="none", marker="o", ms=5, mfc="white", mec="black", mew=1.1, zorder=5,
               label="Martin & Moyce (1952)")
    axf.plot(front["T"], front["Z"], **exp)
    axh.plot(height["tau"], height["eta"], **exp)

    axf.set_xlim(0.0, t_front_max)
    axf.set_ylim(0.9, zmax * 1.05)
    axf.set_xlabel(r"$T = t\,\sqrt{2g/L}$ (-)")
    axf.set_ylabel(r"$Z = x_\mathrm{front}/L$ (-)")
    axf.set_title("Surge front")
    axh.set_xlim(0.0, t_height_max)
    axh.set_ylim(max(0.0, etamin - 0.05), 1.05)
    axh.set_xlabel(r"$\tau = t\,\sqrt{g/L}$ (-)")
    axh.set_ylabel(r"$\eta = h/H$ (-)")
    axh.set_title("Residual column height at the back wall")
    for ax in (axf, axh):
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.legend(fontsize=9, frameon=False)
    fig.suptitle(f"Dam break, L = {L:g} m, H = {H:g} m, g = {g:g} m/s²", fontsize=11)
    _write(fig, args.out)


# ---------------------------------------------------------------------------------------------
def deposits(args: argparse.Namespace) -> None:
    """Final deposits with the fitted slope line and the measured angle (paper figs. 5-6).

    Needs <run>/repose.json, written by `talus repose <run>`."""
    import json

    labels = _labels(args.runs, args.labels)
    fig, axes = plt.subplots(len(args.runs), 1, figsize=(8, 2.6 * len(args.runs)), squeeze=False,
                             layout="constrained")
    for ax, run, label in zip(axes[:, 0], args.runs, labels):
        path = os.path.join(run, "repose.json")
        if not os.path.exists(path):
            raise FigureError(f"{path} is missing: run `talus repose {run}` first")
        r = json.load(open(path))
        frames = to.read_pvd(run)
        t, vtu = min(frames, key=lambda f: abs(f[0] - r["time_s"]))
        v = to.read_vtu(vtu)
        pts, kind = v["Points"], v["kind"]
        solid, wall = kind == to.KIND_SOLID, kind >= to.KIND_WALL
        ax.scatter(pts[wall, 0], pts[wall, 1], s=1, c=WALL_GREY, lw=0)
        ax.scatter(pts[solid, 0], pts[solid, 1], s=2, c="tab:brown", lw=0)
        prof = np.array(r["profile_m"])
        ax.plot(prof[:, 0], prof[:, 1], "k-", lw=0.8, label="upper envelope h(x)")
        fit = prof[(prof[:, 0] >= r["fit"]["x0_m"]) & (prof[:, 0] <= r["fit"]["x1_m"])]
        if len(fit) >= 2:
            k, b = np.polyfit(fit[:, 0], fit[:, 1], 1)
            xx = np.array([fit[:, 0].min(), fit[:, 0].max()])
            ax.plot(xx, k * xx + b, "r--", lw=1.5, label="fitted slope")
        mu = r["friction_coefficient"]
        ax.set_title(f"{label}: t = {t:.2f} s, angle {r['angle_deg']:.1f}° "
                     f"(upper {r['upper_angle_deg']:.1f}°, lower {r['lower_angle_deg']:.1f}°), "
                     f"atan(mu) = {math.degrees(math.atan(mu)):.1f}°"
                     + ("" if r["wedge"] else "  [not a wedge]"), fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlim(-0.02, max(0.3, prof[:, 0].max() + 0.05))
        ax.set_ylim(-0.02, max(0.1, r["height_m"] + 0.03))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.legend(fontsize=7, loc="upper right")
    _write(fig, args.out)


def repose_sweep(args: argparse.Namespace) -> None:
    """Measured tan(theta) against the friction coefficient, with the line tan(theta) = mu."""
    import json

    mus, tans, wedge = [], [], []
    for run in args.runs:
        r = json.load(open(os.path.join(run, "repose.json")))
        mus.append(r["friction_coefficient"])
        # A standing face (90 degrees) is drawn at the top of the plot.
        tans.append(min(math.tan(math.radians(min(r["angle_deg"], 89.9))), 1e3))
        wedge.append(bool(r["wedge"]))
    mus, tans, wedge = np.array(mus), np.array(tans), np.array(wedge)
    fig, ax = plt.subplots(figsize=(5, 4.2), layout="constrained")
    top = max(1.0, float(mus.max()) * 1.1)
    ax.plot([0, top], [0, top], "k-", lw=1, label="tan(theta) = mu (Glover 1995, paper eq. 11)")
    ax.fill_between([0, top], [0, 0.8 * top], [0, 1.2 * top], color="0.9", label="within 20 %")
    ax.plot(mus[wedge], tans[wedge], "o", color="tab:brown", label="Talus, wedge deposit")
    ax.plot(mus[~wedge], tans[~wedge], "x", color="tab:red", label="Talus, not a wedge")
    ax.set_xlabel("friction coefficient mu (-)")
    ax.set_ylabel("measured tan(theta) (-)")
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    if (tans > top).any():
        ax.plot(mus[tans > top], np.full((tans > top).sum(), 0.98 * top), "^", color="tab:red",
                label="standing face (90 deg)")
    ax.legend(fontsize=8)
    ax.set_title(args.title, fontsize=10)
    _write(fig, args.out)


# ---------------------------------------------------------------------------------------------
def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="figures.py", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="figure", required=True)

    s = sub.add_parser("snapshots", help="particle snapshots, one column per run, one row per time")
    s.add_argument("--runs", nargs="+", required=True, help="output folders")
    s.add_argument("--labels", nargs="+", help="column titles (default: folder names)")
    s.add_argument("--times", nargs="+", type=float, required=True, help="times (s), one per row")
    s.add_argument("--out", required=True, help="image file (.png, .pdf, ...)")
    s.add_argument("--color", choices=("pressure", "speed"), default="pressure")
    s.add_argument("--vmin", type=float, help="colour range minimum (Pa or m/s)")
    s.add_argument("--vmax", type=float, help="colour range maximum (Pa or m/s)")
    s.add_argument("--plane", choices=("xy", "xz", "yz"), default="xy",
                   help="coordinates shown (3D runs); default xy")
    s.add_argument("--slab", nargs=2, type=float, metavar=("MIN", "MAX"),
                   help="keep particles with the third coordinate in [MIN, MAX] m (3D runs)")
    s.add_argument("--xlim", nargs=2, type=float, metavar=("MIN", "MAX"), help="m")
    s.add_argument("--ylim", nargs=2, type=float, metavar=("MIN", "MAX"), help="m")
    s.add_argument("--l0", type=float, help="particle spacing (m) for the disc size; default: measured")
    s.add_argument("--panel-width", type=float, default=3.2, help="inches per column")
    s.add_argument("--title", help="figure title")
    s.set_defaults(func=snapshots)

    m = sub.add_parser("martin-moyce", help="dam-break front and column height vs Martin & Moyce")
    m.add_argument("--runs", nargs="+", required=True, help="output folders")
    m.add_argument("--labels", nargs="+", help="legend entries (default: folder names)")
    m.add_argument("--L", type=float, required=True, help="initial column width (m)")
    m.add_argument("--H", type=float, required=True, help="initial column height (m)")
    m.add_argument("--g", type=float, default=9.81, help="gravity (m/s^2), default 9.81")
    m.add_argument("--x0", type=float, default=0.0, help="x of the back wall (m), default 0")
    m.add_argument("--y0", type=float, default=0.0, help="height of the floor (m), default 0")
    m.add_argument("--data", default=os.path.join("..", "shared", "data"),
                   help="folder with martin_moyce_1952_{front,height}.csv")
    m.add_argument("--out", required=True, help="image file (.png, .pdf, ...)")
    m.set_defaults(func=martin_moyce)

    d = sub.add_parser("deposits", help="final deposits with the fitted slope (needs repose.json)")
    d.add_argument("--runs", nargs="+", required=True, help="output folders")
    d.add_argument("--labels", nargs="+", help="panel titles (default: folder names)")
    d.add_argument("--out", required=True, help="image file (.png, .pdf, ...)")
    d.set_defaults(func=deposits)

    r = sub.add_parser("repose-sweep", help="tan(theta) against mu over runs (needs repose.json)")
    r.add_argument("--runs", nargs="+", required=True, help="output folders")
    r.add_argument("--out", required=True, help="image file (.png, .pdf, ...)")
    r.add_argument("--title", default="Angle of repose against friction", help="figure title")
    r.set_defaults(func=repose_sweep)
    return p


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        args.func(args)
    except (FigureError, OSError, ValueError, KeyError) as e:
        print(f"figures.py {args.figure}: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
