"""The commands as functions, on a small synthetic class: closed-form checks (known scale
factors and rigid motions, concentric cubes), agreement with the solver classes, and —
when the CLI is given in $GNATHOS_CLI (``.ci/run`` sets it) — the same values as the
``gnathos`` command's ``--json`` and ``results.json``."""

import json
import math
import os
import subprocess
import warnings

import numpy as np
import pytest

import gnathos
import meshes

CLI = os.environ.get("GNATHOS_CLI")
needs_cli = pytest.mark.skipif(not CLI, reason="SKIP: set GNATHOS_CLI to the gnathos binary to compare with the CLI")


def run_cli(*args):
    out = subprocess.run([CLI, *map(str, args)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def same_document(d, command):
    """The CLI's JSON and results.json carry "schema": "gnathos/<command>/1"; so do the
    Python results (checked here, so the test fails if either side loses it)."""
    assert d["schema"] == f"gnathos/{command}/1", d.get("schema")
    return d


def nan_to_none(x):
    """JSON has no NaN: serde_json writes null where Python keeps float('nan')."""
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, dict):
        return {k: nan_to_none(v) for k, v in x.items()}
    if isinstance(x, list):
        return [nan_to_none(v) for v in x]
    return x


@pytest.fixture(scope="module")
def cls(tmp_path_factory):
    out = tmp_path_factory.mktemp("class")
    report = gnathos.synth(out, seed=7, specimens=3, observers=2, sessions=2, vertices=3000)
    assert len(report["specimens"]) == 3
    return out, report


def specimen(cls, i):
    out, report = cls
    s = report["specimens"][i]
    V, F = gnathos.read_mesh(s["mesh"])
    truth = sorted(out.rglob(f"{s['id']}*truth*"))
    assert truth, list(out.rglob("*"))
    return V, F, truth[0]


def test_synth_is_deterministic(cls, tmp_path):
    _, report = cls
    again = gnathos.synth(tmp_path, seed=7, specimens=3, observers=2, sessions=2, vertices=3000)
    for a, b in zip(report["specimens"], again["specimens"]):
        assert open(a["mesh"], "rb").read() == open(b["mesh"], "rb").read()


def test_measure_agrees_with_the_solver(cls):
    V, F, truth = specimen(cls, 0)
    rows = gnathos.measure(V, F, truth)
    assert len(rows) == 22
    assert {"pair", "side", "ids", "length", "geodesic", "euclidean", "local_ratio"} <= set(rows[0])
    g = gnathos.ExactGeodesic(V, F)
    lm = gnathos.read_landmarks(truth)
    for r in rows:
        a, b = (g.snap(lm[i]) for i in r["ids"])
        pa, pb = (p[1] @ V[F[p[0]]] for p in (a, b))
        assert r["geodesic"] == pytest.approx(g.distance(a[:2], b[:2]), rel=1e-9, abs=1e-9)
        assert r["euclidean"] == pytest.approx(np.linalg.norm(pa - pb), abs=1e-9)
        assert r["geodesic"] >= r["euclidean"] - 1e-9
    # Local ratios: length over the side's reference length (pair 1-7 by default).
    for side in ("left", "right"):
        ref = [r for r in rows if r["side"] == side and r["pair"] == ["1", "7"]][0]["length"]
        for r in rows:
            if r["side"] == side:
                assert r["local_ratio"] == pytest.approx(r["length"] / ref, rel=1e-12)
    # The same landmarks as a dict give the same rows.
    assert gnathos.measure(V, F, lm) == rows
    heat = gnathos.measure(V, F, lm, method="heat")
    for a, b in zip(heat, rows):
        assert a["length"] == pytest.approx(b["length"], rel=0.06)


@needs_cli
def test_measure_equals_cli(cls):
    out, report = cls
    V, F, truth = specimen(cls, 1)
    cli = run_cli("measure", "--mesh", report["specimens"][1]["mesh"], "--landmarks", truth, "--json")
    assert gnathos.measure(V, F, truth) == cli["pairs"]


def test_far_landmark_warns_and_too_far_refuses(cls):
    V, F, truth = specimen(cls, 0)
    lm = gnathos.read_landmarks(truth)
    g = gnathos.ExactGeodesic(V, F)
    face, bary, _ = g.snap(lm["2"])
    # Move landmark 2 two millimetres off the surface along its face normal.
    a, b, c = V[F[face]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n)
    lm["2"] = bary @ V[F[face]] + 2.0 * n
    with pytest.warns(gnathos.GnathosWarning, match="landmark 2 is 2.0"):
        gnathos.measure(V, F, lm)
    lm["2"] = bary @ V[F[face]] + 9.0 * n
    with pytest.raises(gnathos.GeometryError):
        gnathos.measure(V, F, lm)


def test_study_is_results_json(cls, tmp_path):
    out, report = cls
    calls = []
    r = gnathos.study(report["manifest"], out=tmp_path / "s", progress=lambda *a: calls.append(a))
    assert calls and all(isinstance(c[0], str) for c in calls)
    with open(tmp_path / "s" / "results.json") as f:
        written = json.load(f)
    assert nan_to_none(same_document(r, "study")) == same_document(written, "study")
    assert (tmp_path / "s" / "global_ratios.svg").exists()
    # The study chooses its reference pair from observer precision: two landmark names
    # (without side suffix), as a JSON list.
    a, b = r["reference_pair"]
    assert isinstance(r["reference_pair"], list) and isinstance(a, str) and a != b
    if CLI:
        subprocess.run([CLI, "study", report["manifest"], "--out", tmp_path / "c"], check=True, capture_output=True)
        with open(tmp_path / "c" / "results.json") as f:
            assert nan_to_none(r) == same_document(json.load(f), "study")


def test_validate_is_validate_json(cls, tmp_path):
    out, report = cls
    v = gnathos.validate(report["manifest"], methods=["uniform", "similarity"], landmarks="truth")
    assert len(v["rows"]) == 3 * 2 * 2
    assert [s["method"] for s in v["summary"]] == ["uniform", "similarity"]
    assert v["best"] in ("uniform", "similarity")
    for row in v["rows"]:
        assert row["error"] is None and row["rms"] >= 0 and row["scale_error_pct"] is not None
    if CLI:
        cli = run_cli("validate", report["manifest"], "--out", tmp_path / "v", "--methods", "uniform,similarity",
                      "--landmarks", "truth", "--json")
        assert nan_to_none(same_document(v, "validate")) == same_document(cli, "validate")
    assert v["registration"] == "paper"
    with pytest.raises(gnathos.GnathosError, match="registration"):
        gnathos.validate(report["manifest"], methods=["uniform"], registration="rigid")


def test_validate_fit_registration_is_cli(cls, tmp_path):
    """``registration="fit"`` keeps each method's own pose (the CLI's --registration fit):
    the same document as the command's."""
    out, report = cls
    v = gnathos.validate(report["manifest"], methods=["unscaled", "similarity"], landmarks="truth", registration="fit")
    assert v["registration"] == "fit"
    assert [s["method"] for s in v["summary"]] == ["unscaled", "similarity"]
    if CLI:
        cli = run_cli("validate", report["manifest"], "--out", tmp_path / "v", "--methods", "unscaled,similarity",
                      "--landmarks", "truth", "--registration", "fit", "--json")
        assert nan_to_none(same_document(v, "validate")) == same_document(cli, "validate")


def test_validate_allow_missing_lists_what_it_left_out(cls, tmp_path):
    """A class whose S3 files lack 13R: refused naming it; with ``allow_missing=True`` the
    pairs without S3 are the complete class's rows, those with S3 list ``landmark 13R`` in
    ``left_out`` and leave it out of LOO-TRE; the same document as the CLI's."""
    import shutil

    out, report = cls
    partial = tmp_path / "partial"
    shutil.copytree(out, partial)
    files = [p for p in (partial / "landmarks").glob("S3.*.json") if "truth" not in p.name]
    assert files
    for p in files:
        with open(p) as f:
            doc = json.load(f)
        doc["landmarks"] = [l for l in doc["landmarks"] if l["id"] != "13R"]
        with open(p, "w") as f:
            json.dump(doc, f)
    manifest = partial / "study.toml"
    with pytest.raises(gnathos.GnathosError, match="13R"):
        gnathos.validate(manifest, methods=["similarity"])
    v = gnathos.validate(manifest, methods=["similarity"], allow_missing=True)
    full = gnathos.validate(report["manifest"], methods=["similarity"])
    complete = {(r["source"], r["target"]): r for r in full["rows"]}
    assert len(v["rows"]) == 3 * 2
    for row in v["rows"]:
        assert row["error"] is None
        if "S3" in (row["source"], row["target"]):
            assert [l["what"] for l in row["left_out"]] == ["landmark 13R"]
            assert "13R" not in row["tre_loo_landmarks"]
        else:
            assert row["left_out"] == []
            c = complete[(row["source"], row["target"])]
            for k in ("mean", "max", "rms", "fre", "tre", "tre_loo"):
                assert row[k] == pytest.approx(c[k], rel=1e-9, abs=1e-12), k
    if CLI:
        cli = run_cli("validate", manifest, "--out", tmp_path / "v", "--methods", "similarity",
                      "--allow-missing", "--json")
        assert nan_to_none(same_document(v, "validate")) == same_document(cli, "validate")
    # The study: refused without the flag; with it the pairs needing 13R are skipped, listed.
    with pytest.raises(gnathos.GnathosError, match="13R"):
        gnathos.study(manifest, method="euclidean")
    r = gnathos.study(manifest, method="euclidean", allow_missing=True)
    assert r["skipped_pairs"] and all(s["specimen"] == "S3" and "13" in s["pair"] for s in r["skipped_pairs"])
    assert not any(l["specimen"] == "S3" and l["side"] == s["side"] and l["pair"] == s["pair"]
                   for l in r["local_ratios"] for s in r["skipped_pairs"])


def surface_landmarks(V, F, path):
    g = gnathos.ExactGeodesic(V, F)
    lm = gnathos.read_landmarks(path)
    return {k: (lambda s: s[1] @ V[F[s[0]]])(g.snap(p)) for k, p in lm.items()}


def test_scale_recovers_a_known_factor(cls):
    V, F, truth = specimen(cls, 0)
    src = surface_landmarks(V, F, truth)
    c = np.mean(list(src.values()), axis=0)
    target = {k: c + 1.1 * (p - c) for k, p in src.items()}
    s = gnathos.scale(V, F, src, method="similarity", target_landmarks=target)
    assert s["scale"] == pytest.approx(1.1, abs=1e-9)
    assert s["landmark_rms"] == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(s["V"], c + 1.1 * (V - c), atol=1e-6)
    np.testing.assert_array_equal(s["F"], F)
    # Uniform: s = R_target / R_source for the geodesic reference lengths.
    u = gnathos.scale(V, F, src, method="uniform", reference_length=50.0)
    assert u["scale"] == pytest.approx(50.0 / u["source_reference"], rel=1e-12)
    assert u["reference_pair"] == ["1", "7"]
    with pytest.raises(gnathos.InputError, match="target reference length"):
        gnathos.scale(V, F, src, method="uniform")
    # A target lacking 7L: refused without allow_missing; with it the fit on the other 30
    # landmarks is still the exact 1.1 (they all follow the same similarity) and 7L is listed.
    partial = {k: p for k, p in target.items() if k != "7L"}
    with pytest.raises(gnathos.InputError, match="7L"):
        gnathos.scale(V, F, src, method="similarity", target_landmarks=partial)
    p = gnathos.scale(V, F, src, method="similarity", target_landmarks=partial, allow_missing=True)
    assert p["scale"] == pytest.approx(1.1, abs=1e-9)
    assert any("7L" in l["what"] for l in p["left_out"]), p["left_out"]
    assert s["left_out"] == []


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def test_register_undoes_a_rigid_motion(cls):
    V, F, truth = specimen(cls, 2)
    src = surface_landmarks(V, F, truth)
    R, t = rotation([1, 2, 0.5], 0.4), np.array([5.0, -3.0, 12.0])
    target = {k: R @ p + t for k, p in src.items()}
    for method in ("kabsch", "chin-axis"):
        r = gnathos.register(V, F, src, target, method=method)
        np.testing.assert_allclose(r["V"], V @ R.T + t, atol=1e-6, err_msg=method)
        assert r["fre"]["rms"] == pytest.approx(0.0, abs=1e-6)
        for k, p in r["landmarks"].items():
            np.testing.assert_allclose(p, target[k], atol=1e-6)
    icp = gnathos.register(V, F, src, target, method="icp", target_V=V @ R.T + t, target_F=F)
    np.testing.assert_allclose(icp["V"], V @ R.T + t, atol=1e-3)
    with pytest.raises(gnathos.InputError, match="icp needs"):
        gnathos.register(V, F, src, target, method="icp")


def test_compare_concentric_cubes():
    VA, FA = meshes.cube(4, half=1.0)
    VB, FB = meshes.cube(6, half=1.5)
    c = gnathos.compare(VA, FA, VB, FB)
    a = c["a_to_b"]["values"]
    b = c["b_to_a"]["values"]
    assert a.shape == (len(VA),) and b.shape == (len(VB),)
    # Every vertex of A (on the cube of half-size 1) is 0.5 inside B.
    np.testing.assert_allclose(a, -0.5, atol=1e-12)
    # A vertex p of B is outside A at distance |max(|p| - 1, 0)|.
    truth = np.linalg.norm(np.maximum(np.abs(VB) - 1.0, 0.0), axis=1)
    np.testing.assert_allclose(b, truth, atol=1e-12)
    assert c["hausdorff"] == pytest.approx(truth.max(), abs=1e-12)
    assert c["a_to_b"]["rms"] == pytest.approx(0.5, abs=1e-12)
    assert c["a_to_b"]["within_tolerance"] == 100.0
    assert c["signed"] is True and c["tolerance"] == 3.0
    u = gnathos.compare(VA, FA, VB, FB, signed=False, tolerance=0.4)
    np.testing.assert_allclose(u["a_to_b"]["values"], 0.5, atol=1e-12)
    assert u["a_to_b"]["within_tolerance"] == 0.0


@needs_cli
def test_compare_equals_cli(tmp_path):
    VA, FA = meshes.bumpy_sphere(3)
    VB, FB = meshes.icosphere(3, 10.0)
    gnathos.write_mesh(tmp_path / "a.ply", VA, FA)
    gnathos.write_mesh(tmp_path / "b.ply", VB, FB)
    cli = run_cli("compare", tmp_path / "a.ply", tmp_path / "b.ply", "--json")
    c = gnathos.compare(VA, FA, VB, FB)
    for side in ("a_to_b", "b_to_a"):
        values = c[side].pop("values")
        assert values.shape[0] == c[side]["count"]
        assert c[side] == cli[side]
    assert c["hausdorff"] == cli["hausdorff"]


def test_transfer_onto_a_moved_copy(cls):
    V, F, truth = specimen(cls, 1)
    R, t = rotation([0, 0, 1], 0.3), np.array([2.0, 1.0, -4.0])
    moved = V @ R.T + t
    calls = []
    r = gnathos.transfer_landmarks(V, F, truth, moved, F, progress=lambda *a: calls.append(a))
    assert calls
    lm = gnathos.read_landmarks(truth)
    for k, p in lm.items():
        # Template = target up to a rigid motion: each landmark lands within a millimetre.
        assert np.linalg.norm(r["positions"][k] - (R @ p + t)) < 1.0, k
    assert r["final_rms"] < 0.5
    assert {"similarity_rms", "residual_rms", "landmarks", "target_from_template"} <= set(r)
