"""Round trips through files, checked by an independent reader and writer (trimesh)."""

import numpy as np
import pytest

import gnathos
import meshes

trimesh = pytest.importorskip("trimesh")


def triangles(V, F):
    """The mesh as a sorted array of triangles (each its corners' coordinates, rotated to
    start at the smallest corner): independent of vertex order and welding."""
    T = V[F]  # (m, 3, 3)
    out = []
    for t in np.round(T, 6):
        k = min(range(3), key=lambda i: tuple(t[i]))
        out.append(np.roll(t, -k, axis=0).ravel())
    out = np.array(out)
    return out[np.lexsort(out.T[::-1])]


@pytest.mark.parametrize("ext", ["ply", "stl", "obj", "off", "glb"])
def test_gnathos_writes_trimesh_reads(tmp_path, ext):
    V, F = meshes.bumpy_sphere(2)
    path = tmp_path / f"m.{ext}"
    gnathos.write_mesh(path, V, F)
    t = trimesh.load(str(path), force="mesh", process=False)
    Vt = np.asarray(t.vertices, dtype=float)
    Ft = np.asarray(t.faces)
    if ext == "glb":
        # glTF is in metres with Y up in the node transform; trimesh applies it on load.
        assert len(Ft) == len(F)
        scale = np.linalg.norm(Vt, axis=1).mean() / np.linalg.norm(V, axis=1).mean()
        assert scale == pytest.approx(1e-3, rel=1e-6)
        return
    tol = 1e-4 if ext == "stl" else 1e-9  # binary STL stores float32
    np.testing.assert_allclose(triangles(Vt, Ft), triangles(V, F), atol=tol)


@pytest.mark.parametrize("ext", ["ply", "stl", "obj", "off"])
def test_trimesh_writes_gnathos_reads(tmp_path, ext):
    V, F = meshes.bumpy_sheet(12)
    path = tmp_path / f"t.{ext}"
    trimesh.Trimesh(V, F, process=False).export(str(path))
    Vg, Fg = gnathos.read_mesh(path)
    assert Vg.dtype == np.float64 and Vg.shape[1] == 3 and Fg.dtype == np.int64
    tol = 1e-4 if ext == "stl" else 1e-6
    np.testing.assert_allclose(triangles(Vg, Fg), triangles(V, F), atol=tol)
    if ext in ("ply", "obj", "off"):
        # Indexed formats keep the vertex order.
        np.testing.assert_allclose(Vg, V, atol=1e-6)
        np.testing.assert_array_equal(Fg, F)


def test_distances_on_a_trimesh_loaded_mesh(tmp_path):
    V, F = meshes.prism(sides=24)
    path = tmp_path / "p.ply"
    trimesh.Trimesh(V, F, process=False).export(str(path))
    t = trimesh.load(str(path), process=False)
    g = gnathos.ExactGeodesic(t.vertices, t.faces)  # trimesh's TrackedArray subclasses
    truth = [meshes.prism_distance(V, 24, 0, j) for j in range(len(V))]
    np.testing.assert_allclose(g.distances(0), truth, atol=1e-9)


def test_colors_and_scalars_round_trip(tmp_path):
    V, F = meshes.bumpy_sphere(2)
    d = gnathos.ExactGeodesic(V, F).distances(0)
    colors = (np.stack([d, d[::-1], np.zeros_like(d)], 1) / d.max() * 255).astype(np.uint8)
    path = tmp_path / "field.ply"
    gnathos.write_mesh(path, V, F, colors=colors, scalars={"geodesic": d})
    V2, F2, attrs = gnathos.read_mesh(path, attributes=True)
    np.testing.assert_array_equal(attrs["colors"], colors)
    np.testing.assert_allclose(attrs["scalars"]["geodesic"], d, rtol=1e-6)
    t = trimesh.load(str(path), process=False)
    np.testing.assert_array_equal(np.asarray(t.visual.vertex_colors)[:, :3], colors)
    # Float colours in [0, 1] are scaled to 0..255.
    gnathos.write_mesh(path, V, F, colors=colors / 255.0)
    np.testing.assert_array_equal(gnathos.read_mesh(path, attributes=True)[2]["colors"], colors)
    with pytest.raises(gnathos.InputError, match="colors"):
        gnathos.write_mesh(path, V, F, colors=colors[:-1])
    with pytest.raises(gnathos.InputError, match="scalars"):
        gnathos.write_mesh(path, V, F, scalars={"x": d[:-1]})


