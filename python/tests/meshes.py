"""Deterministic test meshes built with numpy alone (no file, no random generator).

The same functions build the meshes of the committed peer fixtures
(``tools/make_peer_fixtures.py``) and of the tests, so a fixture's vertex indices mean the
same vertices in both.
"""

import numpy as np


def hash01(i, salt):
    """A deterministic pseudo-random number in [0, 1) per integer ``i``."""
    x = np.sin(np.asarray(i, dtype=np.float64) * 12.9898 + salt * 78.233) * 43758.5453
    return x - np.floor(x)


def flat_grid(nx=12, ny=9, size=(11.0, 8.0), jitter=0.3):
    """A planar (z = 0) rectangle triangulated on a jittered grid (interior vertices moved).

    On a flat convex domain the geodesic distance equals the Euclidean distance.
    """
    xs = np.linspace(0.0, size[0], nx)
    ys = np.linspace(0.0, size[1], ny)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    V = np.stack([X.ravel(), Y.ravel(), np.zeros(nx * ny)], axis=1)
    hx, hy = size[0] / (nx - 1), size[1] / (ny - 1)
    idx = np.arange(nx * ny)
    i, j = idx // ny, idx % ny
    interior = (i > 0) & (i < nx - 1) & (j > 0) & (j < ny - 1)
    V[interior, 0] += (hash01(idx[interior], 1) - 0.5) * jitter * hx
    V[interior, 1] += (hash01(idx[interior], 2) - 0.5) * jitter * hy
    F = []
    for a in range(nx - 1):
        for b in range(ny - 1):
            v00, v10, v01, v11 = a * ny + b, (a + 1) * ny + b, a * ny + b + 1, (a + 1) * ny + b + 1
            if (a + b) % 2 == 0:
                F += [[v00, v10, v11], [v00, v11, v01]]
            else:
                F += [[v00, v10, v01], [v10, v11, v01]]
    return V, np.array(F, dtype=np.int64)


def prism(sides=24, radius=5.0, height=12.0, rings=7):
    """An open polyhedral cylinder: a regular ``sides``-gon prism, ``rings`` vertex rings.

    Its surface unrolls onto a plane without distortion: between two vertices the geodesic
    is the straight line in the unrolled strip, around the shorter way.
    Vertex ``r * sides + k`` is on ring ``r`` (z = r * height / (rings - 1)) at corner k.
    """
    k = np.arange(sides)
    ang = 2 * np.pi * k / sides
    V = []
    for r in range(rings):
        z = r * height / (rings - 1)
        V += [[radius * np.cos(a), radius * np.sin(a), z] for a in ang]
    F = []
    for r in range(rings - 1):
        for c in range(sides):
            a, b = r * sides + c, r * sides + (c + 1) % sides
            a2, b2 = a + sides, b + sides
            F += [[a, b, b2], [a, b2, a2]]
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int64)


def prism_distance(V, sides, i, j):
    """Closed-form geodesic between vertices i and j of :func:`prism` (unrolled strip)."""
    side = np.linalg.norm(V[1] - V[0])
    ci, cj = i % sides, j % sides
    steps = abs(ci - cj)
    steps = min(steps, sides - steps)
    dz = V[j, 2] - V[i, 2]
    return float(np.hypot(steps * side, dz))


def pyramid(sides=20, radius=4.0, height=9.0, rings=6):
    """The lateral surface of a regular pyramid (a polyhedral cone), apex = vertex 0.

    Ring ``r`` (1..rings) has ``sides`` vertices on the apex-to-base edges at fraction
    r / rings, so every face lies in one pyramid face: the surface is exactly the pyramid.
    Vertex ``1 + (r - 1) * sides + k``.
    """
    ang = 2 * np.pi * np.arange(sides) / sides
    base = np.stack([radius * np.cos(ang), radius * np.sin(ang), np.zeros(sides)], axis=1)
    apex = np.array([0.0, 0.0, height])
    V = [apex]
    for r in range(1, rings + 1):
        t = r / rings
        V += list(apex + t * (base - apex))
    F = []
    for c in range(sides):
        F.append([0, 1 + c, 1 + (c + 1) % sides])
    for r in range(1, rings):
        for c in range(sides):
            a = 1 + (r - 1) * sides + c
            b = 1 + (r - 1) * sides + (c + 1) % sides
            a2, b2 = a + sides, b + sides
            F += [[a, a2, b2], [a, b2, b]]
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int64)


