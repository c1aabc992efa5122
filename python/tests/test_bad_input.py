"""Bad input raises clear exceptions (GnathosError subclasses naming the argument and what
was expected), never a crash and never a PanicException; odd-but-valid arrays (strided,
Fortran order, float32, big-endian, int coordinates, lists) give the same answers."""

import numpy as np
import pytest

import gnathos
import meshes


@pytest.fixture(scope="module")
def grid():
    return meshes.flat_grid()


def check_input_error(call, *words):
    with pytest.raises(gnathos.InputError) as info:
        call()
    e = info.value
    assert isinstance(e, gnathos.GnathosError) and isinstance(e, ValueError)
    assert e.kind == "input"
    for w in words:
        assert w in str(e), (w, str(e))
    return e


@pytest.mark.parametrize("shape", [(10, 2), (10, 4), (30,), (10, 3, 1)])
def test_vertices_wrong_shape(grid, shape):
    _, F = grid
    check_input_error(lambda: gnathos.ExactGeodesic(np.zeros(shape), F), "V", "shape", "(n, 3)")


@pytest.mark.parametrize("shape", [(5, 2), (15,), (5, 4)])
def test_faces_wrong_shape(grid, shape):
    V, _ = grid
    check_input_error(lambda: gnathos.ExactGeodesic(V, np.zeros(shape, dtype=np.int64)), "F", "shape")


def test_faces_float_dtype(grid):
    V, F = grid
    check_input_error(lambda: gnathos.ExactGeodesic(V, F.astype(float)), "F", "float64", "integer")


def test_faces_bool_dtype(grid):
    V, F = grid
    check_input_error(lambda: gnathos.ExactGeodesic(V, F > 3), "F", "integer")


@pytest.mark.parametrize("bad", [lambda n: n, lambda n: -1, lambda n: n + 1000], ids=["n", "minus-one", "n-plus-1000"])
def test_faces_out_of_range(grid, bad):
    V, F = grid
    F = F.copy()
    F[7, 1] = bad(len(V))
    check_input_error(lambda: gnathos.ExactGeodesic(V, F), "F[7, 1]", "not a vertex index")


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_vertices_not_finite(grid, value):
    V, F = grid
    V = V.copy()
    V[11, 2] = value
    check_input_error(lambda: gnathos.ExactGeodesic(V, F), "V[11]", "finite")
    check_input_error(lambda: gnathos.compare(V, F, *grid), "VA[11]")


@pytest.mark.parametrize("dtype", [np.complex128, "U3", object])
def test_vertices_wrong_dtype(grid, dtype):
    V, F = grid
    bad = V.astype(dtype) if dtype != object else np.array([[None, 1, 2]] * len(V), dtype=object)
    check_input_error(lambda: gnathos.ExactGeodesic(bad, F), "V")


def test_not_an_array(grid):
    _, F = grid
    check_input_error(lambda: gnathos.ExactGeodesic("not an array", F), "V")
    check_input_error(lambda: gnathos.ExactGeodesic([[1, 2, "x"]], F), "V")


def test_odd_layouts_give_the_same_distances(grid):
    V, F = grid
    ref = gnathos.ExactGeodesic(V, F).distances(3)
    variants = {
        "fortran": (np.asfortranarray(V), np.asfortranarray(F)),
        "strided": (np.repeat(V, 2, axis=0)[::2], np.repeat(F, 3, axis=1)[:, ::3]),
        "big-endian": (V.astype(">f8"), F.astype(">i4")),
        "uint32 faces": (V, F.astype(np.uint32)),
        "int16 faces": (V, F.astype(np.int16)),
        "lists": (V.tolist(), F.tolist()),
    }
    for name, (v, f) in variants.items():
        if isinstance(v, np.ndarray) and name == "strided":
            assert not v.flags.c_contiguous and not f.flags.c_contiguous
        np.testing.assert_array_equal(gnathos.ExactGeodesic(v, f).distances(3), ref, err_msg=name)
    # float32 and integer coordinates are converted to float64 exactly.
    v32 = V.astype(np.float32)
    np.testing.assert_array_equal(
        gnathos.ExactGeodesic(v32, F).distances(3), gnathos.ExactGeodesic(v32.astype(np.float64), F).distances(3)
    )
    Vi = np.round(V * 10).astype(np.int64)
    np.testing.assert_array_equal(
        gnathos.ExactGeodesic(Vi, F).distances(3), gnathos.ExactGeodesic(Vi.astype(float), F).distances(3)
    )


