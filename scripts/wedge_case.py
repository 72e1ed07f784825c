#!/usr/bin/python3
"""Writes a case file of a solid wedge at rest against the left wall of a tank.

The wedge is a staircase of lattice columns, one block per column, whose heights fall off along
a slope of tan(theta) = ratio * mu (the static test of docs/solid-model.md, "A wedge below its
friction angle", and its session-21 threshold sweep). Run it, then compare the angle at the start
and at the end:

    /usr/bin/python3 scripts/wedge_case.py --mu 0.4 --ratio 1.3 > wedge.yaml
    talus run wedge.yaml --out out/wedge
    talus repose out/wedge --time 0
    talus repose out/wedge --time 2
"""

import argparse
import math
import sys


def positive(text):
    value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text}")
    return value


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mu", type=positive, required=True, help="friction coefficient of the soil")
    ap.add_argument("--ratio", type=positive, required=True,
                    help="slope of the wedge as tan(theta) / mu")
    ap.add_argument("--spacing", type=positive, default=0.005, help="particle spacing l0, m")
    ap.add_argument("--height", type=positive, default=0.2, help="height at the wall, m")
    ap.add_argument("--jitter", type=float, default=0.0,
                    help="random offset of each particle, in l0 (geometry.blocks.N.jitter)")
    ap.add_argument("--end", type=positive, default=2.0, help="end time, s")
    a = ap.parse_args()
    if not (0 <= a.jitter <= 0.25):  # (talus's range of geometry.blocks.N.jitter; NaN fails)
        ap.error(f"--jitter must be in [0, 0.25] l0, got {a.jitter}")
    length = a.height / (a.ratio * a.mu)
    tank_width = 1.5
    if length > tank_width:
        ap.error(f"the wedge is {length:.3f} m long, longer than the {tank_width} m tank: "
                 "raise --ratio or lower --height")
    if a.height < 2 * a.spacing:
        ap.error("--height must be at least two particle spacings")
    l0 = a.spacing
    if length < l0:
        ap.error(f"the wedge is {length:.4f} m long, shorter than one particle spacing: "
                 "lower --ratio or raise --height")
    margin = max(0.05, 4 * l0)  # the tank's wall and dummy layers, 3 l0, inside the domain
    tan = a.ratio * a.mu
    out = [f"""# A solid wedge against the left wall: tan(theta) = {a.ratio} x mu = {tan:.4f}
# ({math.degrees(math.atan(tan)):.2f} deg), written by scripts/wedge_case.py.
name: wedge
dimension: 2
particle_spacing: {l0}             # m
gravity: [0.0, -9.81]              # m/s^2
domain:                            # m
  min: [{-margin}, {-margin}]
  max: [{tank_width + margin}, {a.height + 0.4}]
time:
  end: {a.end}                         # s
  output_interval: {a.end / 4}       # s
materials:
  - name: soil
    kind: solid
    density: 1000.0                # kg/m^3
    friction_coefficient: {a.mu}
  - name: tank
    kind: wall
geometry:
  tanks:
    - material: tank
      min: [0.0, 0.0]
      max: [{tank_width}, {a.height + 0.2}]
      wall_layers: 1
      dummy_layers: 2
  blocks:"""]
    k = 0
    while (k + 0.5) * l0 < length:
        h = round(a.height * (1 - (k + 0.5) * l0 / length) / l0) * l0
        if h >= l0:
            out.append(f"""    - material: soil
      min: [{k * l0:.6f}, 0.0]
      max: [{(k + 1) * l0:.6f}, {h:.6f}]""")
            if a.jitter > 0:
                out.append(f"      jitter: {a.jitter}")
        k += 1
    out.append("""numerics:
  max_lost_particles: 10""")
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
