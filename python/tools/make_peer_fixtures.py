"""Writes python/tests/fixtures/peer_distances.json: distances computed by the peers
(pygeodesic's exact MMP, potpourri3d's heat method) on the deterministic meshes of
python/tests/meshes.py, committed so the tests need no peer.

How they were made (this script, once, by hand; CI never runs it):

    ~/.gnathos-peers/bin/python python/tools/make_peer_fixtures.py

with the peers venv of ../shared/bench/README.md (beside the repository) (pygeodesic 0.1.11 — Kirsanov's MMP
code; potpourri3d 1.4.0 — geometry-central's heat method, t_coef = 1, use_robust = True
i.e. intrinsic Delaunay). Each mesh is rebuilt by the tests from the same function; its
vertex checksum is stored so a change of the generator is caught, not silently compared.
"""

import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests"))

import meshes  # noqa: E402

import potpourri3d as pp  # noqa: E402
import pygeodesic  # noqa: E402
import pygeodesic.geodesic as pg  # noqa: E402

CASES = {
    "bumpy_sphere": (lambda: meshes.bumpy_sphere(3), [0, 321]),
    "bumpy_sheet": (lambda: meshes.bumpy_sheet(24), [0, 215]),
}


def main():
    out = {
        "how": "python/tools/make_peer_fixtures.py with pygeodesic %s (exact MMP) and potpourri3d %s "
        "(heat, t_coef=1, use_robust=True), numpy %s" % (
            getattr(pygeodesic, "__version__", "0.1.11"), getattr(pp, "__version__", "1.4.0"), np.__version__),
        "meshes": {},
    }
    for name, (build, sources) in CASES.items():
        V, F = build()
        exact = pg.PyGeodesicAlgorithmExact(V, F.astype(np.int32))
        heat = pp.MeshHeatMethodDistanceSolver(V, F, t_coef=1.0, use_robust=True)
        entry = {
            "vertices": int(len(V)),
            "faces": int(len(F)),
            "checksum": float(np.round(V.sum(), 9)),
            "sources": sources,
            "pygeodesic_exact": [],
            "potpourri3d_heat": [],
        }
        for s in sources:
            d, _ = exact.geodesicDistances(np.array([s], dtype=np.int32), None)
            entry["pygeodesic_exact"].append([float("%.12g" % x) for x in np.asarray(d)])
            h = np.asarray(heat.compute_distance(int(s)))
            entry["potpourri3d_heat"].append([float("%.9g" % x) for x in h])
        out["meshes"][name] = entry
    path = os.path.join(HERE, "..", "tests", "fixtures", "peer_distances.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print("wrote", os.path.normpath(path))


if __name__ == "__main__":
    main()