def test_bad_sources(grid):
    V, F = grid
    g = gnathos.ExactGeodesic(V, F)
    check_input_error(lambda: g.distances(len(V)), "vertex", "does not exist")
    check_input_error(lambda: g.distances(-1), "vertex -1")
    check_input_error(lambda: g.distances((len(F), (1, 0, 0))), "face", "does not exist")
    check_input_error(lambda: g.distances((0, (0.5, 0.5, 0.5))), "sum to 1")
    check_input_error(lambda: g.distances((0, (1.5, -0.5, 0))), "non-negative")
    check_input_error(lambda: g.distances((0, (1, 0))), "(3,)")
    check_input_error(lambda: g.distances([np.nan, 0, 0]), "not finite")
    check_input_error(lambda: g.distances([1.0, 2.0]), "vertex index")
    check_input_error(lambda: g.distances("v:3"), "source")
    check_input_error(lambda: g.matrix(np.array([0, len(V)])), "points[1]")
    check_input_error(lambda: g.matrix(np.zeros((2, 2))), "points")


def test_bool_is_not_a_vertex(grid):
    V, F = grid
    g = gnathos.ExactGeodesic(V, F)
    with pytest.raises(gnathos.GnathosError):
        g.distances(True)


def test_numpy_integer_scalars_are_vertices(grid):
    V, F = grid
    g = gnathos.ExactGeodesic(V, F)
    ref = g.distances(5)
    for s in (np.int64(5), np.int32(5), np.uint8(5), np.array(5)):
        np.testing.assert_array_equal(g.distances(s), ref)


def test_heat_bad_time_factor(grid):
    V, F = grid
    with pytest.raises(gnathos.GeometryError, match="time factor"):
        gnathos.HeatGeodesic(V, F, time_factor=-1.0)


def test_empty_mesh():
    g = gnathos.ExactGeodesic(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))
    assert g.vertex_count == 0
    with pytest.raises(gnathos.GnathosError):
        g.distances(0)


def test_landmark_inputs(grid):
    V, F = grid
    check_input_error(lambda: gnathos.measure(V, F, {"1": [0, 0]}), "landmarks['1']", "(3,)")
    check_input_error(lambda: gnathos.measure(V, F, {"1": [0, np.nan, 1]}), "mixes finite")
    check_input_error(lambda: gnathos.measure(V, F, (["1", "2"], np.zeros((3, 3)))), "2 ids but X has 3 rows")
    check_input_error(lambda: gnathos.measure(V, F, 42), "expected a dict")
    check_input_error(lambda: gnathos.measure(V, F, {"1": [0, 0, 0]}, method="magic"), "method")
    # Not a built-in scheme name, so a scheme TOML path that does not exist: named in the error.
    with pytest.raises((gnathos.SchemeError, gnathos.IoError), match="no-such-scheme"):
        gnathos.measure(V, F, {"1": [0, 0, 0]}, scheme="no-such-scheme")


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(gnathos.IoError) as info:
        gnathos.read_mesh(tmp_path / "nope.ply")
    assert isinstance(info.value, OSError) and info.value.kind == "io"
    bad = tmp_path / "bad.ply"
    bad.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\nzz\n")
    with pytest.raises(gnathos.MeshFormatError) as info:
        gnathos.read_mesh(bad)
    e = info.value
    assert e.file is not None and e.file.endswith("bad.ply") and e.place, (e.file, e.place)
    assert "bad.ply" in str(e)
    lm = tmp_path / "bad.fcsv"
    lm.write_text("# Markups fiducial file version = 4.11\n1,2,3\n")
    with pytest.raises(gnathos.LandmarkFormatError) as info:
        gnathos.read_landmarks(lm)
    assert info.value.file.endswith("bad.fcsv")
    with pytest.raises(gnathos.ManifestError):
        toml = tmp_path / "study.toml"
        toml.write_text("name = \n")
        gnathos.study(toml)


def test_unknown_options(grid):
    V, F = grid
    check_input_error(lambda: gnathos.scale(V, F, {"1": [0, 0, 0]}, method="stretch"), "method")
    check_input_error(lambda: gnathos.register(V, F, {"1": [0, 0, 0]}, {"1": [0, 0, 0]}, method="x"), "method")
    check_input_error(lambda: gnathos.compare(V, F, V, F, tolerance=-1), "tolerance")
    check_input_error(
        lambda: gnathos.scale(V, F, {"1": [0, 0, 0]}, method="uniform", target_V=V), "target_V", "target_F"
    )
