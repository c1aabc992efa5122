# %% [markdown]
# # gnathos from Python: a walkthrough
#
# A notebook in cells (`# %%`, as Jupyter, VS Code and Spyder read them; `jupytext --to
# ipynb walkthrough.py` makes an .ipynb). It runs top to bottom as a script too:
# `python python/examples/walkthrough.py` — it writes a small synthetic class of mandibles
# into a temporary folder and works on it.

# %%
import tempfile

import numpy as np

import gnathos

work = tempfile.mkdtemp(prefix="gnathos-walkthrough-")
cls = gnathos.synth(work, seed=1, specimens=3, observers=2, sessions=2, vertices=8000)
print(cls["manifest"])
for s in cls["specimens"]:
    print(s["id"], s["vertices"], "vertices, size", round(s["size"], 3))

# %% [markdown]
# ## A mesh is two arrays
# `V` (n, 3) float64 positions in mm, `F` (m, 3) 0-based triangles — the potpourri3d and
# pygeodesic convention, so trimesh/Open3D meshes go straight in (`mesh.vertices`,
# `mesh.faces`).

# %%
V, F = gnathos.read_mesh(cls["specimens"][0]["mesh"])
print(V.shape, V.dtype, F.shape, F.dtype)

# %% [markdown]
# ## Exact geodesics
# `ExactGeodesic` precomputes once per mesh; each query releases the GIL (threads run in
# parallel). A point is a vertex index, a surface point `(face, (b0, b1, b2))`, or a 3D point
# that is snapped to the surface.

# %%
g = gnathos.ExactGeodesic(V, F)
d = g.distances(0)                       # (n,) from vertex 0
far = int(np.argmax(d))
print("farthest vertex", far, "at", round(d[far], 2), "mm")
path = g.path(0, far)                    # (k, 3) polyline on the surface
print(len(path), "points, length", round(np.linalg.norm(np.diff(path, axis=0), axis=1).sum(), 2))
print("to a 3D point:", round(g.distance(0, V[far] + [0.0, 0.0, 0.3]), 2))

# %% [markdown]
# The distance field as a coloured mesh (open it in MeshLab, ParaView, Blender):

# %%
colors = np.stack([d / d.max(), 1 - d / d.max(), np.zeros_like(d)], axis=1)
gnathos.write_mesh(f"{work}/field.ply", V, F, colors=colors, scalars={"geodesic": d})

# %% [markdown]
# ## Landmarks and the paper's measurements
# Landmark files of every format gnathos reads come back as `{id: array([x, y, z])}`.

# %%
import glob

truth = sorted(glob.glob(f"{work}/**/{cls['specimens'][0]['id']}*truth*", recursive=True))[0]
lm = gnathos.read_landmarks(truth, scheme="paper31")
rows = gnathos.measure(V, F, lm)         # the rows of `gnathos measure --json`
for r in rows[:5]:
    print(r["pair"], r["side"], round(r["length"], 2), "mm, LR", round(r["local_ratio"], 3))

# %% [markdown]
# ## Scale, register, compare
# Scale specimen 0 to specimen 1 by the similarity of their landmarks, put it in
# coincidence by the paper's chin-axis protocol, and map the surface error.

# %%
V1, F1 = gnathos.read_mesh(cls["specimens"][1]["mesh"])
truth1 = truth.replace(cls["specimens"][0]["id"], cls["specimens"][1]["id"])
s = gnathos.scale(V, F, lm, method="similarity", target_landmarks=truth1)
print("scale", round(s["scale"], 4))
r = gnathos.register(s["V"], s["F"], s["landmarks"], truth1, method="chin-axis")
print("FRE", round(r["fre"]["rms"], 3), "mm, TRE", round(r["tre"]["rms"], 3), "mm")
c = gnathos.compare(r["V"], r["F"], V1, F1)
print("RMS", round(c["a_to_b"]["rms"], 3), "mm, Hausdorff", round(c["hausdorff"], 3), "mm")
signed = c["a_to_b"]["values"]           # per vertex of the moved source, signed
print("outside / inside:", int((signed > 0).sum()), int((signed < 0).sum()))

# %% [markdown]
# ## The whole study and the validation
# The same structures as `results.json` and `gnathos validate --json`.

# %%
res = gnathos.study(cls["manifest"], progress=lambda message, done, total: None)
print(res["reference_pair"], [round(x["rms_deviation"] or 0, 4) for x in res["summaries"]][:3])
val = gnathos.validate(cls["manifest"], methods=["uniform", "tps"])
for m in val["summary"]:
    print(m["method"], round(m["rms"], 3), "mm", "best" if m["best"] else "")

# %% [markdown]
# ## Errors
# Every failure is a `gnathos.GnathosError` subclass with the Rust message, `.kind`,
# `.file` and `.place`; `InputError` (bad arrays) is also a `ValueError`.

# %%
try:
    gnathos.ExactGeodesic(V, F + 10**6)
except gnathos.InputError as e:
    print(type(e).__name__, "-", e)
