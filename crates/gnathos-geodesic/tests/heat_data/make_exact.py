#!/usr/bin/env python3
"""Writes the exact-distance fixtures used by tests/heat_real.rs (run by hand, never by CI).

Exact polyhedral geodesic distances from pygeodesic 0.1.11 (Kirsanov's MMP implementation of
Surazhsky et al. 2005) on the real meshes of shared/data/real. The meshes are read exactly as
tests/common_heat/mod.rs reads them (same vertex order: PLY and OFF as stored, STL corners
merged by identical float32 bits in order of first appearance), so vertex ids agree.

For each mesh: sources = vertices 0, V//3, 2V//3; targets = every (V//400)-th vertex.
Output lines: `source target exact_distance_mm` (after a header comment).

  ~/.gnathos-peers/bin/python tests/heat_data/make_exact.py ../../../shared/data/real tests/heat_data
"""
import struct
import sys
from pathlib import Path

import numpy as np
import pygeodesic.geodesic as geodesic

MESHES = {
    "CorticalBone": "OpenMandible/CorticalBone.1.boundary.ply",
    "Bone_A": "csg-mandible-test/Bone_A.stl",
    "Sapien": "PROJ2020_jaws/Sapien.off",
    "Arago13": "PROJ2020_jaws/Arago13.off",
    "Mauer": "PROJ2020_jaws/Mauer.off",
}


def read_off(path):
    tok = []
    for line in Path(path).read_text().splitlines():
        tok += line.split("#")[0].split()
    assert tok[0] == "OFF"
    nv, nf = int(tok[1]), int(tok[2])
    at = 4
    p = np.array(tok[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(tok[at]); ids = [int(x) for x in tok[at + 1:at + 1 + k]]; at += 1 + k
        for t in range(1, k - 1):
            faces.append([ids[0], ids[t], ids[t + 1]])
    return p, np.array(faces, dtype=np.int32)


def read_ply(path):
    b = Path(path).read_bytes()
    end = b.index(b"end_header\n") + 11
    head = b[:end].decode()
    nv = nf = 0
    for line in head.splitlines():
        w = line.split()
        if len(w) == 3 and w[0] == "element":
            if w[1] == "vertex": nv = int(w[2])
            if w[1] == "face": nf = int(w[2])
    p = np.frombuffer(b, dtype="<f4", count=3 * nv, offset=end).reshape(nv, 3).astype(np.float64)
    at = end + 12 * nv
    faces = []
    for _ in range(nf):
        k = b[at]; ids = struct.unpack_from("<%di" % k, b, at + 1); at += 1 + 4 * k
        for t in range(1, k - 1):
            faces.append([ids[0], ids[t], ids[t + 1]])
    return p, np.array(faces, dtype=np.int32)


def read_stl(path):
    b = Path(path).read_bytes()
    nt = struct.unpack_from("<I", b, 80)[0]
    rec = np.frombuffer(b, dtype=np.uint8, count=50 * nt, offset=84).reshape(nt, 50)
    corners = rec[:, 12:48].copy().view("<u4").reshape(nt * 3, 3)
    keys, first, inverse = np.unique(corners, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)           # new ids in order of first appearance
    rank = np.empty_like(order); rank[order] = np.arange(len(order))
    ids = rank[inverse.reshape(-1)].reshape(nt, 3).astype(np.int32)
    p = keys[order].view("<f4").astype(np.float64)
    return p, ids


def main():
    real, out = Path(sys.argv[1]), Path(sys.argv[2])
    for name, rel in MESHES.items():
        path = real / rel
        p, f = {"ply": read_ply, "stl": read_stl, "off": read_off}[path.suffix[1:]](path)
        algo = geodesic.PyGeodesicAlgorithmExact(p, f)
        nv = len(p)
        sources = [0, nv // 3, 2 * nv // 3]
        targets = list(range(0, nv, max(1, nv // 400)))
        lines = [f"# {name}: {nv} vertices, {len(f)} faces; pygeodesic exact (MMP); source target distance_mm"]
        for s in sources:
            d, _ = algo.geodesicDistances(np.array([s]), None)
            for t in targets:
                lines.append(f"{s} {t} {d[t]:.9f}")
        (out / f"{name}.exact.txt").write_text("\n".join(lines) + "\n")
        print(name, nv, len(f), "written")


if __name__ == "__main__":
    main()
