#!/usr/bin/env python3
"""Peer fixtures for tests/exact_peers.rs (run by hand, never needed by CI).

Exact polyhedral geodesic distances from pygeodesic 0.1.11 (Kirsanov's C++ MMP, the
implementation of Surazhsky et al. 2005 also behind tvb-gdist and libigl) on:
  * the real meshes of shared/data/real, read exactly as tests/common/mod.rs reads them
    (OFF/PLY vertex order as stored; STL corners merged by identical float32 values in
    order of first appearance), so vertex ids agree;
  * a level-4 icosphere of radius 50 mm (5,122 vertices), generated here with the same
    arithmetic as `common::icosphere` in the Rust tests.
For each mesh: 3 source vertices (0, V//3, 2V//3) and 50 target vertices (every V//50-th,
offset 7); distances in mm with 12 significant digits.

  python3 -m venv ~/.gnathos-peers && ~/.gnathos-peers/bin/pip install numpy pygeodesic
  ~/.gnathos-peers/bin/python tools/make_peer_fixtures.py ../../../shared/data/real \
      tests/fixtures/exact_peers.json
"""
import json
import struct
import sys
from pathlib import Path

import numpy as np
import pygeodesic
import pygeodesic.geodesic as geodesic

MESHES = {
    "CorticalBone": "OpenMandible/CorticalBone.1.boundary.ply",
    "Bone_A": "csg-mandible-test/Bone_A.stl",
    "Sapien": "PROJ2020_jaws/Sapien.off",
}


def read_off(path):
    tok = []
    for line in Path(path).read_text().splitlines():
        tok += line.split("#")[0].split()
    nv, nf = int(tok[1]), int(tok[2])
    at = 4
    p = np.array(tok[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    faces = []
    for _ in range(nf):
        k = int(tok[at]); ids = [int(x) for x in tok[at + 1:at + 1 + k]]; at += 1 + k
        faces.append(ids[:3])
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
    assert "property float x" in head and "list uchar int" in head
    p = np.frombuffer(b, dtype="<f4", count=3 * nv, offset=end).reshape(nv, 3).astype(np.float64)
    at = end + 12 * nv
    faces = []
    for _ in range(nf):
        k = b[at]; ids = struct.unpack_from("<%di" % k, b, at + 1); at += 1 + 4 * k
        faces.append(ids[:3])
    return p, np.array(faces, dtype=np.int32)


def read_stl(path):
    b = Path(path).read_bytes()
    nt = struct.unpack_from("<I", b, 80)[0]
    rec = np.frombuffer(b, dtype=np.uint8, count=50 * nt, offset=84).reshape(nt, 50)
    corners = rec[:, 12:48].copy().view("<f4").reshape(nt * 3, 3).astype(np.float64)
    index = {}
    ids = np.empty(nt * 3, dtype=np.int32)
    pts = []
    for i, c in enumerate(map(tuple, corners)):
        j = index.get(c)
        if j is None:
            j = index[c] = len(pts)
            pts.append(c)
        ids[i] = j
    return np.array(pts), ids.reshape(nt, 3)


def icosphere(levels, r):
    t = (1.0 + 5.0 ** 0.5) / 2.0
    v = [[-1.0, t, 0.0], [1.0, t, 0.0], [-1.0, -t, 0.0], [1.0, -t, 0.0],
         [0.0, -1.0, t], [0.0, 1.0, t], [0.0, -1.0, -t], [0.0, 1.0, -t],
         [t, 0.0, -1.0], [t, 0.0, 1.0], [-t, 0.0, -1.0], [-t, 0.0, 1.0]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(levels):
        mid = {}
        nf = []
        for tri in f:
            m = [0, 0, 0]
            for k in range(3):
                a, b = min(tri[k], tri[(k + 1) % 3]), max(tri[k], tri[(k + 1) % 3])
                if (a, b) not in mid:
                    pa, pb = v[a], v[b]
                    v.append([(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0, (pa[2] + pb[2]) / 2.0])
                    mid[(a, b)] = len(v) - 1
                m[k] = mid[(a, b)]
            nf += [[tri[0], m[0], m[2]], [tri[1], m[1], m[0]], [tri[2], m[2], m[1]], [m[0], m[1], m[2]]]
        f = nf
    out = []
    for p in v:
        n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) ** 0.5
        out.append([p[0] / n * r, p[1] / n * r, p[2] / n * r])
    return np.array(out), np.array(f, dtype=np.int32)


def fixture(name, source, V, F):
    g = geodesic.PyGeodesicAlgorithmExact(V, F)
    nv = len(V)
    sources = [0, nv // 3, 2 * nv // 3]
    step = max(1, nv // 50)
    targets = [(7 + i * step) % nv for i in range(50)]
    rows = []
    for s in sources:
        d, _ = g.geodesicDistances(np.array([s]), np.array(targets))
        rows.append([float("%.12g" % x) for x in d])
    return {"mesh": name, "file": source, "vertices": nv, "faces": len(F),
            "sources": sources, "targets": targets, "distances_mm": rows}


def main():
    real, out = Path(sys.argv[1]), Path(sys.argv[2])
    items = []
    V, F = icosphere(4, 50.0)
    items.append(fixture("icosphere4_r50", "generated: common::icosphere(4, 50.0)", V, F))
    for name, rel in MESHES.items():
        p = real / rel
        V, F = {"off": read_off, "ply": read_ply, "stl": read_stl}[p.suffix[1:]](p)
        items.append(fixture(name, "shared/data/real/" + rel, V, F))
    doc = {"produced_by": "tools/make_peer_fixtures.py with pygeodesic %s "
                          "(Kirsanov's exact MMP, PyGeodesicAlgorithmExact.geodesicDistances)"
                          % getattr(pygeodesic, "__version__", "0.1.11"),
           "units": "mm", "meshes": items}
    out.write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
