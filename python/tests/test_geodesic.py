"""Geodesic distances against independent truth: closed forms on developable surfaces
(flat, prism, pyramid) and the peers' values committed as fixtures."""

import json
import os

import numpy as np
import pytest

import gnathos
import meshes

FIXTURES = os.path.join(os.path.dirname(__file__), "fixtures")


def test_flat_grid_is_euclidean():
    # A flat convex domain: geodesic distance = straight-line distance (to rounding).
    V, F = meshes.flat_grid()
    g = gnathos.ExactGeodesic(V, F)
    for s in (0, 17, len(V) - 1):
        d = g.distances(s)
        np.testing.assert_allclose(d, np.linalg.norm(V - V[s], axis=1), rtol=0, atol=1e-9)


def test_flat_grid_points_inside_faces():
    V, F = meshes.flat_grid()
    g = gnathos.ExactGeodesic(V, F)
    a = (5, (0.2, 0.3, 0.5))
    b = (77, (0.6, 0.1, 0.3))
    pa = np.asarray(a[1]) @ V[F[a[0]]]
    pb = np.asarray(b[1]) @ V[F[b[0]]]
    assert g.distance(a, b) == pytest.approx(np.linalg.norm(pa - pb), abs=1e-9)
    # 3D points are snapped: a point 0.5 above the plane lands on its foot.
    assert g.distance(pa + [0, 0, 0.5], pb) == pytest.approx(np.linalg.norm(pa - pb), abs=1e-9)
    face, bary, offset = g.snap(pa + [0, 0, 0.5])
    assert offset == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(bary @ V[F[face]], pa, atol=1e-9)


def test_prism_unrolls():
    sides = 24
    V, F = meshes.prism(sides=sides)
    g = gnathos.ExactGeodesic(V, F)
    d = g.distances(0)
    truth = np.array([meshes.prism_distance(V, sides, 0, j) for j in range(len(V))])
    np.testing.assert_allclose(d, truth, rtol=0, atol=1e-9)
    # From a vertex halfway up, around both ways.
    s = 3 * sides + 5
    truth = np.array([meshes.prism_distance(V, sides, s, j) for j in range(len(V))])
    np.testing.assert_allclose(g.distances(s), truth, rtol=0, atol=1e-9)


def test_pyramid_fan():
    sides = 20
    V, F = meshes.pyramid(sides=sides)
    g = gnathos.ExactGeodesic(V, F)
    # Apex to every vertex: straight along the faces.
    np.testing.assert_allclose(g.distances(0), np.linalg.norm(V - V[0], axis=1), atol=1e-9)
    ring = 4
    first = 1 + (ring - 1) * sides
    d = g.distances(first)
    for k in range(sides):
        j = first + k
        assert d[j] == pytest.approx(meshes.pyramid_distance(V, sides, first, j), abs=1e-9), k


def test_path_length_and_ends():
    sides = 24
    V, F = meshes.prism(sides=sides)
    g = gnathos.ExactGeodesic(V, F)
    a, b = 2, 5 * sides + 14
    p = g.path(a, b)
    assert p.ndim == 2 and p.shape[1] == 3
    np.testing.assert_allclose(p[0], V[a], atol=1e-12)
    np.testing.assert_allclose(p[-1], V[b], atol=1e-12)
    length = np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
    assert length == pytest.approx(meshes.prism_distance(V, sides, a, b), abs=1e-9)


def test_matrix_symmetric_and_closed_form():
    V, F = meshes.flat_grid()
    g = gnathos.ExactGeodesic(V, F)
    idx = np.array([0, 10, 33, 50, 107])
    M = g.matrix(idx)
    truth = np.linalg.norm(V[idx][:, None] - V[idx][None], axis=2)
    np.testing.assert_allclose(M, truth, atol=1e-9)
    np.testing.assert_allclose(M, M.T, atol=0)
    # The same points as 3D coordinates (snapped onto themselves).
    np.testing.assert_allclose(g.matrix(V[idx]), truth, atol=1e-9)


