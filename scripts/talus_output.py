"""Read a Talus output folder with numpy only.

    frames = read_pvd("out/dam-break")          # [(time_s, path_to_vtu), ...] in time order
    d = read_vtu(frames[-1][1])                 # {"Points": (N, 3), "pressure": (N,), ...}
    s = read_series("out/dam-break")            # {"time_s": array, "front_x_m": array, ...}

The VTU layout is the one src/talus/io/vtu_writer.hpp documents: XML VTK UnstructuredGrid
with the arrays in a raw appended section, each block a byte count (UInt32 or UInt64 after
the header_type attribute) followed by the values. Arrays with one component come back with
shape (N,), others with shape (N, components). Inline ascii arrays are read too, so files
written by ParaView in ascii mode work; compressed or base64 files do not.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

__all__ = [
    "read_pvd",
    "read_vtu",
    "read_series",
    "vtu_time",
    "nearest_frame",
    "KIND_FLUID",
    "KIND_SOLID",
    "KIND_WALL",
    "KIND_DUMMY",
]

# Codes of the `kind` array (stable; see vtu_writer.hpp).
KIND_FLUID, KIND_SOLID, KIND_WALL, KIND_DUMMY = 0, 1, 2, 3

_VTK_TYPES = {
    "Int8": "i1",
    "UInt8": "u1",
    "Int16": "i2",
    "UInt16": "u2",
    "Int32": "i4",
    "UInt32": "u4",
    "Int64": "i8",
    "UInt64": "u8",
    "Float32": "f4",
    "Float64": "f8",
}


def _resolve(path: str, default_name: str) -> str:
    return os.path.join(path, default_name) if os.path.isdir(path) else path


def read_pvd(path: str, basename: str = "particles") -> list[tuple[float, str]]:
    """Frames of a run: (time in s, path of the VTU file), sorted by time.

    `path` is the output folder (then <path>/<basename>.pvd is read) or a .pvd file. File
    names in the collection are taken relative to the folder of the .pvd.
    """
    pvd = _resolve(path, basename + ".pvd")
    root = ET.parse(pvd).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise ValueError(f"{pvd}: not a VTK collection (.pvd) file")
    base = os.path.dirname(os.path.abspath(pvd))
    frames = []
    for ds in root.iter("DataSet"):
        t, f = ds.get("timestep"), ds.get("file")
        if t is None or f is None:
            raise ValueError(f"{pvd}: <DataSet> without timestep or file")
        frames.append((float(t), f if os.path.isabs(f) else os.path.join(base, f)))
    frames.sort(key=lambda e: e[0])
    return frames


def read_vtu(path: str) -> dict[str, np.ndarray]:
    """All DataArrays of a VTU file (field data, point data, points, cells) by name."""
    with open(path, "rb") as fh:
        data = fh.read()

    start = data.find(b"<AppendedData")
    if start >= 0:
        tag_end = data.index(b">", start)
        tag = data[start : tag_end + 1].decode("ascii")
        if 'encoding="raw"' not in tag:
            raise ValueError(f"{path}: only raw appended data is supported, found {tag}")
        base = data.index(b"_", tag_end) + 1  # offsets count from the byte after '_'
        # Everything before <AppendedData> plus the closing tag is a well-formed document.
        root = ET.fromstring(data[:start] + b"</VTKFile>")
    else:
        base = -1
        root = ET.fromstring(data)

    if root.tag != "VTKFile":
        raise ValueError(f"{path}: not a VTK XML file")
    if root.get("compressor"):
        raise ValueError(f"{path}: compressed VTK files are not supported")
    order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    header = np.dtype(order + ("u8" if root.get("header_type") == "UInt64" else "u4"))

    out: dict[str, np.ndarray] = {}
    for da in root.iter("DataArray"):
        name = da.get("Name") or ""
        vtype = da.get("type")
        if vtype not in _VTK_TYPES:
            raise ValueError(f"{path}: array {name!r} has unsupported type {vtype!r}")
        dtype = np.dtype(order + _VTK_TYPES[vtype])
        ncomp = int(da.get("NumberOfComponents", "1"))
        fmt = da.get("format", "ascii")
        if fmt == "appended":
            if base < 0:
                raise ValueError(f"{path}: array {name!r} is appended but there is no AppendedData")
            at = base + int(da.get("offset"))
            nbytes = int(np.frombuffer(data, dtype=header, count=1, offset=at)[0])
            at += header.itemsize
            if nbytes % dtype.itemsize or at + nbytes > len(data):
                raise ValueError(f"{path}: array {name!r} has a bad block of {nbytes} bytes")
            values = np.frombuffer(data, dtype=dtype, count=nbytes // dtype.itemsize, offset=at)
            values = values.astype(dtype.newbyteorder("="), copy=True)
        elif fmt == "ascii":
            values = np.array((da.text or "").split(), dtype=dtype.newbyteorder("="))
        else:
            raise ValueError(f"{path}: array {name!r} has unsupported format {fmt!r}")
        if values.size % ncomp:
            raise ValueError(f"{path}: array {name!r} size {values.size} is not a multiple of {ncomp}")
        out[name] = values.reshape(-1, ncomp) if ncomp != 1 else values

    piece = root.find("./UnstructuredGrid/Piece")
    if piece is not None and "Points" in out:
        npts = int(piece.get("NumberOfPoints", "-1"))
        if npts >= 0 and out["Points"].shape[0] != npts:
            raise ValueError(f"{path}: {out['Points'].shape[0]} points for NumberOfPoints={npts}")
    return out


def vtu_time(arrays: dict[str, np.ndarray]) -> float:
    """The TimeValue (s) stored in a frame read by read_vtu, or NaN when there is none."""
    tv = arrays.get("TimeValue")
    return float(tv.ravel()[0]) if tv is not None and tv.size else float("nan")


def nearest_frame(frames: list[tuple[float, str]], time: float) -> tuple[float, str]:
    """The frame whose time is closest to `time` (the earlier one on a tie)."""
    if not frames:
        raise ValueError("no frames")
    return min(frames, key=lambda f: (abs(f[0] - time), f[0]))


def read_series(path: str) -> dict[str, np.ndarray]:
    """Columns of <path>/series.csv (or of the CSV file `path`) as float arrays, by header name.

    Rows that do not have one number per column (blank lines, a row cut short by a crash) are
    skipped, so a folder can be read while the run is still writing.
    """
    csv = _resolve(path, "series.csv")
    with open(csv, "r", encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    if not lines:
        raise ValueError(f"{csv}: empty file (no header)")
    names = [c.strip() for c in lines[0].split(",")]
    rows = []
    for line in lines[1:]:
        cells = line.split(",")
        if len(cells) != len(names):
            continue
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            continue
    table = np.array(rows, dtype=float).reshape(-1, len(names))
    return {name: table[:, k].copy() for k, name in enumerate(names)}