def test_write_is_atomic_on_error(tmp_path):
    V, F = meshes.bumpy_sphere(1)
    path = tmp_path / "keep.ply"
    gnathos.write_mesh(path, V, F)
    before = path.read_bytes()
    with pytest.raises(gnathos.GnathosError):
        gnathos.write_mesh(tmp_path / "x.unknown", V, F)
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(gnathos.InputError):
        gnathos.write_mesh(path, bad, F)
    assert path.read_bytes() == before


@pytest.mark.parametrize("fmt,ext", [("json", "json"), ("csv", "csv"), ("mrk-json", "mrk.json"),
                                     ("fcsv", "fcsv"), ("pts", "pts"), ("morphologika", "txt"), ("tps", "tps")])
def test_landmarks_round_trip(tmp_path, fmt, ext):
    ids = ["1", "2", "7L", "7R"]
    X = np.array([[1.5, -2.0, 3.25], [0.0, 4.0, -1.0], [np.nan] * 3, [10.125, 2.0, 0.5]])
    path = tmp_path / f"lm.{ext}"
    gnathos.write_landmarks(path, (ids, X), format=fmt, frame="RAS", units="mm")
    got = gnathos.read_landmarks(path)
    if fmt == "tps":
        # TPS has no landmark names: the rows come back in order, numbered from 1.
        assert list(got) == ["1", "2", "3", "4"]
        got = dict(zip(ids, got.values()))
    assert list(got)[: len(ids)] == ids or set(got) >= {"1", "2", "7R"}
    for i, k in enumerate(ids):
        if k == "7L" and k not in got:
            continue  # formats without a missing marker may drop it
        np.testing.assert_allclose(got[k], X[i], atol=1e-6, equal_nan=True)
    got_ids, got_X = gnathos.read_landmarks_array(path)
    if fmt == "tps":
        got_ids = ids
    for i, k in enumerate(ids):
        if k in got_ids:
            np.testing.assert_allclose(got_X[got_ids.index(k)], X[i], atol=1e-6, equal_nan=True)


def test_landmarks_dict_and_scheme_order(tmp_path):
    ids = gnathos.scheme_ids("paper31")
    assert len(ids) == 31 and ids[0] == "1"
    lm = {k: np.array([i, 2.0 * i, -i], float) for i, k in enumerate(reversed(ids))}
    path = tmp_path / "all.json"
    gnathos.write_landmarks(path, lm, frame="RAS", units="mm")
    got_ids, X = gnathos.read_landmarks_array(path, scheme="paper31")
    assert got_ids == ids
    for k, row in zip(got_ids, X):
        np.testing.assert_array_equal(row, lm[k])
    del lm["7L"]
    gnathos.write_landmarks(path, lm)
    with pytest.raises(gnathos.SchemeError, match="7L"):
        gnathos.read_landmarks(path, scheme="paper31")


def test_positional_multi_specimen_tps(tmp_path):
    """A geomorph-style TPS file (two specimens, points without ids): ``specimen`` picks one
    by its ID= name or 1-based index, ``ids_in_scheme_order`` names the points with the
    scheme's ids; the values are the file's own numbers (written here by hand)."""
    ids = gnathos.scheme_ids("paper31")
    rows = {
        "jawA": [(i + 0.5, 2.0 * i, -1.0 * i) for i in range(len(ids))],
        "jawB": [(10.0 + i, 0.25 * i, 3.0) for i in range(len(ids))],
    }
    text = ""
    for name, pts in rows.items():
        text += f"LM3={len(pts)}\n" + "".join(f"{x} {y} {z}\n" for x, y, z in pts) + f"ID={name}\n"
    path = tmp_path / "two.tps"
    path.write_text(text)
    for choice in ["jawB", "2"]:
        got = gnathos.read_landmarks(path, scheme="paper31", specimen=choice, ids_in_scheme_order=True)
        assert list(got) == ids
        for k, p in zip(ids, rows["jawB"]):
            np.testing.assert_array_equal(got[k], p)
    got_ids, X = gnathos.read_landmarks_array(path, scheme="paper31", specimen="jawA", ids_in_scheme_order=True)
    assert got_ids == ids
    np.testing.assert_array_equal(X, np.array(rows["jawA"]))
    # Without the mapping a positional file cannot be checked against the scheme: an error
    # that says how, never a silent set of unknown ids.
    with pytest.raises(gnathos.GnathosError, match="ids-in-scheme-order|ids_in_scheme_order|scheme order"):
        gnathos.read_landmarks(path, scheme="paper31", specimen="jawA")
    with pytest.raises(gnathos.GnathosError, match="jawC"):
        gnathos.read_landmarks(path, scheme="paper31", specimen="jawC", ids_in_scheme_order=True)
