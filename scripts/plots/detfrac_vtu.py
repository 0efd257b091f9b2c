"""Reader of detfrac's VTU snapshots (VTK XML UnstructuredGrid, appended raw data, UInt64 headers)
with the standard library's XML parser and numpy; no VTK needed. Used by the report pictures and by
tests/python/test_vtu_reader.py, which checks it against the exact geometry."""
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

TYPES = {"Float64": np.float64, "Float32": np.float32, "Int64": np.int64, "UInt8": np.uint8, "Int32": np.int32}


def read_vtu(path):
    """Returns {"n", "time", "points" (n x 3), "fields" {name: n x k}, "cells" {name: array}}."""
    raw = Path(path).read_bytes()
    start = raw.index(b"<AppendedData")
    data_start = raw.index(b"_", start) + 1
    root = ET.fromstring(raw[:start].decode() + "</VTKFile>")
    if root.get("header_type") != "UInt64" or root.get("byte_order") != "LittleEndian":
        raise ValueError(f"{path}: expected UInt64 headers, little endian")

    def array(el):
        off = data_start + int(el.get("offset"))
        nbytes = int(np.frombuffer(raw, dtype=np.uint64, count=1, offset=off)[0])
        dtype = np.dtype(TYPES[el.get("type")])
        a = np.frombuffer(raw, dtype=dtype, count=nbytes // dtype.itemsize, offset=off + 8)
        return a.reshape(-1, int(el.get("NumberOfComponents", "1")))

    grid = root.find("UnstructuredGrid")
    piece = grid.find("Piece")
    out = {"n": int(piece.get("NumberOfPoints")), "points": array(piece.find("Points/DataArray")), "fields": {}, "time": None}
    fd = grid.find("FieldData")
    if fd is not None:
        for el in fd:
            if el.get("Name") == "TimeValue":
                out["time"] = float(array(el)[0, 0])
    for el in piece.find("PointData"):
        out["fields"][el.get("Name")] = array(el)
    out["cells"] = {el.get("Name"): array(el) for el in piece.find("Cells")}
    return out


def read_pvd(path):
    """[(time, file path)] of a .pvd series."""
    root = ET.parse(path).getroot()
    base = Path(path).parent
    return [(float(ds.get("timestep")), base / ds.get("file")) for ds in root.iter("DataSet")]


def stress_tensors(s):
    """n x 3 x 3 symmetric tensors from a VTU stress field (6 Voigt components xx yy zz xy yz xz, as detfrac
    writes them, or 9)."""
    if s.shape[1] == 9:
        return s.reshape(-1, 3, 3).copy()
    S = np.zeros((len(s), 3, 3))
    S[:, 0, 0], S[:, 1, 1], S[:, 2, 2] = s[:, 0], s[:, 1], s[:, 2]
    S[:, 0, 1] = S[:, 1, 0] = s[:, 3]
    S[:, 1, 2] = S[:, 2, 1] = s[:, 4]
    S[:, 0, 2] = S[:, 2, 0] = s[:, 5]
    return S
