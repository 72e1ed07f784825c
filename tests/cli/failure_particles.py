#!/usr/bin/env python3
"""Checks that the particles a failure message names are those of failure_particles.vtu.

    failure_particles.py STDERR_FILE VTU_FILE [VALUE_ARRAY]

Reads the ids the message lists after "residual rows" (PPE) or "ids:" (the other failures):
"ID (kind at (x, y): value)" or "ID at (x, y)" items separated by ", ". The VTU must start with
those particles, in that order, at the positions printed, and hold no others unless the message
says "... (N in all)", then N in all; with VALUE_ARRAY, the
VTU's array of that name must hold the printed values, in decreasing order. Prints what differs
and exits 1, or prints "ok N particles" and exits 0.
"""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
from talus_output import read_vtu  # noqa: E402


def main() -> int:
    err_path, vtu_path = sys.argv[1], sys.argv[2]
    value_name = sys.argv[3] if len(sys.argv) > 3 else None
    text = open(err_path, encoding="utf-8").read()
    line = next((l for l in text.splitlines() if "error:" in l), "")
    if not line:
        print(f"no error line in {err_path}")
        return 1
    num = r"-?[0-9.e+-]+"
    item = re.compile(
        rf"(\d+) \((?:\w+ )?at \(({num}(?:, {num})*)\)(?:: ({num}))?\)|(\d+) at \(({num}(?:, {num})*)\)"
    )
    found = []
    for m in item.finditer(line):
        if m.group(1):
            found.append((int(m.group(1)), m.group(2), m.group(3)))
        else:
            found.append((int(m.group(4)), m.group(5), None))
    if not found:
        print(f"the message names no particles: {line[:300]}")
        return 1
    d = read_vtu(vtu_path)
    ids = [int(i) for i in d["id"]]
    problems = []
    named = [f[0] for f in found]
    m = re.search(r"\.\.\. \((\d+) in all\)", line)
    if m and len(ids) != int(m.group(1)):
        problems.append(f"the message says {m.group(1)} in all, the VTU holds {len(ids)}")
    if not m and len(ids) != len(named):
        problems.append(f"the VTU holds {len(ids)} particles, the message names {len(named)}")
    if ids[: len(named)] != named:
        problems.append(f"VTU ids {ids[:len(named)]} != message ids {named}")
    else:
        for k, (_, pos, _) in enumerate(found):
            want = [float(v) for v in pos.split(", ")]
            got = d["Points"][k][: len(want)]
            if any(abs(a - b) > 1e-5 * max(1.0, abs(b)) for a, b in zip(got, want)):
                problems.append(f"particle {ids[k]}: VTU at {list(got)}, message says {want}")
    if value_name:
        if value_name not in d:
            problems.append(f"VTU has no array {value_name!r} (has {sorted(d)})")
        else:
            vals = [float(v) for v in d[value_name]]
            printed = [float(f[2]) for f in found if f[2] is not None]
            if len(printed) != len(found):
                problems.append("the message gives no value for some particles")
            elif any(abs(a - b) > 1e-5 * abs(b) for a, b in zip(vals, printed)):
                problems.append(f"{value_name} {vals} != printed {printed}")
            if any(a < b for a, b in zip(vals, vals[1:])):
                problems.append(f"{value_name} not in decreasing order: {vals}")
            if not all(v > 0 for v in vals):
                problems.append(f"{value_name} not all > 0: {vals}")
    for p in problems:
        print(p)
    if not problems:
        print(f"ok {len(found)} particles")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
