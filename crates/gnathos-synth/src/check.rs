//! Mesh checks used by the tests (and usable by `gnathos inspect`): triangle–triangle
//! intersection (Möller 1997, "A fast triangle-triangle intersection test", J. Graphics
//! Tools 2(2)), a self-intersection search accelerated by a uniform grid, and triangle
//! angle statistics.

use gnathos_mesh::TriMesh;

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Signed distances of `t`'s corners to the plane of `s`, snapped to 0 within a relative epsilon.
fn plane_distances(s: &[V3; 3], t: &[V3; 3]) -> (V3, [f64; 3]) {
    let n = cross(sub(s[1], s[0]), sub(s[2], s[0]));
    let d = -dot(n, s[0]);
    let scale = (dot(n, n)).sqrt()
        * t.iter()
            .chain(s.iter())
            .map(|p| p[0].abs().max(p[1].abs()).max(p[2].abs()))
            .fold(1.0f64, f64::max);
    let eps = 1e-12 * scale;
    let mut out = [0.0; 3];
    for k in 0..3 {
        let v = dot(n, t[k]) + d;
        out[k] = if v.abs() < eps { 0.0 } else { v };
    }
    (n, out)
}

/// Interval of the intersection line covered by a triangle with projected corners `p` and
/// plane distances `d` (not all of one sign).
fn interval(p: [f64; 3], d: [f64; 3]) -> Option<(f64, f64)> {
    // Pick the corner alone on its side.
    let (i, j, k) = if d[0] * d[1] > 0.0 {
        (2, 0, 1)
    } else if d[0] * d[2] > 0.0 {
        (1, 0, 2)
    } else if d[1] * d[2] > 0.0 || d[0] != 0.0 {
        (0, 1, 2)
    } else if d[1] != 0.0 {
        (1, 0, 2)
    } else if d[2] != 0.0 {
        (2, 0, 1)
    } else {
        return None; // coplanar
    };
    let t1 = p[i] + (p[j] - p[i]) * d[i] / (d[i] - d[j]);
    let t2 = p[i] + (p[k] - p[i]) * d[i] / (d[i] - d[k]);
    let (t1, t2) = if d[i] - d[j] == 0.0 {
        (p[j], t2)
    } else {
        (t1, t2)
    };
    let (t1, t2) = if d[i] - d[k] == 0.0 {
        (t1, p[k])
    } else {
        (t1, t2)
    };
    Some((t1.min(t2), t1.max(t2)))
}

fn coplanar_overlap(n: V3, a: &[V3; 3], b: &[V3; 3]) -> bool {
    // Project on the plane most perpendicular to n, then test edges and containment.
    let ax = [n[0].abs(), n[1].abs(), n[2].abs()];
    let (i0, i1) = if ax[0] > ax[1] {
        if ax[0] > ax[2] {
            (1, 2)
        } else {
            (0, 1)
        }
    } else if ax[2] > ax[1] {
        (0, 1)
    } else {
        (0, 2)
    };
    let p = |v: V3| [v[i0], v[i1]];
    let pa = a.map(p);
    let pb = b.map(p);
    let orient = |o: [f64; 2], u: [f64; 2], v: [f64; 2]| {
        (u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0])
    };
    let seg = |p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]| {
        let d1 = orient(q1, q2, p1);
        let d2 = orient(q1, q2, p2);
        let d3 = orient(p1, p2, q1);
        let d4 = orient(p1, p2, q2);
        d1 * d2 < 0.0 && d3 * d4 < 0.0
    };
    for i in 0..3 {
        for j in 0..3 {
            if seg(pa[i], pa[(i + 1) % 3], pb[j], pb[(j + 1) % 3]) {
                return true;
            }
        }
    }
    let inside = |q: [f64; 2], t: &[[f64; 2]; 3]| {
        let s0 = orient(t[0], t[1], q);
        let s1 = orient(t[1], t[2], q);
        let s2 = orient(t[2], t[0], q);
        (s0 > 0.0 && s1 > 0.0 && s2 > 0.0) || (s0 < 0.0 && s1 < 0.0 && s2 < 0.0)
    };
    inside(pa[0], &pb) || inside(pb[0], &pa)
}