def test_multisource_is_the_minimum():
    V, F = meshes.flat_grid()
    g = gnathos.ExactGeodesic(V, F)
    both = g.distances_multisource([0, 60])
    np.testing.assert_allclose(both, np.minimum(g.distances(0), g.distances(60)), atol=1e-12)


def load_fixture():
    with open(os.path.join(FIXTURES, "peer_distances.json")) as f:
        return json.load(f)


BUILDERS = {"bumpy_sphere": lambda: meshes.bumpy_sphere(3), "bumpy_sheet": lambda: meshes.bumpy_sheet(24)}


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_exact_matches_pygeodesic(name):
    fx = load_fixture()["meshes"][name]
    V, F = BUILDERS[name]()
    assert len(V) == fx["vertices"] and len(F) == fx["faces"]
    assert round(float(V.sum()), 9) == pytest.approx(fx["checksum"], abs=1e-8), "mesh generator changed"
    g = gnathos.ExactGeodesic(V, F)
    for s, peer in zip(fx["sources"], fx["pygeodesic_exact"]):
        d = g.distances(s)
        # Two exact algorithms on one polyhedron: equal to the fixture's 12 digits.
        np.testing.assert_allclose(d, np.array(peer), rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_heat_near_potpourri3d_and_exact(name):
    fx = load_fixture()["meshes"][name]
    V, F = BUILDERS[name]()
    h = gnathos.HeatGeodesic(V, F)
    for s, peer_heat, peer_exact in zip(fx["sources"], fx["potpourri3d_heat"], fx["pygeodesic_exact"]):
        d = h.distances(s)
        exact = np.array(peer_exact)
        peer = np.array(peer_heat)
        far = exact > 0.2 * exact.max()
        # The heat method is approximate. Away from the source: no further from the exact
        # distance than geometry-central's heat method is (plus one percent; potpourri3d is
        # 3-8 % off on these meshes, most on the sheet's boundary), under 10 % in all, and
        # within 8 % of potpourri3d's values (same Laplacian and time step; gnathos also
        # clamps to the straight-line distance).
        ours = np.max(np.abs(d[far] - exact[far]) / exact[far])
        theirs = np.max(np.abs(peer[far] - exact[far]) / exact[far])
        assert ours <= theirs + 0.01 and ours < 0.10, (ours, theirs)
        assert np.max(np.abs(d[far] - peer[far]) / exact[far]) < 0.08


def test_heat_matrix_and_distance():
    V, F = meshes.flat_grid(16, 12)
    h = gnathos.HeatGeodesic(V, F)
    idx = [0, 40, 100, 150]
    M = h.matrix(idx)
    np.testing.assert_allclose(M, M.T)
    assert np.all(np.diag(M) == 0)
    truth = np.linalg.norm(V[idx][:, None] - V[idx][None], axis=2)
    off = ~np.eye(4, dtype=bool)
    assert np.max(np.abs(M[off] - truth[off]) / truth[off]) < 0.05
    assert h.distance(0, 100) == pytest.approx(truth[0, 2], rel=0.05)
    assert h.time_step > 0


def test_disconnected_pieces():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]], float)
    F = np.array([[0, 1, 2], [3, 4, 5]])
    g = gnathos.ExactGeodesic(V, F)
    d = g.distances(0)
    assert np.all(np.isinf(d[3:])) and np.all(np.isfinite(d[:3]))
    with pytest.raises(gnathos.GeometryError, match="component"):
        g.distance(0, 4)


def test_gil_released_threads_agree():
    # Solvers are shared between threads; each query runs with the GIL released.
    from concurrent.futures import ThreadPoolExecutor

    V, F = meshes.bumpy_sphere(3)
    g = gnathos.ExactGeodesic(V, F)
    serial = [g.distances(s) for s in range(8)]
    with ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(g.distances, range(8)))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)