def pyramid_distance(V, sides, i, j):
    """Closed-form geodesic between two vertices of one ring of :func:`pyramid`.

    Unrolled about the apex the lateral faces form a planar fan whose face angle is the
    apex angle alpha of one face; two ring vertices at slant distance s that are k faces
    apart subtend theta = k alpha. The shortest path is the chord 2 s sin(theta / 2) when
    theta < pi, else the path through the apex, 2 s.
    """
    apex = V[0]
    a, b = V[1] - apex, V[2] - apex
    alpha = np.arccos(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    s = np.linalg.norm(V[i] - apex)
    assert abs(s - np.linalg.norm(V[j] - apex)) < 1e-12, "same ring only"
    ci, cj = (i - 1) % sides, (j - 1) % sides
    k = abs(ci - cj)
    k = min(k, sides - k)
    theta = k * alpha
    return float(2 * s * np.sin(theta / 2) if theta < np.pi else 2 * s)


def icosphere(subdivisions=3, radius=1.0):
    """An icosphere (12 vertices, each subdivision splits every triangle in four)."""
    t = (1.0 + 5 ** 0.5) / 2
    V = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
         [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    V = [np.array(v, dtype=np.float64) / np.linalg.norm(v) for v in V]
    for _ in range(subdivisions):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = V[a] + V[b]
                V.append(m / np.linalg.norm(m))
                cache[key] = len(V) - 1
            return cache[key]

        G = []
        for a, b, c in F:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            G += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        F = G
    return np.array(V) * radius, np.array(F, dtype=np.int64)


def bumpy_sphere(subdivisions=3):
    """An icosphere of radius 10 with smooth deterministic bumps and jittered vertices: a
    closed surface with many saddle vertices (where exact geodesics are hard)."""
    V, F = icosphere(subdivisions, 1.0)
    x, y, z = V.T
    r = 10.0 * (1 + 0.12 * np.sin(3 * x + 1) * np.cos(2 * y) + 0.08 * np.sin(4 * z))
    r = r * (1 + 0.01 * (hash01(np.arange(len(V)), 3) - 0.5))
    return V * r[:, None], F


def bumpy_sheet(n=24):
    """An open height-field sheet (20 x 15 mm) with bumps and jittered vertices: boundary
    vertices and saddles."""
    V, F = flat_grid(n, int(n * 0.75), size=(20.0, 15.0), jitter=0.4)
    x, y = V[:, 0], V[:, 1]
    V[:, 2] = 1.5 * np.sin(x / 3.0) * np.cos(y / 2.5) + 0.4 * np.sin(x * y / 20.0)
    return V, F


def cube(n=4, half=1.0):
    """The surface of the cube [-half, half]^3, each face an n x n grid, outward winding,
    corners and edges shared (welded)."""
    index = {}
    V = []
    F = []

    def vid(p):
        key = tuple(np.round(p, 12))
        if key not in index:
            index[key] = len(V)
            V.append(p)
        return index[key]

    g = np.linspace(-half, half, n + 1)
    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, w = [a for a in range(3) if a != axis]
            for a in range(n):
                for b in range(n):
                    quad = []
                    for da, db in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.zeros(3)
                        p[axis] = sign * half
                        p[u] = g[a + da]
                        p[w] = g[b + db]
                        quad.append(vid(p))
                    q0, q1, q2, q3 = quad
                    tri = [[q0, q1, q2], [q0, q2, q3]]
                    # Outward: the normal (p1 - p0) x (p2 - p0) must point along sign * axis.
                    p0, p1, p2 = (np.array(V[k]) for k in tri[0])
                    if np.cross(p1 - p0, p2 - p0)[axis] * sign < 0:
                        tri = [[q0, q2, q1], [q0, q3, q2]]
                    F += tri
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int64)