/// Whether two triangles intersect (Möller's interval test; touching within a relative
/// 1e-12 counts as not intersecting unless the intervals overlap with positive length).
pub fn triangles_intersect(a: &[V3; 3], b: &[V3; 3]) -> bool {
    let (na, db) = plane_distances(a, b);
    if (db[0] > 0.0 && db[1] > 0.0 && db[2] > 0.0) || (db[0] < 0.0 && db[1] < 0.0 && db[2] < 0.0) {
        return false;
    }
    let (nb, da) = plane_distances(b, a);
    if (da[0] > 0.0 && da[1] > 0.0 && da[2] > 0.0) || (da[0] < 0.0 && da[1] < 0.0 && da[2] < 0.0) {
        return false;
    }
    if db == [0.0; 3] {
        return coplanar_overlap(na, a, b);
    }
    let dir = cross(na, nb);
    let ax = [dir[0].abs(), dir[1].abs(), dir[2].abs()];
    let k = if ax[0] >= ax[1] && ax[0] >= ax[2] {
        0
    } else if ax[1] >= ax[2] {
        1
    } else {
        2
    };
    let pa = [a[0][k], a[1][k], a[2][k]];
    let pb = [b[0][k], b[1][k], b[2][k]];
    let (Some(ia), Some(ib)) = (interval(pa, da), interval(pb, db)) else {
        return coplanar_overlap(na, a, b);
    };
    ia.1 > ib.0 && ib.1 > ia.0
}

/// Pairs `(f, g)`, `f < g`, of faces that share no vertex and intersect. Candidate pairs come
/// from a uniform grid (cell = 2 × mean edge length) over face bounding boxes; the result is
/// sorted and does not depend on hashing.
pub fn self_intersections(mesh: &TriMesh) -> Vec<(u32, u32)> {
    let faces = mesh.faces();
    if faces.is_empty() {
        return Vec::new();
    }
    let tri = |f: usize| -> [V3; 3] { mesh.triangle(f).map(|p| [p.x, p.y, p.z]) };
    let cell = mesh
        .edge_length_stats()
        .map_or(1.0, |s| 2.0 * s.mean)
        .max(1e-9);
    let Some(bb) = mesh.bounding_box() else {
        return Vec::new();
    };
    let dims =
        [0, 1, 2].map(|k| (((bb.max[k] - bb.min[k]) / cell).floor() as u64 + 1).min(1 << 20));
    let mut entries: Vec<(u64, u32)> = Vec::with_capacity(faces.len() * 4);
    for f in 0..faces.len() {
        let t = tri(f);
        let mut lo = [0u64; 3];
        let mut hi = [0u64; 3];
        for k in 0..3 {
            let mn = t[0][k].min(t[1][k]).min(t[2][k]);
            let mx = t[0][k].max(t[1][k]).max(t[2][k]);
            lo[k] = (((mn - bb.min[k]) / cell).floor().max(0.0) as u64).min(dims[k] - 1);
            hi[k] = (((mx - bb.min[k]) / cell).floor().max(0.0) as u64).min(dims[k] - 1);
        }
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    entries.push(((x * dims[1] + y) * dims[2] + z, f as u32));
                }
            }
        }
    }
    entries.sort_unstable();
    let mut hits = Vec::new();
    let mut i = 0;
    while i < entries.len() {
        let mut j = i;
        while j < entries.len() && entries[j].0 == entries[i].0 {
            j += 1;
        }
        for a in i..j {
            for b in a + 1..j {
                let (f, g) = (entries[a].1, entries[b].1);
                let (fa, fb) = (faces[f as usize], faces[g as usize]);
                if fa.iter().any(|v| fb.contains(v)) {
                    continue;
                }
                if triangles_intersect(&tri(f as usize), &tri(g as usize)) {
                    hits.push((f.min(g), f.max(g)));
                }
            }
        }
        i = j;
    }
    hits.sort_unstable();
    hits.dedup();
    hits
}

/// Smallest interior angle over all faces, degrees.
pub fn min_angle_deg(mesh: &TriMesh) -> f64 {
    let mut best = 180.0f64;
    for f in 0..mesh.face_count() {
        let t = mesh.triangle(f);
        for k in 0..3 {
            let u = t[(k + 1) % 3] - t[k];
            let v = t[(k + 2) % 3] - t[k];
            let c = (u.dot(&v) / (u.norm() * v.norm())).clamp(-1.0, 1.0);
            best = best.min(c.acos().to_degrees());
        }
    }
    best
}
